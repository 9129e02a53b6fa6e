//! `tmdopt simulate --config FILE` for a building config (a `[building]` section): the
//! responses per floor, printed or as JSON, and with `--out` the files and figures.

use std::path::Path;
use std::time::Instant;

use serde::Serialize;
use tmdopt_problems::building::config::SimulateBuildingConfig;
use tmdopt_problems::building::simulate::{simulate, Responses, Simulation};

use super::SimulateArgs;
use crate::config::read_toml;
use crate::error::InputError;
use crate::output::{csv_bytes, write_atomic};
use crate::plots::{line_chart, Chart, Series};
use crate::registry::DiskFiles;
use crate::text::number;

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

/// Refuses the bridge-only flags with a building config.
fn bridge_only_flag(args: &SimulateArgs) -> Option<&'static str> {
    [
        (args.design.is_some(), "--design"),
        (args.speed.is_some(), "--speed"),
        (args.dt.is_some(), "--dt"),
        (args.contact.is_some(), "--contact"),
        (args.smooth, "--smooth"),
        (args.road_class.is_some(), "--road-class"),
        (args.road_seed.is_some(), "--road-seed"),
        (args.road_harmonics.is_some(), "--road-harmonics"),
        (!args.tmd.is_empty(), "--tmd"),
        (args.dense, "--dense"),
        (args.modes.is_some(), "--modes"),
        (args.speed_range.is_some(), "--speed-range"),
    ]
    .into_iter()
    .find(|(set, _)| *set)
    .map(|(_, f)| f)
}

/// Runs `tmdopt simulate` on the building config at `path`.
pub fn simulate_building(args: &SimulateArgs, path: &Path) -> anyhow::Result<i32> {
    if let Some(flag) = bridge_only_flag(args) {
        return Err(InputError::new(format!(
            "{flag}: applies to bridge simulations; {} is a building config (set its [excitation] and [[tmd]] in the file)",
            path.display()
        ))
        .into());
    }
    let cfg: SimulateBuildingConfig = read_toml(path)?;
    if let Some(dir) = &args.out {
        let identity = [("config", serde_json::to_value(&cfg)?)];
        crate::output::claim_out_dir(dir, "result.json", &identity, args.force)?;
    }
    let start = Instant::now();
    let sim = simulate(&cfg, &DiskFiles)
        .map_err(|e| InputError::new(format!("{}: {e}", path.display())))?;
    let wall_s = start.elapsed().as_secs_f64();
    for w in &sim.warnings {
        errln!("warning: {w}");
    }
    let report = BuildingReport::new(&sim, cfg, wall_s);
    if let Some(dir) = &args.out {
        write_files(dir, &report, &sim)?;
    }
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&report)?)?;
    } else {
        outln!("{}", report.text())?;
    }
    Ok(0)
}

#[derive(Serialize)]
struct FloorRow {
    floor: usize,
    displacement_mm: f64,
    drift_mm: f64,
    acceleration_m_s2: f64,
}

fn write_files(dir: &Path, report: &BuildingReport, sim: &Simulation) -> anyhow::Result<()> {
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
    write_atomic(&dir.join("floors.csv"), &csv_bytes(&rows)?)?;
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
    line_chart(
        &dir.join("profile.svg"),
        &Chart {
            title: &format!("Floor responses ({what})"),
            x_label: "mm",
            y_label: "floor",
            log_y: false,
        },
        &[
            Series {
                name: "displacement",
                points: by_floor(&main.displacement_mm),
            },
            Series {
                name: "drift",
                points: by_floor(&main.drift_mm),
            },
        ],
        &[],
    )?;
    if let Some(h) = &sim.histories {
        let mut header = vec![
            "time_s".to_string(),
            "ground_m_s2".into(),
            "top_displacement_mm".into(),
            "top_acceleration_m_s2".into(),
        ];
        header.extend((0..h.strokes.len()).map(|i| format!("tmd{i}_stroke_mm")));
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(&header)?;
        for k in 0..h.time.len() {
            let mut row = vec![
                h.time[k],
                h.ground[k],
                h.top_displacement[k] * 1e3,
                h.top_acceleration[k],
            ];
            row.extend(h.strokes.iter().map(|s| s[k] * 1e3));
            w.write_record(row.iter().map(|v| v.to_string()))?;
        }
        write_atomic(&dir.join("history.csv"), &w.into_inner()?)?;
        line_chart(
            &dir.join("history.svg"),
            &Chart {
                title: "Roof displacement, first record",
                x_label: "time (s)",
                y_label: "displacement (mm)",
                log_y: false,
            },
            &[Series {
                name: "roof",
                points: h
                    .time
                    .iter()
                    .zip(&h.top_displacement)
                    .map(|(t, x)| (*t, x * 1e3))
                    .collect(),
            }],
            &[],
        )?;
    }
    // The index last: a failure before it leaves no result.json for files that are
    // missing (and the folder's previous result.json, if any, stays whole).
    write_atomic(
        &dir.join("result.json"),
        serde_json::to_string_pretty(report)?.as_bytes(),
    )?;
    Ok(())
}
