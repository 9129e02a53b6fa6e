//! When a CMA-ES run has ended: the restart criteria of Hansen (2009) and pycma.
//!
//! Checked after every generation, in normalised coordinates (fractions of each range),
//! with `g` the generations of the run, `σ0` its initial step size:
//! - **MaxIter**: `g ≥ 100 + 50 (n + 3)²/√λ` (BIPOP small runs: fewer, see
//!   [`super`]);
//! - **TolHistFun**: the best values of the last `10 + ⌈30n/λ⌉` generations span less
//!   than `1e-12`;
//! - **TolFun**: the values of the current generation and the best values of the recent
//!   generations (as in TolHistFun, however few) span less than `1e-12` — a flat fitness
//!   stops at once, like pycma's `tolflatfitness`;
//! - **EqualFunValues**: in more than a third of the last `n` generations the best and the
//!   `(1 + ⌈0.1 + λ/4⌉)`-th best values are equal;
//! - **Stagnation**: over the last `max(⌈0.2 g⌉, ⌈120 + 30n/λ⌉)` generations (at most
//!   20 000), the medians of the most recent 30 % of both the generations' best and median
//!   values are no better than those of the first 30 %;
//! - **TolX**: every `σ √C_ii` and `σ |p_c,i|` is below `1e-12 · sigma0`;
//! - **TolXUp**: some `σ √C_ii` exceeds `1e3 · σ0` (pycma's `tolfacupx`);
//! - **TolUpSigma**: `σ/σ0 > 1e20 · √λ_max(C)`;
//! - **ConditionCov**: the condition number of `C` exceeds `1e14`, or `C` is no longer
//!   positive definite, or `σ` no longer finite and positive (a numerical breakdown);
//! - **NoEffectAxis**: adding `0.1 σ √λ_i b_i` (principal axis `i = g mod n`) leaves the
//!   mean unchanged;
//! - **NoEffectCoord**: adding `0.2 σ √C_ii` to some coordinate of the mean leaves it
//!   unchanged.
//!
//! The function-value histories are what [`crate::Optimizer::rescore`] clears when the
//! objective changes: values of different objectives are not compared.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use super::strategy::{Distribution, Strategy};

/// The criterion that ended a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Criterion {
    /// Generation limit of the run.
    MaxIter,
    /// Flat history of best values.
    TolHistFun,
    /// Flat current generation and recent history.
    TolFun,
    /// Best and k-th best values equal too often.
    EqualFunValues,
    /// No progress of the best and median values.
    Stagnation,
    /// The distribution is tiny in every coordinate.
    TolX,
    /// The distribution grew far beyond its start.
    TolXUp,
    /// `σ` grew while `C` shrank.
    TolUpSigma,
    /// `C` is ill-conditioned or broke down numerically.
    ConditionCov,
    /// A principal axis step has no effect on the mean.
    NoEffectAxis,
    /// A coordinate step has no effect on the mean.
    NoEffectCoord,
}

/// Tolerance of TolFun and TolHistFun (pycma's `tolfunhist`; Hansen 2009's TolHistFun).
pub(super) const TOL_FUN: f64 = 1e-12;
/// TolX relative to `sigma0`.
pub(super) const TOL_X: f64 = 1e-12;
/// pycma's `tolfacupx`.
pub(super) const TOL_X_UP: f64 = 1e3;
/// pycma's `tolupsigma`, Hansen 2009's TolUpSigma.
pub(super) const TOL_UP_SIGMA: f64 = 1e20;
/// pycma's `tolconditioncov`, Hansen 2009's ConditionCov.
pub(super) const CONDITION_COV: f64 = 1e14;
/// Longest stagnation window (generations).
const STAGNATION_MAX: usize = 20_000;

/// The generation limit of a run with `λ` samples in dimension `n` (Hansen 2009).
pub(super) fn max_generations(n: usize, lambda: usize) -> f64 {
    100.0 + 50.0 * (n as f64 + 3.0).powi(2) / (lambda as f64).sqrt()
}

/// The function values a run remembers for its stopping tests.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct History {
    /// Best value of each of the last `10 + ⌈30n/λ⌉` generations, newest last.
    best: VecDeque<f64>,
    /// Whether the best and the k-th best were equal, last `n` generations.
    equal: VecDeque<bool>,
    /// Best value of each generation (at most 20 000), newest last.
    stagnation_best: VecDeque<f64>,
    /// Median value of each generation (at most 20 000), newest last.
    stagnation_median: VecDeque<f64>,
}

impl History {
    /// Forgets every value (the objective changed).
    pub fn clear(&mut self) {
        *self = Self::default();
    }

    /// Records a generation's values, sorted from best to worst.
    pub fn record(&mut self, sp: &Strategy, sorted: &[f64]) {
        let best = sorted[0];
        push(&mut self.best, best, tol_hist_len(sp));
        let k = ((0.1 + sp.lambda as f64 / 4.0).ceil() as usize).min(sorted.len() - 1);
        push(&mut self.equal, sorted[k] == best, sp.n);
        push(&mut self.stagnation_best, best, STAGNATION_MAX);
        push(&mut self.stagnation_median, median(sorted), STAGNATION_MAX);
    }
}

fn push<T>(q: &mut VecDeque<T>, v: T, cap: usize) {
    q.push_back(v);
    while q.len() > cap {
        q.pop_front();
    }
}

fn tol_hist_len(sp: &Strategy) -> usize {
    10 + (30.0 * sp.n as f64 / sp.lambda as f64).ceil() as usize
}

/// `max − min`, zero when all are equal (also all infinite).
fn range<'a>(values: impl IntoIterator<Item = &'a f64>) -> f64 {
    let (lo, hi) = values
        .into_iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    if lo == hi {
        0.0
    } else {
        hi - lo
    }
}

fn median<'a>(values: impl IntoIterator<Item = &'a f64>) -> f64 {
    let mut v: Vec<f64> = values.into_iter().copied().collect();
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

/// What the tests need besides the distribution and the history.
pub(super) struct RunInfo<'a> {
    /// The generation's values, sorted from best to worst.
    pub sorted: &'a [f64],
    /// The run's initial step size.
    pub sigma0: f64,
    /// The configured `sigma0` (TolX is relative to it).
    pub sigma0_config: f64,
    /// The run's generation limit.
    pub max_generations: f64,
    /// Whether the last decomposition found `C` positive definite.
    pub positive_definite: bool,
    /// Whether the values ranked change with the generation (a constrained cost's
    /// augmented Lagrangian, whose coefficients adapt): the tests on values, TolHistFun,
    /// TolFun and Stagnation, are then off, and the run ends on the distribution (TolX
    /// and the others). pycma's example of `ConstrainedFitnessAL` turns `tolstagnation`
    /// off likewise; TolFun goes too because at an active constraint the Lagrangian is
    /// flat to second order where the cost is not (its range 1e-12 leaves the cost
    /// 1e-7 from the optimum on bbob-constrained-f3, measured).
    pub changing: bool,
}

/// The first criterion met, in the order of the module documentation.
pub(super) fn check(
    sp: &Strategy,
    dist: &Distribution,
    hist: &History,
    info: &RunInfo<'_>,
) -> Option<Criterion> {
    let n = sp.n;
    let g = dist.generation;
    let sigma = dist.sigma;
    let std: Vec<f64> = (0..n).map(|i| sigma * dist.c_diag(i).sqrt()).collect();
    if g as f64 >= info.max_generations {
        return Some(Criterion::MaxIter);
    }
    if !info.changing && hist.best.len() >= tol_hist_len(sp) && range(&hist.best) < TOL_FUN {
        return Some(Criterion::TolHistFun);
    }
    if !info.changing
        && !hist.best.is_empty()
        && range(info.sorted) < TOL_FUN
        && range(&hist.best) < TOL_FUN
    {
        return Some(Criterion::TolFun);
    }
    if g as usize >= n && hist.equal.len() >= n {
        let equal = hist.equal.iter().filter(|&&e| e).count();
        if 3 * equal > n {
            return Some(Criterion::EqualFunValues);
        }
    }
    if !info.changing && stagnated(sp, g, hist) {
        return Some(Criterion::Stagnation);
    }
    let tol_x = TOL_X * info.sigma0_config;
    if std.iter().all(|&s| s < tol_x) && dist.pc.iter().all(|p| (sigma * p).abs() < tol_x) {
        return Some(Criterion::TolX);
    }
    if std.iter().any(|&s| s > TOL_X_UP * info.sigma0) {
        return Some(Criterion::TolXUp);
    }
    let d_max = dist.d.iter().cloned().fold(0.0, f64::max);
    if sigma / info.sigma0 > TOL_UP_SIGMA * d_max {
        return Some(Criterion::TolUpSigma);
    }
    let sound = info.positive_definite && sigma.is_finite() && sigma > 0.0;
    if !sound || dist.condition() > CONDITION_COV {
        return Some(Criterion::ConditionCov);
    }
    let axis = (g % n as u64) as usize;
    if (0..n).all(|i| {
        let step = 0.1 * sigma * dist.d[axis] * dist.b[i * n + axis];
        dist.mean[i] + step == dist.mean[i]
    }) {
        return Some(Criterion::NoEffectAxis);
    }
    if (0..n).any(|i| dist.mean[i] + 0.2 * std[i] == dist.mean[i]) {
        return Some(Criterion::NoEffectCoord);
    }
    None
}

fn stagnated(sp: &Strategy, g: u64, hist: &History) -> bool {
    let min_len = (120.0 + 30.0 * sp.n as f64 / sp.lambda as f64).ceil() as usize;
    let len = ((0.2 * g as f64).ceil() as usize)
        .max(min_len)
        .min(STAGNATION_MAX);
    let have = hist.stagnation_best.len();
    if have < len {
        return false;
    }
    let part = (0.3 * len as f64).ceil() as usize;
    let no_better = |q: &VecDeque<f64>| {
        let first = median(q.range(have - len..have - len + part));
        let last = median(q.range(have - part..));
        last >= first
    };
    no_better(&hist.stagnation_best) && no_better(&hist.stagnation_median)
}
