//! The single-degree-of-freedom oscillator with a TMD (Den Hartog's structure), as a
//! problem (`sdof-tmd`: the TMD's frequency and damping ratios that minimise the peak
//! amplification under a harmonic force) and as a [`Structure`] (`simulate` and `design`
//! of a config with an `[oscillator]` section). The physics is
//! [`tmdopt_structures::oscillator`]: closed form, microseconds per design, so it is the
//! cheapest TMD benchmark with a checkable answer (the fixed points of Den Hartog).
//!
//! Added as the third structure on the plugin path: this file, the physics module, one
//! line in [`crate::catalogue`], one in [`crate::structures`], configs and docs.

use serde::{Deserialize, Serialize};
use tmdopt_algorithms::{Bounds, EvalError, Objective, Problem, Report, SingleObjective};
use tmdopt_structures::oscillator::{Oscillator, Tmd};
use tmdopt_structures::tmd::{den_hartog, warburton};

use crate::build::{BuildContext, Files, ProblemConfig};
use crate::error::ConfigError;
use crate::structure::output::{csv_bytes, q};
use crate::structure::toml_input::parse_toml;
use crate::structure::{
    ConfigText, DesignOutcome, DesignRequest, Figure, Flag, InputError, OutputFile, Prepared,
    Quantity, Section, SimulateFlags, Simulation, Structure, TuningRule,
};

/// `[oscillator]`: the main system. Every key is optional.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OscillatorConfig {
    /// Mass M (kg). Defaults to 1.
    pub mass: f64,
    /// Stiffness K (N/m). Defaults to 1 (ω_n = 1 rad/s with M = 1).
    pub stiffness: f64,
    /// Damping ratio ζ (–). Defaults to 0 (Den Hartog's undamped main system).
    pub damping_ratio: f64,
}

impl Default for OscillatorConfig {
    fn default() -> Self {
        Self {
            mass: 1.0,
            stiffness: 1.0,
            damping_ratio: 0.0,
        }
    }
}

impl OscillatorConfig {
    /// The validated oscillator; errors name `oscillator.<field>`.
    pub fn check(&self) -> Result<Oscillator, ConfigError> {
        Oscillator::new(self.mass, self.stiffness, self.damping_ratio)
            .map_err(|e| ConfigError::from(e).under("oscillator"))
    }
}

/// The frequencies a peak is sought over, as multiples of ω_n, and the grid that
/// brackets it (refined to the curve's maximum).
const BAND: (f64, f64) = (0.5, 1.5);
const POINTS: usize = 2001;

/// `[problem]` of `sdof-tmd`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SdofTmdConfig {
    /// `[problem.oscillator]`.
    pub oscillator: OscillatorConfig,
    /// TMD mass over the main mass, μ (–). Defaults to 0.05.
    pub mass_ratio: f64,
    /// Bounds of the TMD's frequency ratio f = ω_TMD/ω_n. Defaults to [0.7, 1.3].
    pub frequency_ratio_bounds: [f64; 2],
    /// Bounds of the TMD's damping ratio ζ_TMD. Defaults to [0, 0.4].
    pub damping_ratio_bounds: [f64; 2],
}

impl Default for SdofTmdConfig {
    fn default() -> Self {
        Self {
            oscillator: OscillatorConfig::default(),
            mass_ratio: 0.05,
            frequency_ratio_bounds: [0.7, 1.3],
            damping_ratio_bounds: [0.0, 0.4],
        }
    }
}

fn bounds(field: &str, b: [f64; 2]) -> Result<Bounds, ConfigError> {
    if b[0] < 0.0 {
        return Err(ConfigError::param(
            field,
            format!("must be non-negative, got {:?}", b),
        ));
    }
    Bounds::new(b[0], b[1]).map_err(|e| ConfigError::param(field, e.to_string()))
}

impl ProblemConfig for SdofTmdConfig {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn Problem>, ConfigError> {
        let oscillator = self.oscillator.check()?;
        if !(self.mass_ratio > 0.0 && self.mass_ratio <= 1.0) {
            return Err(ConfigError::param(
                "mass_ratio",
                format!("must be in (0, 1], got {}", self.mass_ratio),
            ));
        }
        Ok(Box::new(SdofTmd {
            bounds: vec![
                bounds("frequency_ratio_bounds", self.frequency_ratio_bounds)?,
                bounds("damping_ratio_bounds", self.damping_ratio_bounds)?,
            ],
            tmd_mass: self.mass_ratio * oscillator.mass(),
            oscillator,
        }))
    }
}

/// `sdof-tmd`: the peak amplification of the oscillator with one TMD of the configured
/// mass, as a function of its frequency ratio and damping ratio.
#[derive(Debug)]
pub struct SdofTmd {
    oscillator: Oscillator,
    tmd_mass: f64,
    bounds: Vec<Bounds>,
}

impl SdofTmd {
    /// The TMD of design `x` = (f, ζ).
    fn tmd(&self, x: &[f64]) -> Tmd {
        let w = x[0] * self.oscillator.omega();
        Tmd {
            at: 1,
            mass: self.tmd_mass,
            k: self.tmd_mass * w * w,
            c: 2.0 * x[1] * self.tmd_mass * w,
        }
    }
}

impl Problem for SdofTmd {
    fn name(&self) -> String {
        "sdof-tmd".into()
    }
    fn bounds(&self) -> &[Bounds] {
        &self.bounds
    }
    fn objective(&self) -> Objective<'_> {
        Objective::Single(self)
    }
    fn variable_names(&self) -> Vec<String> {
        vec!["tmd.f".into(), "tmd.zeta".into()]
    }
    /// Den Hartog's tuning, the classical answer to start from.
    fn initial_points(&self) -> Vec<Vec<f64>> {
        let (f, z) = den_hartog(self.tmd_mass / self.oscillator.mass());
        let p = [f, z];
        vec![p
            .iter()
            .zip(&self.bounds)
            .map(|(v, b)| b.clamp(*v))
            .collect()]
    }
    fn as_report(&self) -> Option<&dyn Report> {
        Some(self)
    }
}

impl SingleObjective for SdofTmd {
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        Ok(self
            .oscillator
            .peak(&[self.tmd(x)], BAND.0, BAND.1, POINTS)
            .0)
    }
}

impl Report for SdofTmd {
    fn metrics(&self, x: &[f64]) -> Vec<(String, f64)> {
        let t = self.tmd(x);
        let (peak, at) = self.oscillator.peak(&[t], BAND.0, BAND.1, POINTS);
        vec![
            ("peak_amplification".into(), peak),
            ("peak_frequency_ratio".into(), at / self.oscillator.omega()),
            ("tmd_k".into(), t.k),
            ("tmd_c".into(), t.c),
        ]
    }
}

/// The oscillator as a [`Structure`].
#[derive(Debug, Clone, Copy)]
pub struct OscillatorStructure;

/// `[[tmd]]` of an oscillator config.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TmdConfig {
    /// Mass (kg).
    pub mass: f64,
    /// Stiffness (N/m).
    pub k: f64,
    /// Damping (N·s/m).
    #[serde(default)]
    pub c: f64,
}

/// A simulate config of the oscillator.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulateOscillatorConfig {
    /// `[oscillator]`.
    pub oscillator: OscillatorConfig,
    /// `[[tmd]]`.
    pub tmd: Vec<TmdConfig>,
}

/// The JSON of `simulate` for an oscillator, in [`FIELDS`] order.
#[derive(Debug, Serialize)]
struct Report1 {
    tmdopt_version: &'static str,
    natural_frequency_hz: f64,
    peak_amplification: f64,
    peak_frequency_hz: f64,
    tmd_frequency_ratio: Vec<f64>,
    tmd_damping_ratio: Vec<f64>,
    config: SimulateOscillatorConfig,
}

const FIELDS: &[Quantity] = &[
    q("tmdopt_version", "text", "tmdopt version"),
    q(
        "natural_frequency_hz",
        "Hz",
        "the bare oscillator's frequency",
    ),
    q(
        "peak_amplification",
        "–",
        "largest |X|·K/F over 0.5–1.5 ω_n",
    ),
    q("peak_frequency_hz", "Hz", "its frequency"),
    q("tmd_frequency_ratio", "–", "per TMD, √(k/m)/ω_n"),
    q("tmd_damping_ratio", "–", "per TMD, c/(2√(km))"),
    q("config", "table", "the config as simulated"),
];

struct Ready(SimulateOscillatorConfig, String);

impl Prepared for Ready {
    fn identity(&self) -> serde_json::Value {
        serde_json::to_value(&self.0).expect("a config serialises")
    }
    fn notes(&self) -> Vec<String> {
        Vec::new()
    }
    fn run(self: Box<Self>) -> Result<Simulation, InputError> {
        let Ready(cfg, origin) = *self;
        let bad = |e: ConfigError| InputError::new(format!("{origin}: {e}"));
        let o = cfg.oscillator.check().map_err(bad)?;
        let tmds: Vec<Tmd> = cfg
            .tmd
            .iter()
            .map(|t| Tmd {
                at: 1,
                mass: t.mass,
                k: t.k,
                c: t.c,
            })
            .collect();
        o.check_tmds(&tmds).map_err(|e| bad(ConfigError::from(e)))?;
        let tau = 2.0 * std::f64::consts::PI;
        let (peak, at) = o.peak(&tmds, BAND.0, BAND.1, POINTS);
        let report = Report1 {
            tmdopt_version: crate::VERSION,
            natural_frequency_hz: o.omega() / tau,
            peak_amplification: peak,
            peak_frequency_hz: at / tau,
            tmd_frequency_ratio: tmds
                .iter()
                .map(|t| (t.k / t.mass).sqrt() / o.omega())
                .collect(),
            tmd_damping_ratio: tmds
                .iter()
                .map(|t| t.c / (2.0 * (t.k * t.mass).sqrt()))
                .collect(),
            config: cfg,
        };
        #[derive(Serialize)]
        struct Row {
            frequency_hz: f64,
            amplification: f64,
        }
        let rows: Vec<Row> = (0..POINTS)
            .map(|i| {
                let w = o.omega() * (BAND.0 + (BAND.1 - BAND.0) * i as f64 / (POINTS - 1) as f64);
                Row {
                    frequency_hz: w / tau,
                    amplification: o.amplification(&tmds, w),
                }
            })
            .collect();
        let points = rows
            .iter()
            .map(|r| (r.frequency_hz, r.amplification))
            .collect();
        let text = format!(
            "oscillator           f_n = {} Hz\npeak amplification   {} at {} Hz",
            crate::text::number(report.natural_frequency_hz),
            crate::text::number(peak),
            crate::text::number(report.peak_frequency_hz)
        );
        Ok(Simulation {
            json: serde_json::to_string_pretty(&report)
                .map_err(|e| InputError::new(e.to_string()))?,
            text,
            messages: Vec::new(),
            files: vec![
                OutputFile::Csv {
                    name: "frf.csv".into(),
                    bytes: csv_bytes(&rows).map_err(InputError::new)?,
                },
                OutputFile::Figure(
                    Figure::new("frf.svg", "Frequency response", "frequency (Hz)", "|X|·K/F")
                        .with("main mass", points),
                ),
            ],
        })
    }
}

impl Structure for OscillatorStructure {
    fn name(&self) -> &'static str {
        "oscillator"
    }
    fn section(&self) -> &'static str {
        "oscillator"
    }
    fn problems(&self) -> &'static [&'static str] {
        &["sdof-tmd"]
    }
    fn flags(&self) -> &'static [Flag] {
        &[]
    }
    fn set_in_file(&self) -> &'static str {
        "[oscillator] and [[tmd]]"
    }
    fn outputs(&self) -> &'static [Quantity] {
        FIELDS
    }
    fn out_files(&self) -> &'static [(&'static str, &'static str)] {
        &[
            (
                "frf.csv",
                "frequency_hz, amplification: the main mass's frequency response",
            ),
            ("result.json", "the object --json prints"),
            ("frf.svg", "the frequency response"),
        ]
    }
    fn prepare<'f>(
        &self,
        config: Option<ConfigText<'_>>,
        _flags: &SimulateFlags,
        _files: &'f (dyn Files + Sync),
    ) -> Result<Box<dyn Prepared + 'f>, InputError> {
        let c = config.ok_or_else(|| {
            InputError::new("an oscillator simulation needs a config with an [oscillator] section")
        })?;
        let cfg: SimulateOscillatorConfig = parse_toml(c.text, c.origin)?;
        Ok(Box::new(Ready(cfg, c.origin.to_string())))
    }
    fn design(
        &self,
        section: Option<Section<'_>>,
        request: &DesignRequest,
    ) -> Result<DesignOutcome, InputError> {
        if request.node.is_some() || request.floor.is_some() {
            return Err(InputError::new(
                "--node, --floor: an oscillator has one mass; its TMD hangs from it",
            ));
        }
        let cfg: OscillatorConfig = match section {
            Some(s) => parse_toml(s.text, s.origin)?,
            None => OscillatorConfig::default(),
        };
        let o = cfg.check().map_err(|e| InputError::new(e.to_string()))?;
        let mass = request.mass.unwrap_or(0.05 * o.mass());
        let mu = mass / o.mass();
        let (f, zeta) = match request.method {
            TuningRule::DenHartog => den_hartog(mu),
            TuningRule::Warburton => warburton(mu),
            m => {
                return Err(InputError::new(format!(
                "--method: {} is a rule for buildings; an oscillator takes den-hartog or warburton",
                m.name()
            )))
            }
        };
        let w = f * o.omega();
        let (k, c) = (mass * w * w, 2.0 * zeta * mass * w);
        let json = serde_json::json!({
            "method": request.method.name(), "mass": mass, "k": k, "c": c, "mu": mu,
            "f": f, "zeta": zeta, "omega": o.omega(), "tmdopt_version": crate::VERSION,
        });
        Ok(DesignOutcome {
            json: serde_json::to_string_pretty(&json).map_err(|e| InputError::new(e.to_string()))?,
            text: format!(
                "{} TMD: m = {mass:.4} kg, k = {k:.6e} N/m, c = {c:.6e} N s/m (mu = {mu:.5}, f = {f:.5}, zeta = {zeta:.5})",
                request.method.name()
            ),
            warnings: Vec::new(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::build::NoFiles;

    /// The problem's cost is the oscillator's peak: at Den Hartog's tuning it lies just
    /// above the fixed-point height √(1 + 2/μ) (the physics test checks the fixed points
    /// themselves), a detuned TMD costs more, and the suggested start is Den Hartog's.
    #[test]
    fn sdof_tmd_costs_the_peak_amplification() {
        let p = SdofTmdConfig::default()
            .build(&BuildContext {
                seed: 0,
                files: &NoFiles,
            })
            .unwrap();
        let start = p.initial_points().remove(0);
        let (f, z) = den_hartog(0.05);
        assert_eq!(start, vec![f, z]);
        let at_dh = p.evaluate(&start).unwrap();
        let fixed = (1.0f64 + 2.0 / 0.05).sqrt();
        assert!(
            at_dh >= fixed * (1.0 - 1e-9) && at_dh < 1.01 * fixed,
            "{at_dh}"
        );
        assert!(p.evaluate(&[1.1 * f, z]).unwrap() > 1.3 * fixed);
        let e = SdofTmdConfig {
            mass_ratio: 0.0,
            ..Default::default()
        }
        .build(&BuildContext {
            seed: 0,
            files: &NoFiles,
        })
        .err()
        .unwrap();
        assert_eq!(e.to_string(), "mass_ratio: must be in (0, 1], got 0");
    }
}
