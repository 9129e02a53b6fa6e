//! One crossing's responses (d_max, DAF, deck acceleration, end rotation, moment, φ'dyn) at one speed: shared by
//! `simulate --speed-range` and `assess`, neither of which depends on the other.

use serde::Serialize;

use super::en1991::{CrossingFactors, PhiPrimeDyn};
use crate::bridge::config::SimulateConfig;
use crate::bridge::model::system::{Peaks, Tmd, TrainLoads};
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
    /// Largest |end rotation| of the deck (rad); null for a vehicle on tyres.
    pub end_rotation_rad: Option<f64>,
    /// Largest |moment| at midspan of the longest span (kN·m); null for a vehicle on
    /// tyres.
    pub max_moment_knm: Option<f64>,
    /// φ'dyn of the midspan deflection (EN 1991-2 §6.4.6.5(3)); null for a vehicle on
    /// tyres.
    pub phi_prime_dyn_deflection: Option<f64>,
    /// φ'dyn of the end rotation.
    pub phi_prime_dyn_end_rotation: Option<f64>,
    /// φ'dyn of the midspan moment.
    pub phi_prime_dyn_moment: Option<f64>,
    /// A train of interacting coaches: the largest |vertical acceleration| of any car
    /// body (m/s²); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_car_body_acceleration_m_s2: Option<f64>,
    /// A train of interacting coaches: the smallest Q/Q₀ over its wheelsets.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_wheel_load_ratio: Option<f64>,
    /// A train of interacting coaches: the largest deck acceleration of the same axles
    /// as moving forces at this speed (m/s²; [`super::compare::MovingForces`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub moving_forces_max_deck_acceleration: Option<f64>,
    /// A train of interacting coaches: the added damping ratio with which moving forces
    /// give the interaction's deck acceleration (–); absent where none in [−ζ, 0.2] does.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub equivalent_added_damping_ratio: Option<f64>,
    /// The crossing's static peaks and φ'dyn, for the design value (not written).
    #[serde(skip)]
    pub factors: Option<CrossingFactors>,
}

/// One crossing of the config's bridge, vehicles and road at `speed` (m/s) with `tmds`:
/// d_max, DAF and the deck acceleration; by superposition of a train's axles where the
/// config allows it ([`SimulateConfig::superposed`]), else step by step.
pub fn row(
    cfg: &SimulateConfig,
    tmds: &[Tmd],
    speed: f64,
    files: &(dyn Files + Sync),
) -> Result<SweepRow, ConfigError> {
    Ok(rows(cfg, &[tmds.to_vec()], speed, files)?.remove(0))
}

/// [`row`] for every design of `designs` (their TMDs) on one crossing: the crossing, its
/// static deflection and its train loads (per set of TMD nodes) are built once.
pub fn rows(
    cfg: &SimulateConfig,
    designs: &[Vec<Tmd>],
    speed: f64,
    files: &(dyn Files + Sync),
) -> Result<Vec<SweepRow>, ConfigError> {
    rows_with(cfg, designs, speed, files, true)
}

/// [`row`] without the comparison with moving forces (its bisection costs a dozen
/// crossings): for the refinement of peaks between speeds, which reads only the deck.
pub fn row_without_comparison(
    cfg: &SimulateConfig,
    tmds: &[Tmd],
    speed: f64,
    files: &(dyn Files + Sync),
) -> Result<SweepRow, ConfigError> {
    Ok(rows_without_comparison(cfg, &[tmds.to_vec()], speed, files)?.remove(0))
}

/// [`rows`] without the comparison with moving forces: for `assess`, whose many
/// crossings read the deck, the car bodies and the wheels.
pub fn rows_without_comparison(
    cfg: &SimulateConfig,
    designs: &[Vec<Tmd>],
    speed: f64,
    files: &(dyn Files + Sync),
) -> Result<Vec<SweepRow>, ConfigError> {
    rows_with(cfg, designs, speed, files, false)
}

fn rows_with(
    cfg: &SimulateConfig,
    designs: &[Vec<Tmd>],
    speed: f64,
    files: &(dyn Files + Sync),
    compare: bool,
) -> Result<Vec<SweepRow>, ConfigError> {
    let c = SimulateConfig {
        speed,
        ..cfg.clone()
    };
    let (crossing, _) = c.build(files)?;
    let stat = crossing.static_peaks()?;
    let d_static = match stat {
        Some(p) => p.d_static,
        None => crossing.d_static()?,
    };
    let superposed = cfg.superposed(&crossing)?;
    let mut loads: Vec<(Vec<usize>, TrainLoads)> = Vec::new();
    let mut out = Vec::with_capacity(designs.len());
    for tmds in designs {
        let mut ride = None;
        let peaks = if superposed {
            let nodes: Vec<usize> = tmds.iter().map(|t| t.at).collect();
            let k = match loads.iter().position(|(n, _)| *n == nodes) {
                Some(k) => k,
                None => {
                    loads.push((nodes.clone(), crossing.train_loads(&nodes)?));
                    loads.len() - 1
                }
            };
            crossing.superposed(&loads[k].1, tmds, true)?
        } else {
            let r = crossing.simulate_deck(tmds)?;
            ride = super::Ride::of(&r, crossing.vehicle());
            Peaks::of_response(&r, tmds)
        };
        let factors = stat.and_then(|stat| {
            PhiPrimeDyn::of(&peaks, &stat).map(|phi_prime_dyn| CrossingFactors {
                speed,
                stat,
                phi_prime_dyn,
            })
        });
        let phi = factors.map(|f| f.phi_prime_dyn);
        let forces = match ride {
            Some(_) if compare => {
                let deck = peaks.max_deck_acceleration.map_or(0.0, |a| a.0);
                Some(super::compare::MovingForces::of(&c, tmds, deck, files)?)
            }
            _ => None,
        };
        out.push(SweepRow {
            speed,
            dynamic_max_mm: peaks.d_max * 1e3,
            daf: peaks.d_max / d_static,
            max_deck_acceleration: peaks.max_deck_acceleration.map_or(0.0, |a| a.0),
            end_rotation_rad: peaks.max_end_rotation,
            max_moment_knm: peaks.max_midspan_moment.map(|m| m * 1e-3),
            phi_prime_dyn_deflection: phi.map(|p| p.deflection),
            phi_prime_dyn_end_rotation: phi.map(|p| p.end_rotation),
            phi_prime_dyn_moment: phi.map(|p| p.moment),
            max_car_body_acceleration_m_s2: ride.as_ref().map(|r| r.max_body),
            min_wheel_load_ratio: ride.as_ref().map(|r| r.min_wheel_load_ratio),
            moving_forces_max_deck_acceleration: forces.map(|m| m.max_deck_acceleration),
            equivalent_added_damping_ratio: forces.and_then(|m| m.equivalent_added_damping_ratio),
            factors,
        });
    }
    Ok(out)
}
