//! The building as a [`Structure`]: `tmdopt simulate` of a building config (a
//! `[building]` section: the responses per floor, printed or as JSON, and with `--out`
//! the files and figures) and `tmdopt design` (Den Hartog, Warburton, Sadek et al.,
//! Tsai–Lin).

use std::time::Instant;

use serde::Serialize;

use super::classical::{tune, Rule};
use super::config::{BuildingConfig, SimulateBuildingConfig};
use super::simulate::{simulate, Responses, Simulation};
use crate::build::Files;
use crate::structure::output::{csv_bytes, q, At, TmdDesign};
use crate::structure::toml_input::parse_toml;
use crate::structure::{
    ConfigText, DesignOutcome, DesignRequest, Figure, Flag, InputError, OutputFile, Prepared,
    Quantity, Section, SimulateFlags, Simulation as Output, Structure, TuningRule,
};
use crate::text::number;

/// A shear building under ground motion: a simulate config with a `[building]` section
/// (its `[excitation]`, `[[tmd]]`), the `building-tmd` problem.
#[derive(Debug, Clone, Copy)]
pub struct Building;

impl Structure for Building {
    fn name(&self) -> &'static str {
        "building"
    }
    fn section(&self) -> &'static str {
        "building"
    }
    fn problems(&self) -> &'static [&'static str] {
        &["building-tmd"]
    }
    fn flags(&self) -> &'static [Flag] {
        &[]
    }
    fn set_in_file(&self) -> &'static str {
        "[excitation] and [[tmd]]"
    }
    fn outputs(&self) -> &'static [Quantity] {
        FIELDS
    }
    fn out_files(&self) -> &'static [(&'static str, &'static str)] {
        &[
            (
                "floors.csv",
                "floor, displacement_mm, drift_mm, acceleration_m_s2 (RMS, or mean peak over records)",
            ),
            ("result.json", "the object --json prints"),
            ("profile.svg", "displacement and drift per floor"),
            (
                "history.csv",
                "records: time_s, ground_m_s2, top_displacement_mm, top_acceleration_m_s2 and tmdN_stroke_mm of the first record",
            ),
            ("history.svg", "records: roof displacement vs time (first record)"),
        ]
    }
    fn prepare<'f>(
        &self,
        config: Option<ConfigText<'_>>,
        _flags: &SimulateFlags,
        files: &'f (dyn Files + Sync),
    ) -> Result<Box<dyn Prepared + 'f>, InputError> {
        let c = config.ok_or_else(|| {
            InputError::new("a building simulation needs a config with a [building] section")
        })?;
        let cfg: SimulateBuildingConfig = parse_toml(c.text, c.origin)?;
        Ok(Box::new(Ready {
            cfg,
            origin: c.origin.to_string(),
            files,
        }))
    }
    fn design(
        &self,
        section: Option<Section<'_>>,
        request: &DesignRequest,
    ) -> Result<DesignOutcome, InputError> {
        let s = section.ok_or_else(|| {
            InputError::new("a building design needs a config with a [building] section")
        })?;
        design(s, request)
    }
}

/// A parsed building config, ready to run.
struct Ready<'f> {
    cfg: SimulateBuildingConfig,
    origin: String,
    files: &'f (dyn Files + Sync),
}

impl Prepared for Ready<'_> {
    fn identity(&self) -> serde_json::Value {
        serde_json::to_value(&self.cfg).expect("a config serialises")
    }
    fn notes(&self) -> Vec<String> {
        Vec::new()
    }
    fn run(self: Box<Self>) -> Result<Output, InputError> {
        let start = Instant::now();
        let sim = simulate(&self.cfg, self.files)
            .map_err(|e| InputError::new(format!("{}: {e}", self.origin)))?;
        let wall_s = start.elapsed().as_secs_f64();
        let messages = sim
            .warnings
            .iter()
            .map(|w| format!("warning: {w}"))
            .collect();
        let report = BuildingReport::new(&sim, self.cfg, wall_s);
        Ok(Output {
            json: serde_json::to_string_pretty(&report)
                .map_err(|e| InputError::new(e.to_string()))?,
            text: report.text(),
            messages,
            files: files(&sim).map_err(InputError::new)?,
        })
    }
}

/// Responses of one kind per floor in report units: mm, m/s², kN.
#[derive(Debug, Serialize)]
struct Floors {
    displacement_mm: Vec<f64>,
    drift_mm: Vec<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    drift_ratio: Option<Vec<f64>>,
    acceleration: Vec<f64>,
    base_shear_kn: f64,
    tmd_stroke_mm: Vec<f64>,
}

fn floors(r: &Responses) -> Floors {
    let mm = |v: &[f64]| v.iter().map(|x| x * 1e3).collect();
    Floors {
        displacement_mm: mm(&r.displacement),
        drift_mm: mm(&r.drift),
        drift_ratio: r.drift_ratio.clone(),
        acceleration: r.acceleration.clone(),
        base_shear_kn: r.base_shear * 1e-3,
        tmd_stroke_mm: mm(&r.stroke),
    }
}

/// Every field of [`BuildingReport`]'s JSON, in its order (the `rms_…` fields for
/// stationary excitation, the `peak_…` and `record_rms` for records).
const FIELDS: &[Quantity] = &[
    q("tmdopt_version", "text", "tmdopt version"),
    q("domain", "text", "frequency (stationary) or time (records)"),
    q(
        "frequencies_hz",
        "Hz",
        "natural frequencies of the bare building",
    ),
    q(
        "frequencies_with_tmds_hz",
        "Hz",
        "undamped frequencies with the TMDs",
    ),
    q(
        "rms_displacement_mm",
        "mm",
        "stationary: RMS displacement per floor",
    ),
    q("rms_drift_mm", "mm", "stationary: RMS drift per storey"),
    q(
        "rms_acceleration",
        "m/s²",
        "stationary: RMS absolute acceleration per floor",
    ),
    q(
        "peak_displacement_mm",
        "mm",
        "records: mean peak displacement per floor",
    ),
    q("peak_drift_mm", "mm", "records: mean peak drift per storey"),
    q(
        "peak_acceleration",
        "m/s²",
        "records: mean peak acceleration per floor",
    ),
    q("tmd_stroke_mm", "mm", "per TMD: RMS or mean peak stroke"),
    q("base_shear_kn", "kN", "RMS or mean peak base shear"),
    q("drift_ratio", "–", "per storey: drift / storey height"),
    q(
        "record_rms",
        "table",
        "records: RMS over the samples of every response",
    ),
    q("tmd_frequency_ratio", "–", "per TMD, √(k/m)/ω₁"),
    q("tmd_damping_ratio", "–", "per TMD, c/(2√(k·m))"),
    q("records", "–", "number of records (0: stationary)"),
    q("warnings", "text", "caveats, also on stderr"),
    q("wall_s", "s", "wall time"),
    q("config", "table", "the config as simulated"),
];

/// The JSON of `tmdopt simulate` for a building. Field names are a public contract.
#[derive(Debug, Serialize)]
pub struct BuildingReport {
    tmdopt_version: &'static str,
    /// `frequency` (stationary, exact RMS) or `time` (records).
    domain: &'static str,
    /// Bare building's natural frequencies (Hz), ascending.
    frequencies_hz: Vec<f64>,
    /// With the TMDs (undamped, Hz).
    frequencies_with_tmds_hz: Vec<f64>,
    /// Stationary: RMS per floor, lowest first (mm, mm, m/s²).
    #[serde(skip_serializing_if = "Option::is_none")]
    rms_displacement_mm: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    rms_drift_mm: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    rms_acceleration: Option<Vec<f64>>,
    /// Records: mean over the records of the peak per floor (mm, mm, m/s²).
    #[serde(skip_serializing_if = "Option::is_none")]
    peak_displacement_mm: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    peak_drift_mm: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    peak_acceleration: Option<Vec<f64>>,
    /// TMD strokes (mm): RMS (stationary) or mean peak (records).
    tmd_stroke_mm: Vec<f64>,
    /// Base shear (kN): RMS or mean peak.
    base_shear_kn: f64,
    /// Drift ratios per storey (with `heights`).
    #[serde(skip_serializing_if = "Option::is_none")]
    drift_ratio: Option<Vec<f64>>,
    /// Records: the RMS over the samples (mean over the records), every response.
    #[serde(skip_serializing_if = "Option::is_none")]
    record_rms: Option<Floors>,
    /// Each TMD's frequency ratio √(k/m)/ω₁ and damping ratio c/(2√(km)).
    tmd_frequency_ratio: Vec<f64>,
    tmd_damping_ratio: Vec<f64>,
    /// Number of records (0: stationary).
    records: usize,
    warnings: Vec<String>,
    wall_s: f64,
    config: SimulateBuildingConfig,
}

impl BuildingReport {
    fn new(sim: &Simulation, cfg: SimulateBuildingConfig, wall_s: f64) -> Self {
        let main = sim.rms.as_ref().or(sim.peak.as_ref()).map(floors);
        let main = main.expect("a simulation has RMS or peak responses");
        let stationary = sim.rms.is_some();
        let pick = |v: &Vec<f64>, want: bool| want.then(|| v.clone());
        Self {
            tmdopt_version: crate::VERSION,
            domain: if stationary { "frequency" } else { "time" },
            frequencies_hz: sim.frequencies_hz.clone(),
            frequencies_with_tmds_hz: sim.frequencies_with_tmds_hz.clone(),
            rms_displacement_mm: pick(&main.displacement_mm, stationary),
            rms_drift_mm: pick(&main.drift_mm, stationary),
            rms_acceleration: pick(&main.acceleration, stationary),
            peak_displacement_mm: pick(&main.displacement_mm, !stationary),
            peak_drift_mm: pick(&main.drift_mm, !stationary),
            peak_acceleration: pick(&main.acceleration, !stationary),
            tmd_stroke_mm: main.tmd_stroke_mm.clone(),
            base_shear_kn: main.base_shear_kn,
            drift_ratio: main.drift_ratio.clone(),
            record_rms: sim.record_rms.as_ref().map(floors),
            tmd_frequency_ratio: sim
                .tmds
                .iter()
                .map(|t| (t.k / t.mass).sqrt() / sim.omega1)
                .collect(),
            tmd_damping_ratio: sim
                .tmds
                .iter()
                .map(|t| t.c / (2.0 * (t.k * t.mass).sqrt()))
                .collect(),
            records: sim.records,
            warnings: sim.warnings.clone(),
            wall_s,
            config: cfg,
        }
    }

    fn text(&self) -> String {
        let kind = if self.records == 0 {
            "RMS (stationary, exact)".to_string()
        } else {
            format!("mean peak over {} record(s)", self.records)
        };
        let (d, dr, a) = if self.records == 0 {
            (
                &self.rms_displacement_mm,
                &self.rms_drift_mm,
                &self.rms_acceleration,
            )
        } else {
            (
                &self.peak_displacement_mm,
                &self.peak_drift_mm,
                &self.peak_acceleration,
            )
        };
        let (d, dr, a) = (
            d.as_deref().unwrap_or(&[]),
            dr.as_deref().unwrap_or(&[]),
            a.as_deref().unwrap_or(&[]),
        );
        let f: Vec<String> = self
            .frequencies_hz
            .iter()
            .take(5)
            .map(|v| number(*v))
            .collect();
        let mut s = format!(
            "building: {} floors, first frequencies {} Hz\nresponses: {kind}\nfloor  displacement_mm  drift_mm  acceleration_m_s2\n",
            d.len(),
            f.join(", ")
        );
        for i in (0..d.len()).rev() {
            s += &format!(
                "{:>5}  {:>15}  {:>8}  {:>17}\n",
                i + 1,
                number(d[i]),
                number(dr[i]),
                number(a[i])
            );
        }
        s += &format!("base shear {} kN", number(self.base_shear_kn));
        for (i, st) in self.tmd_stroke_mm.iter().enumerate() {
            s += &format!(
                "\ntmd[{i}]: stroke {} mm, f = {}, zeta = {}",
                number(*st),
                number(self.tmd_frequency_ratio[i]),
                number(self.tmd_damping_ratio[i])
            );
        }
        s
    }
}

#[derive(Serialize)]
struct FloorRow {
    floor: usize,
    displacement_mm: f64,
    drift_mm: f64,
    acceleration_m_s2: f64,
}

/// `floors.csv`, `profile.svg`, and for records `history.csv` and `history.svg`.
fn files(sim: &Simulation) -> Result<Vec<OutputFile>, String> {
    let main = sim.rms.as_ref().or(sim.peak.as_ref()).map(floors);
    let main = main.expect("a simulation has RMS or peak responses");
    let rows: Vec<FloorRow> = (0..main.displacement_mm.len())
        .map(|i| FloorRow {
            floor: i + 1,
            displacement_mm: main.displacement_mm[i],
            drift_mm: main.drift_mm[i],
            acceleration_m_s2: main.acceleration[i],
        })
        .collect();
    let by_floor = |v: &[f64]| -> Vec<(f64, f64)> {
        v.iter()
            .enumerate()
            .map(|(i, x)| (*x, (i + 1) as f64))
            .collect()
    };
    let what = if sim.rms.is_some() {
        "RMS"
    } else {
        "mean peak"
    };
    let mut out = vec![
        OutputFile::Csv {
            name: "floors.csv".into(),
            bytes: csv_bytes(&rows)?,
        },
        OutputFile::Figure(
            Figure::new(
                "profile.svg",
                &format!("Floor responses ({what})"),
                "mm",
                "floor",
            )
            .with("displacement", by_floor(&main.displacement_mm))
            .with("drift", by_floor(&main.drift_mm)),
        ),
    ];
    if let Some(h) = &sim.histories {
        let mut header = vec![
            "time_s".to_string(),
            "ground_m_s2".into(),
            "top_displacement_mm".into(),
            "top_acceleration_m_s2".into(),
        ];
        header.extend((0..h.strokes.len()).map(|i| format!("tmd{i}_stroke_mm")));
        let e = |e: csv::Error| e.to_string();
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(&header).map_err(e)?;
        for k in 0..h.time.len() {
            let mut row = vec![
                h.time[k],
                h.ground[k],
                h.top_displacement[k] * 1e3,
                h.top_acceleration[k],
            ];
            row.extend(h.strokes.iter().map(|s| s[k] * 1e3));
            w.write_record(row.iter().map(|v| v.to_string()))
                .map_err(e)?;
        }
        out.push(OutputFile::Csv {
            name: "history.csv".into(),
            bytes: w.into_inner().map_err(|e| e.to_string())?,
        });
        out.push(OutputFile::Figure(
            Figure::new(
                "history.svg",
                "Roof displacement, first record",
                "time (s)",
                "displacement (mm)",
            )
            .with(
                "roof",
                h.time
                    .iter()
                    .zip(&h.top_displacement)
                    .map(|(t, x)| (*t, x * 1e3))
                    .collect(),
            ),
        ));
    }
    Ok(out)
}

/// `tmdopt design` for a building.
fn design(s: Section<'_>, request: &DesignRequest) -> Result<DesignOutcome, InputError> {
    if request.node.is_some() {
        return Err(InputError::new(
            "--node: applies to bridges; a building takes --floor",
        ));
    }
    let cfg: BuildingConfig = parse_toml(s.text, s.origin)?;
    let building = cfg.check().map_err(|e| s.error(e))?;
    let rule = match request.method {
        TuningRule::DenHartog => Rule::DenHartog,
        TuningRule::Warburton => Rule::Warburton,
        TuningRule::Sadek => Rule::Sadek,
        TuningRule::TsaiLin => Rule::TsaiLin,
    };
    let mass = request.mass.unwrap_or(0.03 * building.total_mass());
    let floor = request.floor.unwrap_or(building.floors());
    let t = tune(&building, rule, mass, floor).map_err(|e| InputError::new(format!("--{e}")))?;
    let mut warnings = Vec::new();
    if t.mu > 0.1 {
        warnings.push(format!(
            "--mass: {mass} kg gives mu = {:.3} > 0.1; the classical rules are meant for light TMDs",
            t.mu
        ));
    }
    let name = request.method.name();
    let r = TmdDesign {
        method: name,
        at: At::Floor(t.tmd.at),
        mass: t.tmd.mass,
        k: t.tmd.k,
        c: t.tmd.c,
        mu: t.mu,
        f: t.f,
        zeta: t.zeta,
        modal_mass: t.modal_mass,
        omega: t.omega,
        tmdopt_version: crate::VERSION,
    };
    Ok(DesignOutcome {
        json: serde_json::to_string_pretty(&r).map_err(|e| InputError::new(e.to_string()))?,
        text: format!(
            "{name} TMD on floor {}: m = {:.1} kg, k = {:.6e} N/m, c = {:.6e} N s/m (mu = {:.5}, f = {:.5}, zeta = {:.5})",
            t.tmd.at, t.tmd.mass, t.tmd.k, t.tmd.c, t.mu, t.f, t.zeta
        ),
        warnings,
    })
}
