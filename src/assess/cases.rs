//! The crossings of an assessment: one variant of the design at one speed (over the
//! envelope's trains), detuned TMDs, and fresh roads.

use rayon::prelude::*;
use tmdopt_problems::bridge::config::VehicleConfig;
use tmdopt_problems::bridge::config::{RoadClass, RoadConfig, SimulateConfig};
use tmdopt_problems::bridge::model::system::Tmd;
use tmdopt_problems::bridge::model::train::Train;
use tmdopt_problems::bridge::simulate::crossing::SweepRow;
use tmdopt_problems::ConfigError;

use super::en1991::TrainRows;
use super::{AssessConfig, Responses, RoadRow};
use crate::registry::DiskFiles;

/// The crossings of every design of `designs` at one speed: one per train (rail) or the
/// config's, each crossing built once for all the designs; per design the largest
/// responses over the trains, and every train's rows of the first two designs (the bare
/// bridge and the design).
pub(super) fn at_speed(
    cfg: &SimulateConfig,
    trains: &[Train],
    designs: &[Vec<Tmd>],
    speed: f64,
) -> Result<(Vec<Responses>, Vec<TrainRows>), ConfigError> {
    let one = |train: Option<Train>| -> Result<Vec<SweepRow>, ConfigError> {
        let c = match train {
            Some(t) => with_train(cfg, t),
            None => cfg.clone(),
        };
        // The comparison with moving forces is simulate's; assess reads the responses.
        tmdopt_problems::bridge::simulate::crossing::rows_without_comparison(
            &c, designs, speed, &DiskFiles,
        )
    };
    let responses = |rows: &[SweepRow]| -> Vec<Responses> {
        rows.iter()
            .map(|r| Responses {
                dynamic_max_mm: r.dynamic_max_mm,
                daf: r.daf,
                max_deck_acceleration: r.max_deck_acceleration,
                max_car_body_acceleration_m_s2: r.max_car_body_acceleration_m_s2,
                min_wheel_load_ratio: r.min_wheel_load_ratio,
            })
            .collect()
    };
    if trains.is_empty() {
        return Ok((responses(&one(None)?), Vec::new()));
    }
    let all: Vec<Vec<SweepRow>> = trains
        .par_iter()
        .map(|t| one(Some(*t)))
        .collect::<Result<_, _>>()?;
    let per_train = trains
        .iter()
        .zip(&all)
        .map(|(t, rows)| (t.name(), rows[0].clone(), rows[1].clone()))
        .collect();
    let mut it = all.iter().map(|rows| responses(rows));
    let first = it.next().expect("a train");
    let worst = it.fold(first, |acc, next| {
        acc.into_iter()
            .zip(next)
            .map(|(a, b)| Responses::max(a, b))
            .collect()
    });
    Ok((worst, per_train))
}

/// `cfg` with `train` as its vehicle (the envelope's crossings): as moving forces, or,
/// when the design's train interacts with the bridge, as the same coaches (model, coach
/// and track support) on the same `[track]`.
pub(super) fn with_train(cfg: &SimulateConfig, train: Train) -> SimulateConfig {
    let mut c = cfg.clone();
    c.vehicle = match cfg.vehicle.with_train(train) {
        Some(v) if cfg.vehicle.is_interaction() => v,
        _ => {
            // Moving forces: no rail profile under them.
            c.track = Default::default();
            VehicleConfig::moving_forces(train)
        }
    };
    c.vehicles.clear();
    c
}

pub(super) fn detuned(tmds: &[Tmd], f: f64, c: f64) -> Vec<Tmd> {
    tmds.iter()
        .map(|t| Tmd {
            k: t.k * f * f,
            c: t.c * c,
            ..*t
        })
        .collect()
}

/// Road bridges: the DAF over `a.roads` fresh roads of every class A–E at the config's
/// speed, without and with the TMDs.
pub(super) fn road_rows(
    cfg: &SimulateConfig,
    tmds: &[Tmd],
    a: &AssessConfig,
    limit: f64,
) -> Result<Vec<RoadRow>, ConfigError> {
    if a.roads == 0 {
        return Ok(Vec::new());
    }
    ['A', 'B', 'C', 'D', 'E']
        .par_iter()
        .map(|&class| {
            let dafs: Vec<(f64, f64)> = (0..a.roads as u64)
                .into_par_iter()
                .map(|i| {
                    let c = SimulateConfig {
                        road: RoadConfig {
                            class: RoadClass::Iso(class),
                            seed: a.seed + i,
                            contact_patch_m: cfg.road.contact_patch_m,
                            ..RoadConfig::default()
                        },
                        ..cfg.clone()
                    };
                    let (crossing, _) = c.build(&DiskFiles)?;
                    let d_static = crossing.d_static()?;
                    let without = crossing.d_max(&[])? / d_static;
                    let with = crossing.d_max(tmds)? / d_static;
                    Ok((without, with))
                })
                .collect::<Result<_, ConfigError>>()?;
            let (without, with): (Vec<f64>, Vec<f64>) = dafs.into_iter().unzip();
            let q = |v: &[f64]| [0.05, 0.5, 0.95].map(|p| tmdopt_algorithms::stats::quantile(v, p));
            let share =
                |v: &[f64]| v.iter().filter(|d| **d > limit).count() as f64 / v.len() as f64;
            Ok(RoadRow {
                class: class.to_string(),
                daf_quantiles_without: q(&without),
                daf_quantiles_with: q(&with),
                exceedance_without: share(&without),
                exceedance_with: share(&with),
                daf_without: without,
                daf_with: with,
            })
        })
        .collect()
}
