//! Constraint handling shared by the population methods (DE, L-SHADE, GA, WOA): the
//! feasibility rules and the ε-constraint method.
//!
//! A point is compared by its cost `f` and its total violation `φ = Σ max(0, g_i)`
//! (0 when feasible). Under an ε-level `ε >= 0` (Takahama & Sakai), `(f₁, φ₁)` precedes
//! `(f₂, φ₂)` when
//! - both `φ₁, φ₂ <= ε`, or `φ₁ = φ₂`: `f₁ < f₂`;
//! - otherwise: `φ₁ < φ₂`.
//!
//! With `ε = 0` these are Deb's feasibility rules (Deb 2000): a feasible point beats an
//! infeasible one, two feasible points compare by cost, two infeasible ones by violation.
//! The order is the lexicographic order of `(φ if φ > ε else 0, f)`, a total order, so
//! rankings sort by that key. On an unconstrained problem every `φ` is 0 and every
//! comparison is the plain cost comparison of the unconstrained method, bit for bit.
//!
//! The ε-level of the ε-constraint method (Takahama & Sakai 2006, 2010, the εDE family
//! that won the CEC 2006 and 2010 constrained competitions) starts at the violation of
//! the `⌈θ N⌉`-th least violating point of the initial population and decreases to 0:
//! `ε(t) = ε₀ (1 − t/T_c)^cp` for `t < T_c`, 0 after, with `t` the evaluations spent and
//! `T_c` a fraction (`epsilon_tc`) of the evaluation budget. Early on, infeasible points
//! of low cost survive next to feasible ones, which lets the search cross infeasible
//! regions between feasible islands.
//!
//! ## References
//! - K. Deb (2000). An efficient constraint handling method for genetic algorithms.
//!   *Computer Methods in Applied Mechanics and Engineering* 186, 311–338.
//!   doi:10.1016/S0045-7825(99)00389-8
//! - T. Takahama, S. Sakai (2006). Constrained optimization by the ε constrained
//!   differential evolution with gradient-based mutation and feasible elites. *IEEE CEC
//!   2006*, 1–8. doi:10.1109/CEC.2006.1688283
//! - T. Takahama, S. Sakai (2010). Constrained optimization by the ε constrained
//!   differential evolution with an archive and gradient-based mutation. *IEEE CEC
//!   2010*. doi:10.1109/CEC.2010.5586484

use serde::{Deserialize, Serialize};

use crate::core::budget::Horizon;
use crate::core::error::{AlgoError, Stop};
use crate::core::multi::MultiValue;
use crate::core::optimizer::Context;
use crate::solver::check_range;

/// How a population method compares points of a constrained cost.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ConstraintHandling {
    /// Deb's feasibility rules (the default).
    #[default]
    Feasibility,
    /// The ε-constraint method: infeasible points within a shrinking level ε compare
    /// by cost.
    Epsilon,
}

/// The ε-constraint method's parameters (config keys `epsilon_theta`, `epsilon_tc`,
/// `epsilon_cp`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EpsilonConfig {
    /// Fraction θ of the initial population whose violation sets ε₀ (in (0, 1]).
    pub epsilon_theta: f64,
    /// Fraction of the evaluation budget after which ε is 0 (in (0, 1]).
    pub epsilon_tc: f64,
    /// Exponent cp of the decrease (in [1, 1000]).
    pub epsilon_cp: f64,
}

impl Default for EpsilonConfig {
    /// θ = 0.2, T_c = 0.2 of the budget, cp = 5 (Takahama & Sakai 2010).
    fn default() -> Self {
        Self {
            epsilon_theta: 0.2,
            epsilon_tc: 0.2,
            epsilon_cp: 5.0,
        }
    }
}

impl EpsilonConfig {
    /// Checks the ranges (the field named in the error).
    pub fn check(&self) -> Result<(), AlgoError> {
        check_range("epsilon_theta", self.epsilon_theta, f64::MIN_POSITIVE, 1.0)?;
        check_range("epsilon_tc", self.epsilon_tc, f64::MIN_POSITIVE, 1.0)?;
        check_range("epsilon_cp", self.epsilon_cp, 1.0, 1000.0)?;
        Ok(())
    }
}

/// The comparison a method uses: the handling, the ε parameters and, for the
/// ε-constraint, the initial level and the evaluation horizon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Comparison {
    handling: ConstraintHandling,
    epsilon: EpsilonConfig,
    /// `T_c` in evaluations (ε-constraint only).
    tc: f64,
}

impl Comparison {
    /// Checks the parameters; with the ε-constraint the budget must limit evaluations.
    pub(crate) fn new(
        handling: ConstraintHandling,
        epsilon: EpsilonConfig,
        horizon: Horizon,
    ) -> Result<Self, AlgoError> {
        let tc = match handling {
            ConstraintHandling::Feasibility => 0.0,
            ConstraintHandling::Epsilon => {
                let Some(max) = horizon.max_evaluations else {
                    return Err(AlgoError::param(
                        "constraint_handling",
                        "\"epsilon\" lowers its level over the evaluation budget, so it needs \
                         budget.max_evaluations",
                    ));
                };
                epsilon.epsilon_tc * max as f64
            }
        };
        Ok(Self {
            handling,
            epsilon,
            tc,
        })
    }

    /// The feasibility rules (no horizon needed).
    pub(crate) fn feasibility() -> Self {
        Self {
            handling: ConstraintHandling::Feasibility,
            epsilon: EpsilonConfig::default(),
            tc: 0.0,
        }
    }

    /// ε₀ from the violations of the initial population (0 for the feasibility rules).
    pub(crate) fn initial_level(&self, violation: &[f64]) -> f64 {
        if self.handling == ConstraintHandling::Feasibility || violation.is_empty() {
            return 0.0;
        }
        let mut v: Vec<f64> = violation.to_vec();
        v.sort_by(f64::total_cmp);
        let k = ((self.epsilon.epsilon_theta * v.len() as f64).ceil() as usize).clamp(1, v.len());
        let e = v[k - 1];
        if e.is_finite() {
            e
        } else {
            0.0
        }
    }

    /// ε after `evaluations`, from the initial level `eps0`.
    pub(crate) fn level(&self, eps0: f64, evaluations: u64) -> f64 {
        let t = evaluations as f64;
        if self.handling == ConstraintHandling::Feasibility || eps0 <= 0.0 || t >= self.tc {
            return 0.0;
        }
        eps0 * (1.0 - t / self.tc).powf(self.epsilon.epsilon_cp)
    }
}

/// The violation as the ε-order sees it: 0 within the level.
fn key(violation: f64, eps: f64) -> f64 {
    if violation <= eps {
        0.0
    } else {
        violation
    }
}

/// Whether `(ca, va)` is no worse than `(cb, vb)` at level `eps` (the selection's `<=`).
pub(crate) fn no_worse(ca: f64, va: f64, cb: f64, vb: f64, eps: f64) -> bool {
    let (ka, kb) = (key(va, eps), key(vb, eps));
    if ka == kb {
        ca <= cb
    } else {
        ka < kb
    }
}

/// Whether `(ca, va)` is strictly better than `(cb, vb)` at level `eps`.
pub(crate) fn better(ca: f64, va: f64, cb: f64, vb: f64, eps: f64) -> bool {
    let (ka, kb) = (key(va, eps), key(vb, eps));
    if ka == kb {
        ca < cb
    } else {
        ka < kb
    }
}

/// Whether two violations compare as equal at level `eps` (so their points compare by
/// cost).
pub(crate) fn same_class(va: f64, vb: f64, eps: f64) -> bool {
    key(va, eps) == key(vb, eps)
}

/// Indices sorted best first at level `eps` (ties by index).
pub(crate) fn ranking(cost: &[f64], violation: &[f64], eps: f64) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..cost.len()).collect();
    let v = |i: usize| violation.get(i).map_or(0.0, |&v| key(v, eps));
    idx.sort_by(|&a, &b| {
        v(a).total_cmp(&v(b))
            .then(cost[a].total_cmp(&cost[b]))
            .then(a.cmp(&b))
    });
    idx
}

/// Costs and total violations of a population, written to `cost` and `violation` (same
/// length as `xs`). Unconstrained: the evaluator's costs and violations of 0. A point the
/// budget left out gets `+inf` for both.
pub(crate) fn evaluate_fitness(
    ctx: &mut Context<'_, '_>,
    xs: &[Vec<f64>],
    cost: &mut [f64],
    violation: &mut [f64],
) -> Result<(), Stop> {
    let m = ctx.eval.constraints();
    if m == 0 {
        violation.fill(0.0);
        return ctx.eval.evaluate_batch_into(xs, cost);
    }
    let mut values = vec![MultiValue::default(); xs.len()];
    let outcome = ctx.eval.evaluate_multi_into(xs, &mut values);
    for ((v, c), phi) in values.iter().zip(cost.iter_mut()).zip(violation.iter_mut()) {
        if v.constraints.len() == m {
            *c = v.objectives[0];
            *phi = v.violation();
        } else {
            *c = f64::INFINITY;
            *phi = f64::INFINITY;
        }
    }
    outcome
}

/// A violation vector restored from a checkpoint of an earlier version (which had
/// none): zeros, as its unconstrained run compared.
pub(crate) fn fit_length(violation: &mut Vec<f64>, n: usize) {
    if violation.len() != n {
        violation.resize(n, 0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deb's rules at ε = 0: feasible beats infeasible whatever the costs, infeasible
    /// points compare by violation, feasible ones by cost; within ε an infeasible point
    /// competes by cost.
    #[test]
    fn the_rules_order_points() {
        assert!(better(5.0, 0.0, -5.0, 0.1, 0.0));
        assert!(better(9.0, 0.1, 0.0, 0.2, 0.0));
        assert!(better(1.0, 0.0, 2.0, 0.0, 0.0));
        assert!(no_worse(1.0, 0.0, 1.0, 0.0, 0.0) && !better(1.0, 0.0, 1.0, 0.0, 0.0));
        assert!(better(-5.0, 0.1, 5.0, 0.0, 0.2));
        assert!(!better(-5.0, 0.3, 5.0, 0.0, 0.2));
        assert_eq!(
            ranking(&[3.0, -1.0, 0.0, 2.0], &[0.0, 0.5, 0.0, 0.2], 0.0),
            vec![2, 0, 3, 1]
        );
        assert_eq!(
            ranking(&[3.0, -1.0, 0.0], &[0.0, 0.0, 0.0], 0.0),
            vec![1, 2, 0]
        );
    }

    /// ε₀ is the θ-quantile of the initial violations and falls to 0 at T_c.
    #[test]
    fn the_level_shrinks_to_zero() {
        let h = Horizon {
            max_iterations: None,
            max_evaluations: Some(1000),
        };
        let c = Comparison::new(ConstraintHandling::Epsilon, EpsilonConfig::default(), h).unwrap();
        let v: Vec<f64> = (0..10).map(f64::from).collect();
        assert_eq!(c.initial_level(&v), 1.0);
        assert_eq!(c.level(1.0, 0), 1.0);
        assert!((c.level(1.0, 100) - 0.5f64.powi(5)).abs() < 1e-15);
        assert_eq!(c.level(1.0, 200), 0.0);
        let none = Horizon {
            max_iterations: Some(5),
            max_evaluations: None,
        };
        let e = Comparison::new(ConstraintHandling::Epsilon, EpsilonConfig::default(), none);
        assert!(e.unwrap_err().to_string().contains("max_evaluations"));
        assert_eq!(Comparison::feasibility().initial_level(&v), 0.0);
    }
}
