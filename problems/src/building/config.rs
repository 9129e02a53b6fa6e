//! The building's config sections as written (raw) and their checks.
//!
//! `[problem.building]` ([`BuildingConfig`]), `[[problem.tmd]]` ([`TmdDesignConfig`]),
//! `[problem.excitation]` ([`ExcitationConfig`]) and the `[problem]` table of
//! `building-tmd` ([`super::tmd_config::BuildingTmdConfig`]); [`SimulateBuildingConfig`] is a simulation
//! config with the same sections at the top level and fixed TMDs ([`TmdConfig`]). Field
//! paths in errors are relative to the problem's section.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::model::{Building, Damping, Tmd};
use super::record::{parse_at2, parse_csv, Record};
use super::stationary::Spectrum;
use super::synthetic::{Envelope, Synthetic};
use crate::build::Files;
use crate::error::ConfigError;
use crate::range::IndexRange;
use tmdopt_structures::building::model::check_floor;
use tmdopt_structures::validate::{non_negative, positive};

/// How the bare building is damped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DampingName {
    /// The same ζ in every mode.
    #[default]
    Modal,
    /// Rayleigh damping with ζ at `rayleigh_modes`.
    Rayleigh,
}

/// `[building]`: a shear building. Defaults: the 10-storey building of Sadek et al.
/// (1997), 5% modal damping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BuildingConfig {
    /// Floor masses (kg), floor 1 (lowest) to the roof.
    pub masses: Vec<f64>,
    /// Storey stiffnesses (N/m), storey 1 (ground to floor 1) to the top storey.
    pub stiffnesses: Vec<f64>,
    /// Storey heights (m), for drift ratios. Optional.
    pub heights: Option<Vec<f64>>,
    /// `modal` (default) or `rayleigh`.
    pub damping: DampingName,
    /// Damping ratio ζ (in every mode, or at the two Rayleigh modes).
    pub damping_ratio: f64,
    /// The two modes (1-based) where Rayleigh damping has ratio ζ. Defaults to [1, 2].
    pub rayleigh_modes: [usize; 2],
}

/// Floor masses (t) of the 10-storey shear building of Sadek et al. (1997), floor 1 first.
pub const SADEK10_MASSES_T: [f64; 10] = [
    179.0, 170.0, 161.0, 152.0, 143.0, 134.0, 125.0, 116.0, 107.0, 98.0,
];
/// Its storey stiffnesses (MN/m), storey 1 first.
pub const SADEK10_STIFFNESSES_MN: [f64; 10] = [
    62.47, 59.26, 56.14, 53.02, 49.91, 46.79, 43.67, 40.55, 37.43, 34.31,
];
/// Its damping ratio (modal, every mode).
pub const SADEK10_DAMPING: f64 = 0.05;

impl Default for BuildingConfig {
    fn default() -> Self {
        Self {
            masses: SADEK10_MASSES_T.iter().map(|m| m * 1e3).collect(),
            stiffnesses: SADEK10_STIFFNESSES_MN.iter().map(|k| k * 1e6).collect(),
            heights: None,
            damping: DampingName::Modal,
            damping_ratio: SADEK10_DAMPING,
            rayleigh_modes: [1, 2],
        }
    }
}

impl BuildingConfig {
    /// Validates (lengths, positive values, ζ in [0, 1), Rayleigh modes distinct and
    /// within the floors) and builds the building. Fields are named `building.…`.
    pub fn check(&self) -> Result<Building, ConfigError> {
        let damping = match self.damping {
            DampingName::Modal => Damping::Modal {
                zeta: self.damping_ratio,
            },
            DampingName::Rayleigh => Damping::Rayleigh {
                zeta: self.damping_ratio,
                modes: self.rayleigh_modes,
            },
        };
        Building::new(
            self.masses.clone(),
            self.stiffnesses.clone(),
            self.heights.clone(),
            damping,
        )
        .map_err(|e| ConfigError::from(e).under("building"))
    }
}

/// `floor` of a `[[problem.tmd]]`: one floor, or a range for the optimiser to choose from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged, expecting = "a floor (1 = lowest), or { from, to }")]
pub enum FloorChoice {
    /// A fixed floor (1 = lowest).
    Floor(usize),
    /// Any floor of `from..=to`: a design variable `tmd[i].floor` (an integer).
    Range(IndexRange),
}

/// A TMD to design: `[[problem.tmd]]` of `building-tmd`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TmdDesignConfig {
    /// The floor it sits on (1 = lowest, up to the roof), or `{ from, to }`: a design
    /// variable after all the others (`tmd[i].floor`).
    pub floor: FloorChoice,
    /// Mass (kg); the lower end of `mass_bounds` when those are given.
    #[serde(default)]
    pub mass: Option<f64>,
    /// `[min, max]` stiffness (N/m).
    pub k_bounds: [f64; 2],
    /// `[min, max]` damping (N·s/m).
    pub c_bounds: [f64; 2],
    /// `[min, max]` mass (kg): makes the mass a design variable too.
    #[serde(default)]
    pub mass_bounds: Option<[f64; 2]>,
}

/// A TMD with fixed parameters: `[[tmd]]` of a simulation config.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TmdConfig {
    /// The floor it sits on (1 = lowest).
    pub floor: usize,
    /// Mass (kg).
    pub mass: f64,
    /// Stiffness (N/m).
    pub k: f64,
    /// Damping (N·s/m).
    pub c: f64,
}

impl TmdConfig {
    /// Validates against an `n`-floor building; fields are named `tmd[i].…`.
    pub fn check(&self, i: usize, n: usize) -> Result<Tmd, ConfigError> {
        let f = |k: &str| format!("tmd[{i}].{k}");
        Ok(Tmd {
            at: check_floor(&f("floor"), self.floor, n)?,
            mass: positive(&f("mass"), self.mass, "kg")?,
            k: non_negative(&f("k"), self.k, "N/m")?,
            c: non_negative(&f("c"), self.c, "N·s/m")?,
        })
    }
}

/// The kind of ground acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ExcitationType {
    /// Stationary white noise (frequency domain).
    WhiteNoise,
    /// Stationary Kanai–Tajimi (frequency domain).
    #[default]
    KanaiTajimi,
    /// Stationary Clough–Penzien (frequency domain).
    CloughPenzien,
    /// A recorded accelerogram (time domain).
    Record,
    /// Seeded synthetic records (time domain).
    Synthetic,
}

/// The spectrum of synthetic records.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpectrumName {
    /// Band-limited white noise.
    WhiteNoise,
    /// Kanai–Tajimi.
    #[default]
    KanaiTajimi,
    /// Clough–Penzien.
    CloughPenzien,
}

/// The envelope of synthetic records.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EnvelopeName {
    /// Stationary.
    None,
    /// Jennings et al. (1968).
    #[default]
    Jennings,
    /// Saragoni & Hart (1974).
    SaragoniHart,
}

/// The format of a record file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RecordFormat {
    /// CSV `t,a` or `a`.
    Csv,
    /// PEER NGA `.AT2` (g).
    At2,
}

/// `[excitation]`: the ground acceleration. Defaults: Kanai–Tajimi with S₀ = 1e-3
/// (m/s²)²·s/rad, ω_g = 15.6 rad/s, ζ_g = 0.6 (firm soil).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExcitationConfig {
    /// `white-noise`, `kanai-tajimi` (default), `clough-penzien`, `record` or `synthetic`.
    #[serde(rename = "type")]
    pub kind: ExcitationType,
    /// Two-sided PSD of the (bedrock) white noise ((m/s²)²·s/rad).
    pub s0: Option<f64>,
    /// Kanai–Tajimi ground frequency ω_g (rad/s). Defaults to 15.6.
    pub omega_g: Option<f64>,
    /// Kanai–Tajimi ground damping ζ_g. Defaults to 0.6.
    pub zeta_g: Option<f64>,
    /// Clough–Penzien frequency ω_f (rad/s). Defaults to 1.56 (ω_g/10).
    pub omega_f: Option<f64>,
    /// Clough–Penzien damping ζ_f. Defaults to 0.6.
    pub zeta_f: Option<f64>,
    /// `record`: the file (CSV `t,a` / `a`, or PEER `.AT2`).
    pub file: Option<PathBuf>,
    /// `record`: `csv` or `at2`; defaults from the file's extension.
    pub format: Option<RecordFormat>,
    /// `record` with a one-column CSV: its time step (s). `synthetic`: the step (s),
    /// default 0.01.
    pub dt: Option<f64>,
    /// `record`: factor on the accelerations. Defaults to 1.
    pub scale: f64,
    /// `synthetic`: the spectrum, default `kanai-tajimi`.
    pub spectrum: SpectrumName,
    /// `synthetic`: number of records. Defaults to 20.
    pub records: usize,
    /// `synthetic`: duration (s). Defaults to 20.
    pub duration: f64,
    /// `synthetic`: `none`, `jennings` (default) or `saragoni-hart`.
    pub envelope: EnvelopeName,
    /// Jennings: end of the build-up (s). Defaults to 0.1 of the duration.
    pub t1: Option<f64>,
    /// Jennings: start of the decay (s). Defaults to 0.5 of the duration.
    pub t2: Option<f64>,
    /// Jennings: decay rate (1/s). Defaults to the rate that leaves 5% at the end.
    pub decay: Option<f64>,
    /// Saragoni–Hart: time of the peak as a share of the duration. Defaults to 0.2.
    pub epsilon: Option<f64>,
    /// Saragoni–Hart: envelope at the end. Defaults to 0.05.
    pub eta: Option<f64>,
    /// `synthetic`: highest frequency (rad/s). Defaults to 100.
    pub omega_max: f64,
    /// `synthetic`: number of frequencies. Defaults to 2000.
    pub frequencies: usize,
    /// `synthetic`: seed of the phases. Defaults to the run's seed.
    pub seed: Option<u64>,
    /// `record` and `synthetic`: responses read N times per sample interval (the record
    /// interpolated linearly between its samples, as the first-order-hold propagation
    /// assumes, so the substeps are exact), so that peaks between samples are not
    /// missed. Defaults to 1 (peaks at the samples).
    #[serde(skip_serializing_if = "is_one")]
    pub output_substeps: usize,
}

fn is_one(n: &usize) -> bool {
    *n == 1
}

impl Default for ExcitationConfig {
    fn default() -> Self {
        Self {
            kind: ExcitationType::KanaiTajimi,
            s0: None,
            omega_g: None,
            zeta_g: None,
            omega_f: None,
            zeta_f: None,
            file: None,
            format: None,
            dt: None,
            scale: 1.0,
            spectrum: SpectrumName::KanaiTajimi,
            records: 20,
            duration: 20.0,
            envelope: EnvelopeName::Jennings,
            t1: None,
            t2: None,
            decay: None,
            epsilon: None,
            eta: None,
            omega_max: 100.0,
            frequencies: 2000,
            seed: None,
            output_substeps: 1,
        }
    }
}

/// The default S₀ ((m/s²)²·s/rad).
pub const DEFAULT_S0: f64 = 1e-3;

/// Most samples per synthetic record.
const MAX_SAMPLES: f64 = 1e7;
/// Most synthetic records.
const MAX_RECORDS: usize = 100_000;
/// Most values of a synthetic set held in memory (1.6 GB).
const MAX_VALUES: f64 = 2e8;
/// Most frequencies of the spectral representation.
const MAX_FREQUENCIES: usize = 1_000_000;

/// A checked ground acceleration.
#[derive(Debug, Clone, PartialEq)]
pub enum Excitation {
    /// Stationary: solved in the frequency domain.
    Stationary(Spectrum),
    /// Records every `dt` (s): solved in the time domain.
    Records {
        /// Sampling step (s).
        dt: f64,
        /// The records (m/s²), at least one, each of at least 2 samples.
        records: Vec<Vec<f64>>,
    },
}

impl Excitation {
    /// Whether it is solved in the time domain.
    pub fn is_time_domain(&self) -> bool {
        matches!(self, Excitation::Records { .. })
    }
}

fn ratio(field: &str, v: f64) -> Result<f64, ConfigError> {
    if !v.is_finite() || v <= 0.0 || v >= 1.0 {
        return Err(ConfigError::param(
            field,
            format!("must be in (0, 1), got {v}"),
        ));
    }
    Ok(v)
}

impl ExcitationConfig {
    /// A key that belongs to another type or spectrum or envelope than the one chosen,
    /// with what it belongs to.
    fn stray_key(&self) -> Option<(&'static str, &'static str)> {
        use ExcitationType::*;
        let k = self.kind;
        let synthetic = k == Synthetic;
        let spectrum = match k {
            WhiteNoise => Some(SpectrumName::WhiteNoise),
            KanaiTajimi => Some(SpectrumName::KanaiTajimi),
            CloughPenzien => Some(SpectrumName::CloughPenzien),
            Synthetic => Some(self.spectrum),
            Record => None,
        };
        let filtered = matches!(
            spectrum,
            Some(SpectrumName::KanaiTajimi | SpectrumName::CloughPenzien)
        );
        let cp = spectrum == Some(SpectrumName::CloughPenzien);
        let jennings = synthetic && self.envelope == EnvelopeName::Jennings;
        let sh = synthetic && self.envelope == EnvelopeName::SaragoniHart;
        let checks: [(bool, bool, &str, &str); 13] = [
            (
                self.s0.is_some(),
                spectrum.is_some(),
                "s0",
                "a spectral or synthetic excitation",
            ),
            (self.file.is_some(), k == Record, "file", "type \"record\""),
            (
                self.format.is_some(),
                k == Record,
                "format",
                "type \"record\"",
            ),
            (self.scale != 1.0, k == Record, "scale", "type \"record\""),
            (
                self.dt.is_some(),
                k == Record || synthetic,
                "dt",
                "type \"record\" or \"synthetic\"",
            ),
            (
                self.omega_g.is_some(),
                filtered,
                "omega_g",
                "a Kanai–Tajimi or Clough–Penzien spectrum",
            ),
            (
                self.zeta_g.is_some(),
                filtered,
                "zeta_g",
                "a Kanai–Tajimi or Clough–Penzien spectrum",
            ),
            (
                self.omega_f.is_some() || self.zeta_f.is_some(),
                cp,
                "omega_f",
                "a Clough–Penzien spectrum (zeta_f too)",
            ),
            (
                self.t1.is_some() || self.t2.is_some() || self.decay.is_some(),
                jennings,
                "t1",
                "synthetic records with envelope \"jennings\" (t2 and decay too)",
            ),
            (
                self.epsilon.is_some() || self.eta.is_some(),
                sh,
                "epsilon",
                "synthetic records with envelope \"saragoni-hart\" (eta too)",
            ),
            (self.seed.is_some(), synthetic, "seed", "type \"synthetic\""),
            (
                self.output_substeps != 1,
                k == Record || synthetic,
                "output_substeps",
                "type \"record\" or \"synthetic\"",
            ),
            (
                self.spectrum != SpectrumName::KanaiTajimi,
                synthetic,
                "spectrum",
                "type \"synthetic\" (the other types are their own spectrum)",
            ),
        ];
        checks
            .into_iter()
            .find(|(set, allowed, _, _)| *set && !allowed)
            .map(|(_, _, key, owner)| (key, owner))
    }

    fn spectrum(&self, name: SpectrumName) -> Result<Spectrum, ConfigError> {
        let s0 = positive("s0", self.s0.unwrap_or(DEFAULT_S0), "(m/s²)²·s/rad")?;
        let omega_g = positive("omega_g", self.omega_g.unwrap_or(15.6), "rad/s")?;
        let zeta_g = ratio("zeta_g", self.zeta_g.unwrap_or(0.6))?;
        Ok(match name {
            SpectrumName::WhiteNoise => Spectrum::WhiteNoise { s0 },
            SpectrumName::KanaiTajimi => Spectrum::KanaiTajimi {
                s0,
                omega_g,
                zeta_g,
            },
            SpectrumName::CloughPenzien => Spectrum::CloughPenzien {
                s0,
                omega_g,
                zeta_g,
                omega_f: positive("omega_f", self.omega_f.unwrap_or(1.56), "rad/s")?,
                zeta_f: ratio("zeta_f", self.zeta_f.unwrap_or(0.6))?,
            },
        })
    }

    /// Validates and loads it: reads a record through `files`, draws synthetic records
    /// from `seed` unless it has its own. Fields are named `excitation.…`.
    pub fn check(&self, files: &dyn Files, seed: u64) -> Result<Excitation, ConfigError> {
        self.load(files, seed).map_err(|e| e.under("excitation"))
    }

    /// [`ExcitationConfig::check`] with fields relative to `[excitation]`.
    fn load(&self, files: &dyn Files, seed: u64) -> Result<Excitation, ConfigError> {
        if let Some((key, owner)) = self.stray_key() {
            return Err(ConfigError::param(
                key,
                format!(
                    "only applies to {owner}, not to type \"{}\"",
                    self.kind_name()
                ),
            ));
        }
        let e = self.unsampled(files, seed)?;
        self.substepped(e)
    }

    /// The excitation with its records as given (no substeps).
    fn unsampled(&self, files: &dyn Files, seed: u64) -> Result<Excitation, ConfigError> {
        match self.kind {
            ExcitationType::WhiteNoise => Ok(Excitation::Stationary(
                self.spectrum(SpectrumName::WhiteNoise)?,
            )),
            ExcitationType::KanaiTajimi => Ok(Excitation::Stationary(
                self.spectrum(SpectrumName::KanaiTajimi)?,
            )),
            ExcitationType::CloughPenzien => Ok(Excitation::Stationary(
                self.spectrum(SpectrumName::CloughPenzien)?,
            )),
            ExcitationType::Record => self.record(files),
            ExcitationType::Synthetic => {
                let s = self.synthetic_set(seed)?;
                Ok(Excitation::Records {
                    dt: s.dt,
                    records: s.all(),
                })
            }
        }
    }

    /// Records read `output_substeps` times per interval: each interpolated linearly
    /// between its samples (what the first-order-hold propagation assumes, so the
    /// response at the samples is unchanged but for rounding) at dt / N.
    fn substepped(&self, e: Excitation) -> Result<Excitation, ConfigError> {
        let n = self.output_substeps;
        if n == 0 {
            return Err(ConfigError::param(
                "output_substeps",
                "must be at least 1, got 0",
            ));
        }
        let Excitation::Records { dt, records } = e else {
            return Ok(e);
        };
        if n == 1 {
            return Ok(Excitation::Records { dt, records });
        }
        let values: f64 = records.iter().map(|r| r.len() as f64).sum::<f64>() * n as f64;
        crate::memory::check(
            &format!("{values:.2e} substep values of the records"),
            8.0 * values,
        )
        .map_err(|e| ConfigError::param("output_substeps", format!("{n}: {e}")))?;
        let records = records
            .iter()
            .map(|a| {
                let mut out = Vec::with_capacity((a.len() - 1) * n + 1);
                for w in a.windows(2) {
                    out.extend((0..n).map(|j| w[0] + (w[1] - w[0]) * (j as f64 / n as f64)));
                }
                out.extend(a.last());
                out
            })
            .collect();
        Ok(Excitation::Records {
            dt: dt / n as f64,
            records,
        })
    }

    fn kind_name(&self) -> String {
        serde_json::to_value(self.kind)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default()
    }

    fn record(&self, files: &dyn Files) -> Result<Excitation, ConfigError> {
        let Some(path) = &self.file else {
            return Err(ConfigError::param(
                "file",
                "required by type \"record\" (CSV `t,a` or `a`, or PEER .AT2)",
            ));
        };
        let scale = self.scale;
        if !scale.is_finite() || scale == 0.0 {
            return Err(ConfigError::param(
                "scale",
                format!("must be a finite number other than 0, got {scale}"),
            ));
        }
        let format =
            self.format
                .unwrap_or_else(|| match path.extension().and_then(|e| e.to_str()) {
                    Some(e) if e.eq_ignore_ascii_case("at2") => RecordFormat::At2,
                    _ => RecordFormat::Csv,
                });
        let dt = match self.dt {
            Some(dt) => Some(positive("dt", dt, "s")?),
            None => None,
        };
        let text = files
            .read_text(path)
            .map_err(|e| ConfigError::param("file", e))?;
        let parsed = match format {
            RecordFormat::Csv => parse_csv(&text, dt),
            RecordFormat::At2 if dt.is_some() => {
                Err("an AT2 file gives its own DT: leave out `dt`".into())
            }
            RecordFormat::At2 => parse_at2(&text),
        };
        let Record { dt, a } =
            parsed.map_err(|e| ConfigError::param("file", format!("{}: {e}", path.display())))?;
        Ok(Excitation::Records {
            dt,
            records: vec![a.iter().map(|v| v * scale).collect()],
        })
    }

    /// The synthetic-record set it describes (type `synthetic`); fields named
    /// `excitation.…`.
    pub fn synthetic(&self, seed: u64) -> Result<Synthetic, ConfigError> {
        self.synthetic_set(seed).map_err(|e| e.under("excitation"))
    }

    fn synthetic_set(&self, seed: u64) -> Result<Synthetic, ConfigError> {
        let spectrum = self.spectrum(self.spectrum)?;
        let duration = positive("duration", self.duration, "s")?;
        let dt = positive("dt", self.dt.unwrap_or(0.01), "s")?;
        if dt >= duration {
            return Err(ConfigError::param(
                "dt",
                format!("must be shorter than the duration {duration} s, got {dt}"),
            ));
        }
        // Bounds on the work a set asks for: each record is held in memory and costs
        // frequencies × samples operations to draw.
        let samples = duration / dt;
        if samples > MAX_SAMPLES {
            return Err(ConfigError::param(
                "dt",
                format!("duration/dt = {samples:.3e} samples per record; at most {MAX_SAMPLES:e}"),
            ));
        }
        let samples = samples.round() as usize + 1;
        if self.records == 0 || self.records > MAX_RECORDS {
            return Err(ConfigError::param(
                "records",
                format!("must be in 1..={MAX_RECORDS}, got {}", self.records),
            ));
        }
        if (self.records * samples) as f64 > MAX_VALUES {
            return Err(ConfigError::param(
                "records",
                format!(
                    "{} records of {samples} samples are more than {MAX_VALUES:e} values to hold",
                    self.records
                ),
            ));
        }
        let omega_max = positive("omega_max", self.omega_max, "rad/s")?;
        // Sampling every dt resolves frequencies up to π/dt (Nyquist).
        let nyquist = std::f64::consts::PI / dt;
        if omega_max > nyquist {
            return Err(ConfigError::param(
                "omega_max",
                format!("{omega_max} rad/s is above the Nyquist frequency π/dt = {nyquist:.1} rad/s of dt = {dt} s"),
            ));
        }
        // With ω_k = (k − ½)Δω the sum changes sign after 2π/Δω = 2πN/ω_max; ask for twice
        // the record's duration so that no part of it is the negative of another.
        let needed = (duration * omega_max / std::f64::consts::PI)
            .ceil()
            .max(1.0);
        if (self.frequencies as f64) < needed || self.frequencies > MAX_FREQUENCIES {
            return Err(ConfigError::param(
                "frequencies",
                format!(
                    "{} frequencies: between {needed} (so that {duration} s up to {omega_max} rad/s never repeats) and {MAX_FREQUENCIES} are needed",
                    self.frequencies
                ),
            ));
        }
        let envelope = match self.envelope {
            EnvelopeName::None => Envelope::None,
            EnvelopeName::Jennings => {
                let t1 = positive("t1", self.t1.unwrap_or(0.1 * duration), "s")?;
                let t2 = positive("t2", self.t2.unwrap_or(0.5 * duration), "s")?;
                if t2 < t1 {
                    return Err(ConfigError::param(
                        "t2",
                        format!("must not be before t1 = {t1} s, got {t2}"),
                    ));
                }
                let default_decay = if duration > t2 {
                    20f64.ln() / (duration - t2)
                } else {
                    1.0
                };
                let decay = positive("decay", self.decay.unwrap_or(default_decay), "1/s")?;
                Envelope::Jennings { t1, t2, decay }
            }
            EnvelopeName::SaragoniHart => Envelope::SaragoniHart {
                epsilon: ratio("epsilon", self.epsilon.unwrap_or(0.2))?,
                eta: ratio("eta", self.eta.unwrap_or(0.05))?,
            },
        };
        Ok(Synthetic {
            spectrum,
            envelope,
            records: self.records,
            duration,
            dt,
            omega_max,
            frequencies: self.frequencies,
            seed: self.seed.unwrap_or(seed),
            samples,
        })
    }
}

/// What a `building-tmd` problem minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ObjectiveName {
    /// RMS displacement of the roof relative to the ground (mm).
    #[default]
    RmsTopDisplacement,
    /// Largest RMS inter-storey drift (mm).
    RmsDrift,
    /// Peak roof displacement (mm), time domain.
    PeakTopDisplacement,
    /// Largest peak inter-storey drift (mm), time domain.
    PeakDrift,
    /// Largest peak absolute floor acceleration (m/s²), time domain.
    PeakAcceleration,
    /// The roof displacement (RMS or peak, mm) with a penalty on TMD strokes above
    /// `stroke_limit`.
    StrokeLimited,
}

/// The statistic over synthetic records.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum StatisticName {
    /// The mean over the records.
    #[default]
    #[serde(rename = "mean")]
    Mean,
    /// Mean + κ·std over the records.
    #[serde(rename = "mean+std")]
    MeanPlusStd,
    /// The quantile q over the records.
    #[serde(rename = "quantile")]
    Quantile,
}

/// A building simulation config: `[building]`, `[[tmd]]` (fixed TMDs) and `[excitation]`
/// at the top level, and the seed of synthetic records.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulateBuildingConfig {
    /// Seed of synthetic records without their own. Defaults to 0.
    pub seed: u64,
    /// `[building]`.
    pub building: BuildingConfig,
    /// `[[tmd]]`.
    pub tmd: Vec<TmdConfig>,
    /// `[excitation]`.
    pub excitation: ExcitationConfig,
}

/// One objective of a multi-objective `building-tmd`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BuildingParetoObjective {
    /// Total TMD mass (kg).
    #[serde(alias = "tmd_mass")]
    TmdMass,
    /// RMS roof displacement (mm).
    RmsTopDisplacement,
    /// Largest RMS inter-storey drift (mm).
    RmsDrift,
    /// Peak roof displacement (mm), time domain.
    PeakTopDisplacement,
    /// Largest peak inter-storey drift (mm), time domain.
    PeakDrift,
    /// Largest peak absolute floor acceleration (m/s²), time domain.
    PeakAcceleration,
    /// Largest TMD stroke (mm): RMS (stationary) or peak (records).
    #[serde(alias = "max-stroke")]
    Stroke,
}

impl crate::front::FrontObjective for BuildingParetoObjective {
    /// The name in outputs, with its unit.
    fn output_name(self) -> &'static str {
        match self {
            Self::TmdMass => "tmd_mass_kg",
            Self::RmsTopDisplacement => "rms_top_displacement_mm",
            Self::RmsDrift => "rms_max_drift_mm",
            Self::PeakTopDisplacement => "peak_top_displacement_mm",
            Self::PeakDrift => "peak_max_drift_mm",
            Self::PeakAcceleration => "peak_max_acceleration_m_s2",
            Self::Stroke => "max_stroke_mm",
        }
    }
}

impl BuildingParetoObjective {
    /// Whether it is a peak of a time-domain response.
    pub(crate) fn is_peak(self) -> bool {
        matches!(
            self,
            Self::PeakTopDisplacement | Self::PeakDrift | Self::PeakAcceleration
        )
    }
}
