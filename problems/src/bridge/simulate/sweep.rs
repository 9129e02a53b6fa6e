//! `tmdopt simulate --speed-range FROM:TO:STEP`: one crossing per speed, in parallel, and
//! the response against speed (the resonance curve of a railway bridge).

use rayon::prelude::*;
use serde::Serialize;

pub use super::crossing::SweepRow;
use crate::bridge::config::SimulateConfig;
use crate::bridge::model::system::Tmd;
use crate::build::Files;
use crate::structure::output::csv_bytes;
use crate::structure::{Figure, OutputFile};
use crate::ConfigError;

/// The largest value of a response over the sweep and the speed where it occurs.
#[derive(Debug, Clone, Serialize)]
pub struct AtSpeed {
    /// The largest value.
    pub value: f64,
    /// Its speed (m/s; the lowest where several tie).
    pub speed: f64,
}

/// The maxima of a sweep.
#[derive(Debug, Clone, Serialize)]
pub struct SweepMaxima {
    /// Of d_max (mm).
    pub dynamic_max_mm: AtSpeed,
    /// Of the DAF.
    pub daf: AtSpeed,
    /// Of the deck acceleration (m/s²).
    pub max_deck_acceleration: AtSpeed,
}

/// One crossing per speed of `speeds` (m/s) with the config's bridge, vehicles, road and
/// the TMDs `tmds`, in parallel; rows in speed order (the same on any thread count).
pub fn sweep(
    cfg: &SimulateConfig,
    tmds: &[Tmd],
    speeds: &[f64],
    files: &(dyn Files + Sync),
) -> Result<Vec<SweepRow>, ConfigError> {
    speeds
        .par_iter()
        .map(|&speed| super::crossing::row(cfg, tmds, speed, files))
        .collect()
}

/// The maxima of `rows` with their speeds.
pub fn maxima(rows: &[SweepRow]) -> SweepMaxima {
    let at = |f: fn(&SweepRow) -> f64| {
        let best = rows
            .iter()
            .fold(None::<&SweepRow>, |m, r| match m {
                Some(m) if f(m) >= f(r) => Some(m),
                _ => Some(r),
            })
            .expect("a sweep has at least one speed");
        AtSpeed {
            value: f(best),
            speed: best.speed,
        }
    };
    SweepMaxima {
        dynamic_max_mm: at(|r| r.dynamic_max_mm),
        daf: at(|r| r.daf),
        max_deck_acceleration: at(|r| r.max_deck_acceleration),
    }
}

/// `sweep.csv` and the figures `sweep_displacement.svg`, `sweep_acceleration.svg`
/// (response against speed).
pub fn files(rows: &[SweepRow]) -> Result<Vec<OutputFile>, String> {
    let pts = |f: fn(&SweepRow) -> f64| rows.iter().map(|r| (r.speed, f(r))).collect();
    Ok(vec![
        OutputFile::Csv {
            name: "sweep.csv".into(),
            bytes: csv_bytes(rows)?,
        },
        OutputFile::Figure(
            Figure::new(
                "sweep_displacement.svg",
                "Midspan deflection against speed",
                "speed (m/s)",
                "d_max (mm)",
            )
            .with("d_max", pts(|r| r.dynamic_max_mm)),
        ),
        OutputFile::Figure(
            Figure::new(
                "sweep_acceleration.svg",
                "Deck acceleration against speed",
                "speed (m/s)",
                "max |acceleration| (m/s²)",
            )
            .with("deck", pts(|r| r.max_deck_acceleration)),
        ),
    ])
}
