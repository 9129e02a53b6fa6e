//! `bridge-tmd` by superposition of the trains' axles: the train loads of every case,
//! built once, and the performances of a design from the superposed kernel
//! ([`Crossing::superposed_batch`]).

use rayon::prelude::*;

use super::{BridgeTmd, Performance};
use crate::bridge::model::system::{Crossing, Peaks, Tmd, TrainLoads};
use crate::error::ConfigError;
use tmdopt_structures::ModelError;

impl BridgeTmd {
    /// Evaluates the crossings by superposition of the train's axles
    /// ([`Crossing::superposed`]: the step-by-step numbers to rounding, a fraction of the
    /// cost) or step by step. `None` (the default of the configs): superposition where it
    /// applies, a train of moving forces; `Some(true)` on a vehicle with tyres is an
    /// error naming `superposition`.
    pub fn with_superposition(mut self, on: Option<bool>) -> Result<Self, ConfigError> {
        let all = || std::iter::once(&self.crossing).chain(self.others.iter().map(|c| &c.crossing));
        let applies = all().all(Crossing::superposable);
        if on == Some(true) && !self.placements.is_empty() {
            return Err(ConfigError::param(
                "superposition",
                "the axles' loads depend on the TMDs' nodes, which a placed TMD (`node = \
                 { from, to }` or `nodes`) changes from design to design: set \
                 superposition = false",
            ));
        }
        let placed = !self.placements.is_empty()
            || self.parameters.as_ref().is_some_and(|p| !p.fixed_nodes());
        if on == Some(true) && placed {
            return Err(ConfigError::param(
                "superposition",
                "the axles' loads depend on the TMDs' nodes, which a mass budget's node \
                 variables or number of TMDs change from design to design: set \
                 superposition = false",
            ));
        }
        let applies = applies && !placed;
        if on == Some(true) && !applies {
            return Err(ConfigError::param(
                "superposition",
                "applies to trains of moving forces only (a vehicle on tyres runs step by \
                 step): set superposition = false",
            ));
        }
        if !on.unwrap_or(applies) {
            self.superposed = None;
            return Ok(self);
        }
        let nodes: Vec<usize> = self.tmds.iter().map(|t| t.node).collect();
        let crossings: Vec<&Crossing> = all().collect();
        let loads = crossings
            .par_iter()
            .map(|c| c.train_loads(&nodes))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| ConfigError::param("superposition", e.to_string()))?;
        self.superposed = Some(loads);
        Ok(self)
    }

    /// Whether the crossings are evaluated by superposition.
    pub fn superposition(&self) -> bool {
        self.superposed.is_some()
    }

    /// The performance of `tmds` on every case (nominal first) by superposition, the
    /// cases [`LANES`](crate::bridge::model::system::LANES) at a time and the batches in parallel.
    pub(super) fn superposed_performances(
        &self,
        loads: &[TrainLoads],
        tmds: &[Tmd],
        deck: bool,
    ) -> Result<Vec<Performance>, ModelError> {
        let cases: Vec<(&Crossing, &TrainLoads, f64)> =
            std::iter::once((&self.crossing, self.d_static))
                .chain(self.others.iter().map(|c| (&c.crossing, c.d_static)))
                .zip(loads)
                .map(|((c, d), l)| (c, l, d))
                .collect();
        // Batches of similar length: the cases sorted by steps, longest first, cut into
        // chunks of LANES (each lane's result is independent of its batch).
        let mut order: Vec<usize> = (0..cases.len()).collect();
        order.sort_by_key(|&i| std::cmp::Reverse(cases[i].0.steps()));
        let chunks: Vec<&[usize]> = order.chunks(crate::bridge::model::system::LANES).collect();
        let got: Vec<Vec<(usize, Result<Peaks, ModelError>)>> = chunks
            .par_iter()
            .map(|chunk| {
                let batch: Vec<(&Crossing, &TrainLoads)> =
                    chunk.iter().map(|&i| (cases[i].0, cases[i].1)).collect();
                chunk
                    .iter()
                    .copied()
                    .zip(Crossing::superposed_batch(&batch, tmds, deck))
                    .collect()
            })
            .collect();
        let mut out: Vec<Option<Performance>> = vec![None; cases.len()];
        for (i, peaks) in got.into_iter().flatten() {
            let (c, _, d_static) = cases[i];
            out[i] = Some(from_peaks(peaks?, d_static, c));
        }
        Ok(out.into_iter().map(|p| p.expect("every case")).collect())
    }
}

/// The performance of a superposed crossing `c` of static deflection `d_static` (m) from
/// its peaks: what [`summarise`] gives of the step-by-step response (a moving force's
/// contact force is its load).
fn from_peaks(p: Peaks, d_static: f64, c: &Crossing) -> Performance {
    Performance {
        d_max: p.d_max,
        daf: p.d_max / d_static,
        max_acceleration: p.max_midspan_acceleration,
        max_deck_acceleration: p.max_deck_acceleration,
        max_stroke: p.tmd_max_stroke.iter().fold(0.0, |m, s| f64::max(m, *s)),
        tmd_max_stroke: p.tmd_max_stroke,
        tmd_max_force: p.tmd_max_force,
        min_contact_force: c.vehicle().axles.iter().map(|a| a.load).collect(),
        // Moving forces carry no car bodies.
        max_car_body_acceleration: None,
    }
}
