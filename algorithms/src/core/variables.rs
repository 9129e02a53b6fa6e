//! Variable types: continuous, integer or categorical design variables.
//!
//! A problem declares the type of each variable ([`crate::Problem::variable_types`]);
//! the box ([`crate::Bounds`]) stays the same for all three. An integer variable takes
//! the integers of its bounds; a categorical one is the index `0, 1, …, n − 1` of one
//! of `n` choices (its bounds are `[0, n − 1]`). Optimisers search a continuous space:
//! the [`crate::Evaluator`] rounds every integer and categorical coordinate to the
//! nearest value of its range before the problem sees it (so an evaluation always sees
//! valid integers, and the best point, the archive and the logs hold what was
//! evaluated). Optimisers that search integers in their own way (CMA-ES with margin)
//! read the types from [`crate::Evaluator::variable_types`]; those that cannot handle
//! them are refused by the executor ([`crate::Optimizer::integer_variables`]).

use serde::{Deserialize, Serialize};

use crate::core::bounds::Bounds;
use crate::core::error::AlgoError;

/// The type of one design variable.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum VariableType {
    /// A real number in its bounds.
    #[default]
    Continuous,
    /// An integer in its bounds (whose ends are integers).
    Integer,
    /// The index of one of a finite list of choices, `0 ≤ i ≤ n − 1` (bounds `[0, n − 1]`).
    /// Optimisers search it as an integer: the choices are taken to be ordered.
    Categorical,
}

impl VariableType {
    /// Its name in configs and JSON: `continuous`, `integer` or `categorical`.
    pub fn label(self) -> &'static str {
        match self {
            VariableType::Continuous => "continuous",
            VariableType::Integer => "integer",
            VariableType::Categorical => "categorical",
        }
    }

    /// Whether values are whole numbers (integer or categorical).
    pub fn is_discrete(self) -> bool {
        !matches!(self, VariableType::Continuous)
    }

    /// `v` as a valid value of a variable of this type in `bounds`: a discrete value is
    /// rounded to the nearest integer (halves away from zero) and clamped into the
    /// bounds; a continuous one is returned unchanged.
    ///
    /// ```
    /// use tmdopt_algorithms::{Bounds, VariableType};
    /// let b = Bounds::new(0.0, 4.0).unwrap();
    /// assert_eq!(VariableType::Integer.repair(2.5, &b), 3.0);
    /// assert_eq!(VariableType::Integer.repair(-0.7, &b), 0.0);
    /// assert_eq!(VariableType::Continuous.repair(2.5, &b), 2.5);
    /// ```
    pub fn repair(self, v: f64, bounds: &Bounds) -> f64 {
        if self.is_discrete() {
            bounds.clamp(v.round())
        } else {
            v
        }
    }
}

/// Whether any of `types` is discrete.
pub fn has_discrete(types: &[VariableType]) -> bool {
    types.iter().any(|t| t.is_discrete())
}

/// `x` with every discrete coordinate repaired ([`VariableType::repair`]), in place.
pub fn repair(x: &mut [f64], types: &[VariableType], bounds: &[Bounds]) {
    for ((v, t), b) in x.iter_mut().zip(types).zip(bounds) {
        *v = t.repair(*v, b);
    }
}

/// Checks the types of a problem against its bounds: one type per variable, and the
/// bounds of a discrete variable are integers (`name` is the problem's, `names` its
/// variables').
pub(crate) fn check_types(
    name: &str,
    names: &[String],
    types: &[VariableType],
    bounds: &[Bounds],
) -> Result<(), AlgoError> {
    if types.len() != bounds.len() {
        return Err(AlgoError::InvalidProblem(format!(
            "{name} declares {} variable types for {} variables",
            types.len(),
            bounds.len()
        )));
    }
    for (i, (t, b)) in types.iter().zip(bounds).enumerate() {
        if t.is_discrete() && (b.lower.fract() != 0.0 || b.upper.fract() != 0.0) {
            let var = names.get(i).cloned().unwrap_or_else(|| format!("x[{i}]"));
            return Err(AlgoError::InvalidProblem(format!(
                "{name} variable {var} is {} but its bounds [{}, {}] are not integers",
                t.label(),
                b.lower,
                b.upper
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rounding to the nearest value of the range: halves go away from zero, values
    /// beyond the range go to its ends, and continuous values are untouched.
    #[test]
    fn repair_rounds_into_the_range() {
        let b = [
            Bounds::new(-2.0, 3.0).unwrap(),
            Bounds::new(0.0, 1.0).unwrap(),
        ];
        let t = [VariableType::Integer, VariableType::Continuous];
        let mut x = [-2.5, 0.37];
        repair(&mut x, &t, &b);
        assert_eq!(x, [-2.0, 0.37]);
        let mut x = [1.49, 0.5];
        repair(&mut x, &t, &b);
        assert_eq!(x, [1.0, 0.5]);
        let mut x = [2.5, 0.5];
        repair(&mut x, &t, &b);
        assert_eq!(x, [3.0, 0.5]);
    }

    #[test]
    fn discrete_bounds_must_be_integers() {
        let b = [Bounds::new(0.0, 2.5).unwrap()];
        let err = check_types("p", &["n".into()], &[VariableType::Integer], &b).unwrap_err();
        assert!(err.to_string().contains("variable n is integer"), "{err}");
        assert!(check_types("p", &["n".into()], &[VariableType::Continuous], &b).is_ok());
        assert!(check_types("p", &[], &[], &b).is_err());
    }
}
