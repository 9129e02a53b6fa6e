//! CMA-ES with margin for integer and categorical variables (Hamano, Saito, Nomura,
//! Shirakawa, GECCO 2022).
//!
//! A discrete variable is evaluated at the value its sample rounds to, so once the
//! distribution's marginal on it is narrow, every sample rounds to the same integer and
//! the variable is frozen: plain CMA-ES on a rounded landscape stalls on a plateau. The
//! margin keeps the marginal probability of rounding to another value than the mean's at
//! least α (default `1/(n λ)`, the paper's), by a diagonal scaling `A` of the samples'
//! discrete coordinates and a correction of the mean after every update:
//!
//! - samples are evaluated at `m + A (x − m)` on the discrete coordinates (the update
//!   still uses `x`, so `C`, `σ` and the paths are those of plain CMA-ES);
//! - for each discrete coordinate, `ℓ⁻ < m ≤ ℓ⁺` are the thresholds (the midpoints
//!   between neighbouring values) around the mean, and the marginal `N(m, s²)`,
//!   `s = σ A √C_jj`, puts `p⁻` below `ℓ⁻` and `p⁺` above `ℓ⁺`;
//! - at the lowest or highest value (one threshold): if the probability beyond it is
//!   below α, the mean moves to the point where it is α (`A` unchanged);
//! - between two thresholds: both tails are raised to at least α/2 (the excess taken
//!   from the other tail and the middle in proportion to what they hold above α/2), and
//!   `m` and `A` are solved from the two tails.
//!
//! The coordinates are CMA-ES's normalised ones; a discrete variable is not mapped by the
//! box transformation (the end values already extend to ±∞), only clamped into its range.
//!
//! Reference: R. Hamano, S. Saito, M. Nomura, S. Shirakawa (2022). CMA-ES with margin:
//! lower-bounding marginal probability for mixed-integer black-box optimization.
//! *GECCO 2022*, 639–647. doi:10.1145/3512290.3528827 (its §4 and Algorithm 1; the
//! authors' code in the `cmaes` package, `CMAwM`, was read to confirm the defaults).

use crate::core::problem::Bounds;
use crate::core::variables::VariableType;
use crate::stats::{normal_cdf, normal_quantile};

use super::strategy::Distribution;

/// One discrete coordinate of the genotype: its index among the searched variables and
/// the number of steps `w = upper − lower` of its range (values `0, 1/w, …, 1` in
/// normalised coordinates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Discrete {
    /// Index in the genotype.
    pub k: usize,
    /// Steps of the range (at least 1: a variable of one value is not searched).
    pub steps: f64,
}

/// The discrete coordinates among the searched variables `free`.
pub(super) fn discrete_coordinates(
    bounds: &[Bounds],
    free: &[usize],
    types: &[VariableType],
) -> Vec<Discrete> {
    free.iter()
        .enumerate()
        .filter(|&(_, &i)| types.get(i).is_some_and(|t| t.is_discrete()))
        .map(|(k, &i)| Discrete {
            k,
            steps: bounds[i].width(),
        })
        .collect()
}

/// The paper's default margin `1/(n λ)`.
pub(super) fn default_alpha(n: usize, lambda: usize) -> f64 {
    1.0 / (n.max(1) * lambda.max(1)) as f64
}

/// The point evaluated for sample `g` of a distribution of mean `mean`: the box
/// transformation's point on the continuous coordinates, and `m + A (g − m)` clamped into
/// the range on the discrete ones (the evaluator rounds them).
pub(super) fn evaluated_point(
    g: &[f64],
    mean: &[f64],
    a: &[f64],
    discrete: &[Discrete],
    bounds: &[Bounds],
    free: &[usize],
) -> Vec<f64> {
    let mut x = super::bounds::phenotype(g, bounds, free);
    for d in discrete {
        let k = d.k;
        let b = &bounds[free[k]];
        let v = mean[k] + a[k] * (g[k] - mean[k]);
        x[free[k]] = if v.is_finite() {
            b.clamp(b.lower + v * b.width())
        } else {
            b.lower
        };
    }
    x
}

/// The thresholds around normalised value `m` of a coordinate of `steps` steps:
/// `(ℓ⁻, ℓ⁺)`, the midpoints next to the value `m` rounds to; `None` for the side
/// beyond the lowest or highest value.
fn thresholds(m: f64, steps: f64) -> (Option<f64>, Option<f64>) {
    let j = (m * steps).round().clamp(0.0, steps);
    let low = (j > 0.0).then(|| (j - 0.5) / steps);
    let up = (j < steps).then(|| (j + 0.5) / steps);
    (low, up)
}

/// The margin correction after an update: the mean's discrete coordinates and `a`
/// changed so that each marginal puts at least `alpha` beyond the thresholds around the
/// mean ([module docs](self)).
pub(super) fn correct(dist: &mut Distribution, a: &mut [f64], discrete: &[Discrete], alpha: f64) {
    // The default 1/(n λ) is at least 1.5e-11 (n ≤ 1000 searched, λ ≤ 65 536).
    let alpha = alpha.clamp(1e-12, 0.5 - 1e-10);
    let sigma = dist.sigma;
    for d in discrete {
        let k = d.k;
        let sd_c = sigma * dist.c_diag(k).sqrt();
        let s = a[k] * sd_c;
        if !(s.is_finite() && s > 0.0) {
            continue;
        }
        let m = dist.mean[k];
        match thresholds(m, d.steps) {
            (Some(low), Some(up)) => {
                let tail_low = normal_cdf((low - m) / s);
                let tail_up = normal_cdf((m - up) / s);
                let mid = 1.0 - tail_low - tail_up;
                let half = alpha / 2.0;
                let (tl, tu) = (tail_low.max(half), tail_up.max(half));
                // What raising a tail added, taken from what the others hold above α/2.
                let excess = tl + tu + mid - 1.0;
                let spare = tl + tu + mid - 3.0 * half;
                let (tl, tu) = if excess > 0.0 && spare > 0.0 {
                    (
                        tl - excess * (tl - half) / spare,
                        tu - excess * (tu - half) / spare,
                    )
                } else {
                    (tl, tu)
                };
                let (tl, tu) = (tl.clamp(1e-10, 0.5 - 1e-10), tu.clamp(1e-10, 0.5 - 1e-10));
                // low = μ − z_l s', up = μ + z_u s' with z the upper quantiles of the tails.
                let (zl, zu) = (-normal_quantile(tl), -normal_quantile(tu));
                let s_new = (up - low) / (zl + zu);
                let mu = (low * zu + up * zl) / (zl + zu);
                if s_new.is_finite() && s_new > 0.0 && mu.is_finite() {
                    a[k] = s_new / sd_c;
                    dist.mean[k] = mu;
                }
            }
            (Some(edge), None) | (None, Some(edge)) => {
                // The mean is at the lowest (or highest) value: one threshold beyond it.
                let beyond = normal_cdf(-(edge - m).abs() / s);
                if beyond < alpha {
                    let side = if m < edge { -1.0 } else { 1.0 };
                    dist.mean[k] = edge + side * (-normal_quantile(alpha)) * s;
                }
            }
            (None, None) => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn dist(mean: f64, sigma: f64) -> Distribution {
        Distribution::new(vec![mean], sigma)
    }

    /// Probability of rounding away from the mean's value, as the paper bounds it.
    fn tails(d: &Distribution, a: f64, steps: f64) -> (f64, f64) {
        let s = a * d.sigma * d.c_diag(0).sqrt();
        let m = d.mean[0];
        let (low, up) = thresholds(m, steps);
        (
            low.map_or(0.0, |l| normal_cdf((l - m) / s)),
            up.map_or(0.0, |u| normal_cdf((m - u) / s)),
        )
    }

    /// A narrow marginal in the middle of a value: both tails raised to α/2 exactly
    /// (neither held more), so the mean stays centred and `A` widens the spread.
    #[test]
    fn a_narrow_middle_value_gets_half_the_margin_on_each_side() {
        let steps = 10.0;
        let alpha = 0.02;
        let mut d = dist(0.5, 1e-4);
        let mut a = vec![1.0];
        correct(&mut d, &mut a, &[Discrete { k: 0, steps }], alpha);
        let (lo, up) = tails(&d, a[0], steps);
        // 1e-9: the tails come back through erfc and the quantile, both accurate to
        // about 1e-15 relative; a wrong tail (α instead of α/2) is off by 100 %.
        assert_relative_eq!(lo, alpha / 2.0, max_relative = 1e-9);
        assert_relative_eq!(up, alpha / 2.0, max_relative = 1e-9);
        assert_relative_eq!(d.mean[0], 0.5, epsilon = 1e-15);
        assert!(a[0] > 100.0, "A widens the marginal: {}", a[0]);
    }

    /// A marginal that already puts more than α/2 beyond both thresholds is left alone.
    #[test]
    fn a_wide_marginal_is_not_changed() {
        let steps = 4.0;
        let mut d = dist(0.45, 0.3);
        let mut a = vec![1.0];
        correct(&mut d, &mut a, &[Discrete { k: 0, steps }], 0.05);
        assert_relative_eq!(a[0], 1.0, max_relative = 1e-12);
        assert_relative_eq!(d.mean[0], 0.45, max_relative = 1e-12);
    }

    /// At the lowest value the mean moves towards the one threshold until α lies beyond
    /// it; `A` is unchanged.
    #[test]
    fn at_an_end_value_the_mean_moves_to_the_margin() {
        let steps = 3.0;
        let alpha = 0.01;
        let mut d = dist(-0.4, 0.01);
        let mut a = vec![1.0];
        correct(&mut d, &mut a, &[Discrete { k: 0, steps }], alpha);
        assert_eq!(a[0], 1.0);
        let (lo, up) = tails(&d, a[0], steps);
        assert_eq!(lo, 0.0);
        assert_relative_eq!(up, alpha, max_relative = 1e-9);
        assert!(d.mean[0] < 0.5 / steps);
    }

    /// One tail small, the other large: the small one is raised to α/2, and the mean
    /// stays on its side of the thresholds.
    #[test]
    fn one_small_tail_is_raised() {
        let steps = 5.0;
        let alpha = 0.04;
        // Value 2 (thresholds 0.3 and 0.5); the mean near the upper one holds 31 % above
        // it and nothing below the lower one.
        let mut d = dist(0.49, 0.02);
        let mut a = vec![1.0];
        correct(&mut d, &mut a, &[Discrete { k: 0, steps }], alpha);
        let (lo, up) = tails(&d, a[0], steps);
        assert_relative_eq!(lo, alpha / 2.0, max_relative = 1e-9);
        assert!(up > alpha / 2.0, "{up}");
        assert!(d.mean[0] > 0.3 && d.mean[0] <= 0.5, "{}", d.mean[0]);
    }
}
