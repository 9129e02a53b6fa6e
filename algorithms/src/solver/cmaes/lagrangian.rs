//! The augmented Lagrangian of CMA-ES on a constrained cost (Atamna, Auger, Hansen 2016,
//! 2017; as pycma's `AugmentedLagrangian` with `ConstrainedFitnessAL(which="best")`).
//!
//! CMA-ES ranks the samples of a constrained cost by
//!
//! `h(x) = f(x) + Σ_i { γ_i g_i + ω_i g_i²/2   if γ_i + ω_i g_i >= 0;   −γ_i²/(2 ω_i) otherwise }`
//!
//! with a Lagrange multiplier `γ_i >= 0` and a penalty factor `ω_i > 0` per constraint,
//! adapted after every generation from the `f` and `g` of the generation's best sample by
//! `h` (pycma's default `which = "best"`: no extra evaluation):
//!
//! - `γ_i ← max(0, γ_i + ω_i g_i / d_γ)`, `d_γ = 5` (pycma's damping), when the best
//!   sample or any sample of the generation lies in the penalised domain
//!   (`γ_i + ω_i g_i > 0`);
//! - unless `γ_i` was clamped to 0 or the best sample lies outside the penalised domain,
//!   `ω_i ← ω_i χ^{1/4}` if `ω_i g_i² < k₁ |Δh| / n` or `k₂ |Δg_i| < |g_i⁻|` (the change
//!   since the previous generation's best, `g_i⁻` its value), else `ω_i ← ω_i / χ`, with
//!   `χ = 2^{1/(5n)}`, `k₁ = 3`, `k₂ = 5` (Atamna et al. 2017, pycma's
//!   `set_atamna2017`). The first update has no previous values and leaves `ω_i`.
//!
//! Coefficients start at 0 (no penalty) and are set, constraint by constraint, at the
//! first generation in which more than 10 % of the samples violate it (pycma's
//! `set_coefficients`): with `F`, `G_i` the generation's costs and values,
//! `γ_i = iqr(F) / (n iqr(G_i))` and `ω_i = 2 iqr(F) / (5 n (iqr(G_i) + 10⁻⁶ iqr(G_i²)))`,
//! then `ω_i ← min(20 ω_i, max(ω_i, γ_i / max|G_i|))` (each guarded against division by
//! 0 as pycma guards it). A constraint no sample violates stays unpenalised: it is
//! inactive.
//!
//! The best point reported is the evaluator's, by the feasibility rules (the best
//! feasible cost), not the best `h`, which changes with the coefficients.
//!
//! ## References
//! - A. Atamna, A. Auger, N. Hansen (2016). Augmented Lagrangian constraint handling for
//!   CMA-ES — case of a single linear constraint. *PPSN XIV*, 181–191.
//!   doi:10.1007/978-3-319-45823-6_17
//! - A. Atamna, A. Auger, N. Hansen (2017). Linearly convergent evolution strategies via
//!   augmented Lagrangian constraint handling. *FOGA 2017*, 149–161.
//!   doi:10.1145/3040718.3040732

use serde::{Deserialize, Serialize};

use crate::core::multi::MultiValue;

/// `d_γ`, pycma's damping of the multipliers' update.
const D_GAMMA: f64 = 5.0;
/// `k₁` and `k₂` of Atamna et al. (2017).
const K1: f64 = 3.0;
const K2: f64 = 5.0;

/// The coefficients and the previous generation's best `(f, g)`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct AugmentedLagrangian {
    /// Multipliers `γ_i` (empty before the first generation).
    gamma: Vec<f64>,
    /// Penalty factors `ω_i` (0: not set yet).
    omega: Vec<f64>,
    /// The previous update's `f` and `g`.
    previous: Option<(f64, Vec<f64>)>,
}

impl AugmentedLagrangian {
    /// Penalty of constraint values `g` with the current coefficients.
    fn penalty(&self, g: &[f64]) -> f64 {
        g.iter()
            .zip(self.gamma.iter().zip(&self.omega))
            .map(|(&g, (&gam, &om))| {
                if om <= 0.0 {
                    0.0
                } else if gam + om * g >= 0.0 {
                    gam * g + 0.5 * om * g * g
                } else {
                    -gam * gam / (2.0 * om)
                }
            })
            .sum()
    }

    /// `h` of every evaluated sample (`+inf` for a NaN or missing value), then the
    /// coefficients' initialisation and update from this generation. `n` is the number
    /// of searched variables.
    pub(crate) fn rank_values(&mut self, n: usize, values: &[MultiValue]) -> Vec<f64> {
        let m = values
            .iter()
            .map(|v| v.constraints.len())
            .max()
            .unwrap_or(0);
        if self.gamma.len() != m {
            self.gamma = vec![0.0; m];
            self.omega = vec![0.0; m];
            self.previous = None;
        }
        let complete = |v: &MultiValue| v.constraints.len() == m && v.objectives.len() == 1;
        let h: Vec<f64> = values
            .iter()
            .map(|v| {
                let h = if complete(v) {
                    v.objectives[0] + self.penalty(&v.constraints)
                } else {
                    f64::INFINITY
                };
                if h.is_nan() {
                    f64::INFINITY
                } else {
                    h
                }
            })
            .collect();
        let penalised: Vec<bool> = (0..m)
            .map(|i| {
                values.iter().filter(|v| complete(v)).any(|v| {
                    self.omega[i] > 0.0 && self.gamma[i] + self.omega[i] * v.constraints[i] > 0.0
                })
            })
            .collect();
        let usable: Vec<&MultiValue> = values
            .iter()
            .filter(|v| {
                complete(v)
                    && v.objectives[0].is_finite()
                    && v.constraints.iter().all(|g| g.is_finite())
            })
            .collect();
        self.initialise(n, &usable);
        let best = (0..values.len())
            .filter(|&k| complete(&values[k]) && h[k].is_finite())
            .min_by(|&a, &b| h[a].total_cmp(&h[b]));
        if let Some(k) = best {
            let v = &values[k];
            if v.objectives[0].is_finite() {
                self.update(n, v.objectives[0], &v.constraints, &penalised);
            }
        }
        h
    }

    /// pycma's `set_coefficients` for every constraint not yet set that more than 10 %
    /// of `values` violate.
    fn initialise(&mut self, n: usize, values: &[&MultiValue]) {
        if values.len() < 2 {
            return;
        }
        let f: Vec<f64> = values.iter().map(|v| v.objectives[0]).collect();
        let df = iqr(&f);
        let n = n.max(1) as f64;
        for i in 0..self.gamma.len() {
            if self.omega[i] > 0.0 {
                continue;
            }
            let g: Vec<f64> = values.iter().map(|v| v.constraints[i]).collect();
            let violated = g.iter().filter(|&&g| g > 0.0).count() as f64 / g.len() as f64;
            if violated <= 0.1 {
                continue;
            }
            let dg = iqr(&g);
            let g2: Vec<f64> = g.iter().map(|g| g * g).collect();
            let dg2 = iqr(&g2);
            let guard = 1e-11 * (df + 1.0);
            let gamma = df / (n * dg + guard);
            let omega = 2.0 / 5.0 * df / n / (dg + 1e-6 * dg2 + guard);
            let gmax = g.iter().fold(0.0f64, |a, g| a.max(g.abs()));
            self.gamma[i] = gamma;
            self.omega[i] = (20.0 * omega).min(omega.max(gamma / (1e-22 + gmax)));
        }
    }

    /// The update from the best sample's `f` and `g`.
    fn update(&mut self, n: usize, f: f64, g: &[f64], penalised: &[bool]) {
        let chi = 2f64.powf(1.0 / (5.0 * n.max(1) as f64));
        let dh = self
            .previous
            .as_ref()
            .map(|(pf, pg)| f + self.penalty(g) - pf - self.penalty(pg));
        for i in 0..g.len() {
            let (gam, om) = (self.gamma[i], self.omega[i]);
            if om <= 0.0 {
                continue;
            }
            if gam + om * g[i] > 0.0 || penalised[i] {
                self.gamma[i] = gam + om * g[i] / D_GAMMA;
            }
            if self.gamma[i] < 0.0 {
                self.gamma[i] = 0.0;
                continue;
            }
            if g[i] * om < -self.gamma[i] {
                continue;
            }
            let (Some(dh), Some((_, pg))) = (dh, self.previous.as_ref()) else {
                continue;
            };
            if om * g[i] * g[i] < K1 * dh.abs() / n.max(1) as f64
                || K2 * (g[i] - pg[i]).abs() < pg[i].abs()
            {
                self.omega[i] = om * chi.powf(0.25);
            } else {
                self.omega[i] = om / chi;
            }
        }
        self.previous = Some((f, g.to_vec()));
    }
}

/// Interquartile range with numpy's default (linear) percentiles.
fn iqr(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let q = |p: f64| {
        let r = p * (s.len() - 1) as f64;
        let (lo, hi) = (r.floor() as usize, r.ceil() as usize);
        s[lo] + (s[hi] - s[lo]) * (r - lo as f64)
    };
    q(0.75) - q(0.25)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// numpy: `np.subtract(*np.percentile([3, 1, 4, 1, 5, 9, 2, 6], [75, 25]))` = 3.5.
    #[test]
    fn iqr_is_numpys() {
        assert_eq!(iqr(&[3.0, 1.0, 4.0, 1.0, 5.0, 9.0, 2.0, 6.0]), 3.5);
    }

    /// The penalty is the augmented Lagrangian's: quadratic in the penalised domain,
    /// the constant −γ²/(2ω) beyond it, continuous at the switch.
    #[test]
    fn the_penalty_is_continuous() {
        let al = AugmentedLagrangian {
            gamma: vec![2.0],
            omega: vec![4.0],
            previous: None,
        };
        assert_eq!(al.penalty(&[1.0]), 2.0 + 2.0);
        assert_eq!(al.penalty(&[-1.0]), -0.5);
        assert_eq!(al.penalty(&[-0.5]), -0.5);
        assert!((al.penalty(&[-0.5 + 1e-9]) + 0.5).abs() < 1e-8);
    }
}
