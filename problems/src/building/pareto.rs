//! `building-tmd` with several objectives (`objectives = ["tmd-mass", "rms-top-displacement",
//! "stroke"]`): the trade-off between TMD mass, the building's response and the TMDs'
//! stroke.
//!
//! The design variables are those of the single-objective problem: every TMD's k and c,
//! and its mass where its `[[problem.tmd]]` has `mass_bounds` (kg). Objectives (all
//! minimised): `tmd-mass` (total, kg), the responses of the single-objective problem
//! (`rms-top-displacement`, `rms-drift`, `peak-top-displacement`, `peak-drift` in mm,
//! `peak-acceleration` in m/s²) and `stroke` (the largest TMD stroke, mm: RMS for a
//! stationary excitation, peak for records). Over several records each response is the
//! configured `statistic` of the records' values, as for one objective.

use crate::front::{FrontObjective, FrontSource};
use tmdopt_algorithms::{Bounds, EvalError, Problem};

use super::config::BuildingParetoObjective;
use super::problem::{BuildingTmd, Summary};
use crate::error::ConfigError;

/// The value of objective `o` in one record's (or the stationary) responses.
fn value_of(o: BuildingParetoObjective, s: &Summary, time_domain: bool) -> f64 {
    use BuildingParetoObjective as O;
    match o {
        O::TmdMass => f64::NAN, // not a response
        O::RmsTopDisplacement => s.rms.top * 1e3,
        O::RmsDrift => s.rms.drift * 1e3,
        O::PeakTopDisplacement => s.peak.top * 1e3,
        O::PeakDrift => s.peak.drift * 1e3,
        O::PeakAcceleration => s.peak.acceleration,
        O::Stroke if time_domain => s.peak.stroke * 1e3,
        O::Stroke => s.rms.stroke * 1e3,
    }
}

/// `building-tmd` with several objectives.
#[derive(Debug, Clone)]
pub struct BuildingTmdFront {
    inner: BuildingTmd,
    objectives: Vec<BuildingParetoObjective>,
}

impl BuildingTmdFront {
    /// Checks the objectives against the problem (errors name `objectives`): 2 or 3,
    /// none twice, peaks only with records, `tmd-mass` only with a TMD whose mass is
    /// designed.
    pub fn new(
        inner: BuildingTmd,
        objectives: &[BuildingParetoObjective],
        masses_vary: bool,
    ) -> Result<Self, ConfigError> {
        if !(2..=3).contains(&objectives.len()) {
            return Err(ConfigError::param(
                "objectives",
                format!(
                    "needs 2 or 3 objectives (the exact hypervolume's range), got {} (one goes in `objective`)",
                    objectives.len()
                ),
            ));
        }
        for (i, o) in objectives.iter().enumerate() {
            let field = format!("objectives[{i}]");
            if objectives[..i].contains(o) {
                return Err(ConfigError::param(
                    field,
                    format!("\"{}\" is listed twice", o.output_name()),
                ));
            }
            if o.is_peak() && !inner.excitation().is_time_domain() {
                return Err(ConfigError::param(
                    field,
                    "a peak needs a time-domain excitation (type \"record\" or \"synthetic\")",
                ));
            }
            if *o == BuildingParetoObjective::TmdMass && !masses_vary {
                return Err(ConfigError::param(
                    field,
                    "\"tmd-mass\" needs a TMD whose mass is designed: give [[problem.tmd]] mass_bounds (kg)",
                ));
            }
        }
        Ok(Self {
            inner,
            objectives: objectives.to_vec(),
        })
    }
}

impl FrontSource for BuildingTmdFront {
    type Objective = BuildingParetoObjective;

    fn name(&self) -> String {
        "building-tmd".into()
    }

    fn bounds(&self) -> &[Bounds] {
        self.inner.bounds()
    }

    fn variable_names(&self) -> Vec<String> {
        self.inner.variable_names()
    }

    fn variable_units(&self) -> Vec<&'static str> {
        self.inner.variable_units()
    }

    fn warnings(&self) -> Vec<String> {
        self.inner.warnings()
    }

    fn objectives(&self) -> &[BuildingParetoObjective] {
        &self.objectives
    }

    fn values(&self, x: &[f64]) -> Result<Vec<f64>, EvalError> {
        let summaries = self.inner.summaries(x);
        let time = self.inner.excitation().is_time_domain();
        let f: Vec<f64> = self
            .objectives
            .iter()
            .map(|o| match o {
                BuildingParetoObjective::TmdMass => self.inner.tmds(x).iter().map(|t| t.mass).sum(),
                o => {
                    let v: Vec<f64> = summaries.iter().map(|s| value_of(*o, s, time)).collect();
                    self.inner.statistic_of(&v)
                }
            })
            .collect();
        if f.iter().any(|v| v.is_nan()) {
            return Err(EvalError::new(format!(
                "building-tmd: an objective is not a number at {x:?}"
            )));
        }
        Ok(f)
    }

    /// The single-objective problem's numbers of design `x` (responses, tunings).
    fn details(&self, x: &[f64]) -> serde_json::Map<String, serde_json::Value> {
        tmdopt_algorithms::Report::details(&self.inner, x)
    }
}
#[cfg(test)]
mod tests {
    use super::*;
    use crate::build::{BuildContext, NoFiles, ProblemConfig};
    use crate::building::tmd_config::BuildingTmdConfig;

    fn build(v: serde_json::Value) -> Result<Box<dyn Problem>, ConfigError> {
        let cfg: BuildingTmdConfig = serde_json::from_value(v).unwrap();
        cfg.build(&BuildContext {
            seed: 0,
            files: &NoFiles,
        })
    }

    /// The objectives are the single-objective problem's numbers: the RMS roof
    /// displacement is its `rms-top-displacement` cost, the stroke its reported RMS stroke,
    /// and `tmd-mass` the designed mass.
    #[test]
    fn objectives_are_the_single_objective_numbers() {
        let tmd = serde_json::json!([{ "floor": 10, "k_bounds": [0.0, 2e6], "c_bounds": [0.0, 1e5], "mass_bounds": [1e4, 1e5] }]);
        let single = build(serde_json::json!({ "tmd": tmd })).unwrap();
        let front = build(serde_json::json!({
            "tmd": tmd,
            "objectives": ["tmd-mass", "rms-top-displacement", "stroke"]
        }))
        .unwrap();
        assert_eq!(front.objectives(), 3);
        let x = [9.0e5, 3.0e4, 5.0e4];
        let f = front.evaluate_multi(&x).unwrap().objectives;
        assert_eq!(f[0], 5.0e4);
        assert_eq!(f[1], single.evaluate(&x).unwrap());
        let stroke = single.details(&x)["rms_max_stroke_mm"].as_f64().unwrap();
        assert!((f[2] - stroke).abs() <= 1e-12 * stroke);
    }

    /// Bad objectives name the field.
    #[test]
    fn bad_objectives_name_the_field() {
        let err = |v| build(v).err().unwrap().to_string();
        assert_eq!(
            err(serde_json::json!({ "objectives": ["rms-drift"] })),
            "objectives: needs 2 or 3 objectives (the exact hypervolume's range), got 1 (one goes in `objective`)"
        );
        assert_eq!(
            err(serde_json::json!({ "objectives": ["tmd-mass", "rms-drift"] })),
            "objectives[0]: \"tmd-mass\" needs a TMD whose mass is designed: give [[problem.tmd]] mass_bounds (kg)"
        );
        assert_eq!(
            err(serde_json::json!({ "objectives": ["rms-drift", "peak-drift"] })),
            "objectives[1]: a peak needs a time-domain excitation (type \"record\" or \"synthetic\")"
        );
        assert_eq!(
            err(
                serde_json::json!({ "objectives": ["rms-drift", "stroke"], "objective": "rms-drift" })
            ),
            "objective: give either `objective` (one) or `objectives` (several), not both"
        );
    }
}
