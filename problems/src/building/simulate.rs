//! One analysis of a building config (`tmdopt simulate` with a `[building]` section):
//! every response per floor, stationary (RMS) or for records (peaks, and the time
//! histories of the first record).

use super::config::{Excitation, SimulateBuildingConfig};
use super::history::Propagator;
use super::model::{Quantity, Tmd};
use super::stationary::rms;
use crate::build::Files;
use crate::error::ConfigError;

/// Per-floor responses (floor 1 first) and per-TMD strokes, in SI units (m, m/s², N).
/// For records, each value is the mean over the records of the peak.
#[derive(Debug, Clone, PartialEq)]
pub struct Responses {
    /// Floor displacement relative to the ground (m).
    pub displacement: Vec<f64>,
    /// Storey drift (m).
    pub drift: Vec<f64>,
    /// Storey drift ratio (drift / height), if heights are given.
    pub drift_ratio: Option<Vec<f64>>,
    /// Absolute floor acceleration (m/s²).
    pub acceleration: Vec<f64>,
    /// Base shear (N).
    pub base_shear: f64,
    /// TMD strokes (m).
    pub stroke: Vec<f64>,
}

/// The first record's time histories (every sample).
#[derive(Debug, Clone, PartialEq)]
pub struct Histories {
    /// Time (s).
    pub time: Vec<f64>,
    /// Ground acceleration (m/s²).
    pub ground: Vec<f64>,
    /// Roof displacement relative to the ground (m).
    pub top_displacement: Vec<f64>,
    /// Roof absolute acceleration (m/s²).
    pub top_acceleration: Vec<f64>,
    /// Each TMD's stroke (m).
    pub strokes: Vec<Vec<f64>>,
}

/// The result of one building analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// Bare building's frequencies (Hz), ascending.
    pub frequencies_hz: Vec<f64>,
    /// Undamped frequencies with the TMDs (Hz), ascending.
    pub frequencies_with_tmds_hz: Vec<f64>,
    /// The TMDs as checked.
    pub tmds: Vec<Tmd>,
    /// First circular frequency of the bare building (rad/s).
    pub omega1: f64,
    /// RMS responses (stationary excitation).
    pub rms: Option<Responses>,
    /// Mean over the records of the peak responses (records).
    pub peak: Option<Responses>,
    /// RMS over the samples, mean over the records (records).
    pub record_rms: Option<Responses>,
    /// Number of records (0 for stationary excitation).
    pub records: usize,
    /// Sampling step of the records (s).
    pub dt: Option<f64>,
    /// The first record's histories.
    pub histories: Option<Histories>,
    /// Caveats.
    pub warnings: Vec<String>,
}

fn split(v: &[f64], map: &super::model::ResponseMap, heights: Option<&[f64]>) -> Responses {
    let drift = v[map.range(Quantity::Drift)].to_vec();
    Responses {
        displacement: v[map.range(Quantity::Displacement)].to_vec(),
        drift_ratio: heights.map(|h| drift.iter().zip(h).map(|(d, h)| d / h).collect()),
        drift,
        acceleration: v[map.range(Quantity::Acceleration)].to_vec(),
        base_shear: v[map.range(Quantity::BaseShear)][0],
        stroke: v[map.range(Quantity::Stroke)].to_vec(),
    }
}

fn mean_of(vs: &[Vec<f64>]) -> Vec<f64> {
    let n = vs.len() as f64;
    (0..vs[0].len())
        .map(|i| vs.iter().map(|v| v[i]).sum::<f64>() / n)
        .collect()
}

/// Checks `cfg` (fields relative to the file's top level) and analyses it.
pub fn simulate(
    cfg: &SimulateBuildingConfig,
    files: &dyn Files,
) -> Result<Simulation, ConfigError> {
    let building = cfg.building.check()?;
    let n = building.floors();
    let tmds = cfg
        .tmd
        .iter()
        .enumerate()
        .map(|(i, t)| t.check(i, n))
        .collect::<Result<Vec<_>, _>>()?;
    let excitation = cfg.excitation.check(files, cfg.seed)?;
    let system = building.with_tmds(&tmds);
    let map = system.responses();
    let heights = building.heights();
    let mut sim = Simulation {
        frequencies_hz: building.frequencies_hz(),
        frequencies_with_tmds_hz: system.frequencies_hz(),
        omega1: building.modes().omega[0],
        tmds: tmds.clone(),
        rms: None,
        peak: None,
        record_rms: None,
        records: 0,
        dt: None,
        histories: None,
        warnings: Vec::new(),
    };
    match &excitation {
        Excitation::Stationary(s) => {
            let v = rms(&system, s);
            if v[..3 * n].iter().any(|x| !x.is_finite()) {
                sim.warnings.push(
                    "the building has no stationary response (infinite RMS): nothing damps it; give building.damping_ratio > 0 or damped TMDs".into(),
                );
            } else if v.iter().any(|x| !x.is_finite()) {
                sim.warnings.push(
                    "a TMD without a spring (k = 0) has no stationary stroke (infinite RMS)".into(),
                );
            }
            sim.rms = Some(split(&v, &map, heights));
        }
        Excitation::Records { dt, records, .. } => {
            let p = Propagator::new(&system, *dt);
            let top = n - 1;
            let series: Vec<usize> = [top, map.range(Quantity::Acceleration).end - 1]
                .into_iter()
                .chain(map.range(Quantity::Stroke))
                .collect();
            let runs: Vec<_> = records
                .iter()
                .enumerate()
                .map(|(i, a)| p.run(a, if i == 0 { &series } else { &[] }))
                .collect();
            let peaks: Vec<Vec<f64>> = runs.iter().map(|h| h.peak.clone()).collect();
            let rmss: Vec<Vec<f64>> = runs.iter().map(|h| h.rms.clone()).collect();
            sim.peak = Some(split(&mean_of(&peaks), &map, heights));
            sim.record_rms = Some(split(&mean_of(&rmss), &map, heights));
            sim.records = records.len();
            sim.dt = Some(*dt);
            let first = &runs[0].series;
            sim.histories = Some(Histories {
                time: (0..records[0].len()).map(|k| k as f64 * dt).collect(),
                ground: records[0].clone(),
                top_displacement: first[0].clone(),
                top_acceleration: first[1].clone(),
                strokes: first[2..].to_vec(),
            });
            let f_max = sim.frequencies_with_tmds_hz.last().copied().unwrap_or(0.0);
            if dt * f_max > 0.1 {
                sim.warnings.push(format!(
                    "excitation dt = {dt} s is more than a tenth of the shortest period ({:.3} s): peaks between samples may be missed by up to {:.1}% (1 − cos(π·dt·f)); excitation.output_substeps = N reads them N times per sample exactly",
                    1.0 / f_max,
                    (1.0 - (std::f64::consts::PI * dt * f_max).cos()) * 100.0
                ));
            }
        }
    }
    Ok(sim)
}
