//! The multi-objective front of a structure's TMD problem (`objectives = [...]`): one
//! wrapper, [`Front`], that makes any [`FrontSource`] a [`Problem`] with several
//! objectives, so a structure writes its objective values and nothing of the framework.
//! `bridge-tmd` and `building-tmd` use it.

use tmdopt_algorithms::{
    Bounds, EvalError, MultiObjective, MultiValue, Objective, Problem, Report,
};

use crate::error::ConfigError;

/// An objective of a front (a closed set per structure).
pub trait FrontObjective: Copy + PartialEq + Send + Sync {
    /// Its name in outputs (`front.csv` columns, `objective_names`), with its unit.
    fn output_name(self) -> &'static str;
}

/// A structure's problem seen as a front: the numbers [`Front`] needs.
pub trait FrontSource: Send + Sync {
    /// The structure's objectives.
    type Objective: FrontObjective;
    /// The problem's name (`bridge-tmd`).
    fn name(&self) -> String;
    /// The design variables' box.
    fn bounds(&self) -> &[Bounds];
    /// The design variables' names.
    fn variable_names(&self) -> Vec<String>;
    /// Their units.
    fn variable_units(&self) -> Vec<&'static str>;
    /// Caveats about the set-up.
    fn warnings(&self) -> Vec<String>;
    /// The objectives, in order.
    fn objectives(&self) -> &[Self::Objective];
    /// Every objective of design `x`, in order (minimised).
    fn values(&self, x: &[f64]) -> Result<Vec<f64>, EvalError>;
    /// What a result file says about design `x`.
    fn details(&self, x: &[f64]) -> serde_json::Map<String, serde_json::Value>;
}

/// `objectives[i]: "name" is listed twice` for the first objective that repeats one
/// before it.
pub fn refuse_repeats<O: FrontObjective>(objectives: &[O]) -> Result<(), ConfigError> {
    for (i, o) in objectives.iter().enumerate() {
        if objectives[..i].contains(o) {
            return Err(ConfigError::param(
                format!("objectives[{i}]"),
                format!("\"{}\" is listed twice", o.output_name()),
            ));
        }
    }
    Ok(())
}

/// A [`FrontSource`] as a multi-objective [`Problem`].
#[derive(Debug)]
pub struct Front<S>(pub S);

impl<S: FrontSource> Problem for Front<S> {
    fn name(&self) -> String {
        self.0.name()
    }
    fn bounds(&self) -> &[Bounds] {
        self.0.bounds()
    }
    fn variable_names(&self) -> Vec<String> {
        self.0.variable_names()
    }
    fn variable_units(&self) -> Vec<&'static str> {
        self.0.variable_units()
    }
    fn warnings(&self) -> Vec<String> {
        self.0.warnings()
    }
    fn objective(&self) -> Objective<'_> {
        Objective::Multi(self)
    }
    fn as_report(&self) -> Option<&dyn Report> {
        Some(self)
    }
}

impl<S: FrontSource> MultiObjective for Front<S> {
    fn objectives(&self) -> usize {
        self.0.objectives().len()
    }
    fn objective_names(&self) -> Vec<String> {
        self.0
            .objectives()
            .iter()
            .map(|o| o.output_name().to_string())
            .collect()
    }
    fn evaluate_multi(&self, x: &[f64]) -> Result<MultiValue, EvalError> {
        self.0.values(x).map(MultiValue::new)
    }
}

impl<S: FrontSource> Report for Front<S> {
    fn details(&self, x: &[f64]) -> serde_json::Map<String, serde_json::Value> {
        self.0.details(x)
    }
}
