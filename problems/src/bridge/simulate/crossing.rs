//! One crossing's responses (d_max, DAF, deck acceleration) at one speed: shared by
//! `simulate --speed-range` and `assess`, neither of which depends on the other.

use serde::Serialize;

use crate::bridge::config::SimulateConfig;
use crate::bridge::model::system::Tmd;
use crate::build::Files;
use crate::ConfigError;

/// One speed of a sweep.
#[derive(Debug, Clone, Serialize)]
pub struct SweepRow {
    /// Speed (m/s).
    pub speed: f64,
    /// d_max: largest downward midspan deflection (mm).
    pub dynamic_max_mm: f64,
    /// d_max / d_static at this speed.
    pub daf: f64,
    /// Largest |vertical acceleration| of any deck node (m/s²).
    pub max_deck_acceleration: f64,
}

/// One crossing of the config's bridge, vehicles and road at `speed` (m/s) with `tmds`:
/// d_max, DAF and the deck acceleration.
pub fn row(
    cfg: &SimulateConfig,
    tmds: &[Tmd],
    speed: f64,
    files: &(dyn Files + Sync),
) -> Result<SweepRow, ConfigError> {
    let c = SimulateConfig {
        speed,
        ..cfg.clone()
    };
    let (crossing, _) = c.build(files)?;
    let r = crossing.simulate_deck(tmds)?;
    let d_static = crossing.static_crossing()?.d_static();
    let d_max = r.d_max();
    Ok(SweepRow {
        speed,
        dynamic_max_mm: d_max * 1e3,
        daf: d_max / d_static,
        max_deck_acceleration: r.max_deck_acceleration().map_or(0.0, |a| a.0),
    })
}
