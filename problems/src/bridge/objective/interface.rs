//! `bridge-tmd` as a [`Problem`] with one cost ([`tmdopt_algorithms::SingleObjective`]):
//! its variables, classical seeds, cost and constraints.

use rayon::prelude::*;
use tmdopt_algorithms::{Bounds, EvalError, MultiValue, Problem, VariableType};

use super::{
    placement, replaces_worst, tmd_variable_names, tmd_variable_units, BridgeTmd, Method, Placement,
};
use crate::error::eval_error;

impl Problem for BridgeTmd {
    fn name(&self) -> String {
        "bridge-tmd".into()
    }

    fn bounds(&self) -> &[Bounds] {
        &self.bounds
    }

    fn variable_names(&self) -> Vec<String> {
        if let Some(p) = &self.parameters {
            return p.variable_names();
        }
        let mut names = tmd_variable_names(self.tmds.len());
        names.extend(placement::variable_names(&self.placements));
        names
    }

    fn variable_units(&self) -> Vec<&'static str> {
        if self.parameters.is_some() {
            // Ratios, shares, nodes and counts.
            return vec![""; self.bounds.len()];
        }
        let mut units = tmd_variable_units(self.tmds.len());
        units.resize(units.len() + self.placements.len(), "");
        units
    }

    fn variable_types(&self) -> Vec<VariableType> {
        if let Some(p) = &self.parameters {
            return p.variable_types();
        }
        let mut types = vec![VariableType::Continuous; 2 * self.tmds.len()];
        types.extend(self.placements.iter().map(Placement::variable_type));
        types
    }

    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    fn initial_points(&self) -> Vec<Vec<f64>> {
        if !self.seed_classical {
            return Vec::new();
        }
        [Method::DenHartog, Method::Warburton]
            .into_iter()
            .filter_map(|m| self.classical(m).ok())
            .collect()
    }

    fn objective(&self) -> tmdopt_algorithms::Objective<'_> {
        tmdopt_algorithms::Objective::Single(self)
    }

    fn as_report(&self) -> Option<&dyn tmdopt_algorithms::Report> {
        Some(self)
    }
}

impl tmdopt_algorithms::SingleObjective for BridgeTmd {
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        let p = self.performance(x).map_err(eval_error)?;
        Ok(self.cost(&p))
    }

    /// With an objective of d_max alone, [`LANES`](crate::bridge::model::system::LANES) designs
    /// at a time through each crossing (chunks of the population in parallel); the same
    /// costs as [`tmdopt_algorithms::SingleObjective::evaluate`], bit for bit.
    fn constraints(&self) -> usize {
        self.limits.len()
    }

    fn constraint_names(&self) -> Vec<String> {
        self.limits
            .iter()
            .map(|l| l.quantity.key().to_string())
            .collect()
    }

    /// The cost (the envelope's largest, as [`tmdopt_algorithms::SingleObjective::evaluate`])
    /// and every limit's `g = q/L − 1` over all crossings.
    fn evaluate_constrained(&self, x: &[f64]) -> Result<MultiValue, EvalError> {
        let all = self
            .performances(&self.tmds_at(x), self.needs_deck())
            .map_err(eval_error)?;
        let mut cost = self.cost(&all[0]);
        for p in &all[1..] {
            let c = self.cost(p);
            if replaces_worst(c, cost) {
                cost = c;
            }
        }
        Ok(MultiValue {
            objectives: vec![cost],
            constraints: self.limits.iter().map(|l| l.constraint(&all)).collect(),
        })
    }

    fn evaluate_batch(&self, xs: &[Vec<f64>], out: &mut [Result<f64, EvalError>]) {
        let Some(per_d_max) = self.d_max_cost().filter(|_| self.superposed.is_none()) else {
            xs.par_iter()
                .zip(out.par_iter_mut())
                .for_each(|(x, o)| *o = self.evaluate(x));
            return;
        };
        let chunk = crate::bridge::model::system::LANES;
        xs.par_chunks(chunk)
            .zip(out.par_chunks_mut(chunk))
            .for_each(|(xs, out)| {
                for (o, c) in out.iter_mut().zip(self.d_max_costs(xs, per_d_max)) {
                    *o = c;
                }
            });
    }
}
