//! Multi-objective test problems with known Pareto fronts: ZDT1–ZDT4, ZDT6 (two
//! objectives) and DTLZ1, DTLZ2 (three by default).
//!
//! Definitions (every objective minimised):
//! - **ZDT** (Zitzler, Deb, Thiele 2000): `f1 = x1` (ZDT6: `1 − e^{−4x1} sin⁶(6πx1)`),
//!   `f2 = g·h(f1, g)`, with `g = 1 + 9/(n−1)·Σ_{i≥2} x_i` (ZDT4: `1 + 10(n−1) +
//!   Σ_{i≥2} (x_i² − 10 cos 4πx_i)`; ZDT6: `1 + 9 (Σ_{i≥2} x_i/(n−1))^{1/4}`) and `h =
//!   1 − √(f1/g)` (ZDT1, ZDT4), `1 − (f1/g)²` (ZDT2, ZDT6), `1 − √(f1/g) − (f1/g)
//!   sin(10πf1)` (ZDT3). Variables in [0, 1]; ZDT4's `x2..xn` in [−5, 5]. The fronts are
//!   at `g = 1`: `x2..xn = 0`.
//! - **DTLZ** (Deb, Thiele, Laumanns, Zitzler 2002), M objectives, `n = M + k − 1`
//!   variables in [0, 1], `x_M` the last k: DTLZ1 `g = 100 (k + Σ ((x_i − ½)² −
//!   cos 20π(x_i − ½)))`, `f_m = ½ (1 + g) Π_{i<M−m+1} x_i · (1 − x_{M−m+1})`, front the
//!   simplex `Σ f = ½`; DTLZ2 `g = Σ (x_i − ½)²`, `f_m = (1 + g) Π_{i<M−m+1} cos(x_i π/2)
//!   · sin(x_{M−m+1} π/2)`, front the unit sphere's positive orthant. Fronts at `x_M = ½`.
//!
//! Defaults follow the papers (and pymoo): n = 30 for ZDT1–3, 10 for ZDT4 and ZDT6;
//! M = 3 with k = 5 (DTLZ1) or 10 (DTLZ2). Values are checked against pymoo in
//! `tests.rs` (`reference.json`, written by `scripts/moo_reference.py`). The reference
//! point of the hypervolume is (1.1, …, 1.1), as in pymoo's and jMetal's studies.
//!
//! ## References
//! - E. Zitzler, K. Deb, L. Thiele (2000). Comparison of multiobjective evolutionary
//!   algorithms: empirical results. *Evolutionary Computation* 8(2), 173–195.
//! - K. Deb, L. Thiele, M. Laumanns, E. Zitzler (2002). Scalable multi-objective
//!   optimization test problems. *CEC 2002*, 825–830.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};
use tmdopt_algorithms::{Bounds, EvalError, MultiValue, Problem};

use crate::error::ConfigError;

/// Parameters of a multi-objective test problem as written in `[problem]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MultiTestConfig {
    /// Number of variables. Defaults to 30 (ZDT1–3), 10 (ZDT4, ZDT6), `objectives + 4`
    /// (DTLZ1) or `objectives + 9` (DTLZ2).
    pub dim: Option<usize>,
    /// Number of objectives of DTLZ1/DTLZ2: 2 or 3 (the exact hypervolume's range).
    /// Defaults to 3; ZDT problems have 2 and reject any other value.
    pub objectives: Option<usize>,
}

/// The test problems.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MultiFunction {
    /// ZDT1: convex front.
    Zdt1,
    /// ZDT2: concave front.
    Zdt2,
    /// ZDT3: front of five disconnected pieces.
    Zdt3,
    /// ZDT4: 21⁹ local fronts.
    Zdt4,
    /// ZDT6: non-uniform density, biased front.
    Zdt6,
    /// DTLZ1: linear front, 11^k − 1 local fronts.
    Dtlz1,
    /// DTLZ2: spherical front.
    Dtlz2,
}

impl MultiFunction {
    /// Every problem, in catalogue order.
    pub const ALL: [MultiFunction; 7] = [
        Self::Zdt1,
        Self::Zdt2,
        Self::Zdt3,
        Self::Zdt4,
        Self::Zdt6,
        Self::Dtlz1,
        Self::Dtlz2,
    ];

    /// Catalogue name.
    pub fn id(self) -> &'static str {
        match self {
            Self::Zdt1 => "zdt1",
            Self::Zdt2 => "zdt2",
            Self::Zdt3 => "zdt3",
            Self::Zdt4 => "zdt4",
            Self::Zdt6 => "zdt6",
            Self::Dtlz1 => "dtlz1",
            Self::Dtlz2 => "dtlz2",
        }
    }

    /// One line for `tmdopt list`.
    pub fn summary(self) -> &'static str {
        match self {
            Self::Zdt1 => "ZDT1: two objectives, convex front (Zitzler, Deb, Thiele 2000)",
            Self::Zdt2 => "ZDT2: two objectives, concave front",
            Self::Zdt3 => "ZDT3: two objectives, front of five disconnected pieces",
            Self::Zdt4 => "ZDT4: two objectives, 21^9 local fronts (Rastrigin-like g)",
            Self::Zdt6 => "ZDT6: two objectives, concave front of non-uniform density",
            Self::Dtlz1 => "DTLZ1: three objectives, linear front with many local fronts",
            Self::Dtlz2 => "DTLZ2: three objectives, spherical front",
        }
    }

    fn is_dtlz(self) -> bool {
        matches!(self, Self::Dtlz1 | Self::Dtlz2)
    }

    /// ZDT3's front: the intervals of f1 where `h` is non-dominated (pymoo's values).
    const ZDT3_PIECES: [[f64; 2]; 5] = [
        [0.0, 0.083_001_534_9],
        [0.182_228_780_1, 0.257_762_363_4],
        [0.409_313_674_8, 0.453_882_104_1],
        [0.618_396_794_4, 0.652_511_703_8],
        [0.823_331_798_3, 0.851_832_865_4],
    ];
}

/// A multi-objective test problem.
#[derive(Debug, Clone)]
pub struct MultiTest {
    function: MultiFunction,
    bounds: Vec<Bounds>,
    objectives: usize,
}

impl MultiTest {
    /// The problem from its config; errors name `dim` or `objectives`.
    pub fn build(function: MultiFunction, config: &MultiTestConfig) -> Result<Self, ConfigError> {
        let objectives = match (function.is_dtlz(), config.objectives) {
            (false, None | Some(2)) => 2,
            (false, Some(m)) => {
                return Err(ConfigError::param(
                    "objectives",
                    format!("{} has 2 objectives, got {m}", function.id()),
                ))
            }
            (true, None) => 3,
            (true, Some(m @ 2..=3)) => m,
            (true, Some(m)) => {
                return Err(ConfigError::param(
                    "objectives",
                    format!("must be 2 or 3 (the exact hypervolume's range), got {m}"),
                ))
            }
        };
        let (default, min) = match function {
            MultiFunction::Zdt1 | MultiFunction::Zdt2 | MultiFunction::Zdt3 => (30, 2),
            MultiFunction::Zdt4 | MultiFunction::Zdt6 => (10, 2),
            MultiFunction::Dtlz1 => (objectives + 4, objectives),
            MultiFunction::Dtlz2 => (objectives + 9, objectives),
        };
        let dim = config.dim.unwrap_or(default);
        if dim < min {
            return Err(ConfigError::param(
                "dim",
                format!(
                    "{} needs at least {min} variables, got {dim}",
                    function.id()
                ),
            ));
        }
        crate::memory::check_dim(dim)?;
        let bounds = (0..dim)
            .map(|j| match (function, j) {
                (MultiFunction::Zdt4, 1..) => Bounds {
                    lower: -5.0,
                    upper: 5.0,
                },
                _ => Bounds {
                    lower: 0.0,
                    upper: 1.0,
                },
            })
            .collect();
        Ok(Self {
            function,
            bounds,
            objectives,
        })
    }

    /// The objectives at `x` (no bounds check).
    pub fn value(&self, x: &[f64]) -> Vec<f64> {
        let n = x.len();
        let rest = &x[1..];
        match self.function {
            MultiFunction::Zdt1 | MultiFunction::Zdt2 | MultiFunction::Zdt3 => {
                let g = 1.0 + 9.0 / (n - 1) as f64 * rest.iter().sum::<f64>();
                let r = x[0] / g;
                let h = match self.function {
                    MultiFunction::Zdt1 => 1.0 - r.sqrt(),
                    MultiFunction::Zdt2 => 1.0 - r * r,
                    _ => 1.0 - r.sqrt() - r * (10.0 * PI * x[0]).sin(),
                };
                vec![x[0], g * h]
            }
            MultiFunction::Zdt4 => {
                let g = 1.0
                    + 10.0 * (n - 1) as f64
                    + rest
                        .iter()
                        .map(|v| v * v - 10.0 * (4.0 * PI * v).cos())
                        .sum::<f64>();
                vec![x[0], g * (1.0 - (x[0] / g).sqrt())]
            }
            MultiFunction::Zdt6 => {
                let f1 = 1.0 - (-4.0 * x[0]).exp() * (6.0 * PI * x[0]).sin().powi(6);
                let g = 1.0 + 9.0 * (rest.iter().sum::<f64>() / (n - 1) as f64).powf(0.25);
                vec![f1, g * (1.0 - (f1 / g).powi(2))]
            }
            MultiFunction::Dtlz1 | MultiFunction::Dtlz2 => self.dtlz(x),
        }
    }

    fn dtlz(&self, x: &[f64]) -> Vec<f64> {
        let m = self.objectives;
        let (pos, xm) = x.split_at(m - 1);
        let dtlz1 = self.function == MultiFunction::Dtlz1;
        let g = if dtlz1 {
            let s: f64 = xm
                .iter()
                .map(|v| (v - 0.5).powi(2) - (20.0 * PI * (v - 0.5)).cos())
                .sum();
            100.0 * (xm.len() as f64 + s)
        } else {
            xm.iter().map(|v| (v - 0.5).powi(2)).sum()
        };
        (0..m)
            .map(|i| {
                // f_{i+1}: the product over the first m-1-i position variables, times the
                // (m-1-i)-th one's complementary factor (none for the first objective).
                let k = m - 1 - i;
                let (scale, prod, last): (f64, f64, f64) = if dtlz1 {
                    let prod = pos[..k].iter().product();
                    (0.5, prod, if i == 0 { 1.0 } else { 1.0 - pos[k] })
                } else {
                    let prod = pos[..k].iter().map(|v| (v * PI / 2.0).cos()).product();
                    (
                        1.0,
                        prod,
                        if i == 0 {
                            1.0
                        } else {
                            (pos[k] * PI / 2.0).sin()
                        },
                    )
                };
                scale * (1.0 + g) * prod * last
            })
            .collect()
    }
}

/// `n` points of the simplex of `m` coordinates summing to 1 (Das and Dennis's grid with
/// the largest number of divisions that gives at most `max(n, m)` points).
fn simplex_grid(m: usize, n: usize) -> Vec<Vec<f64>> {
    let count = |h: usize| -> usize { (1..m).fold(1usize, |c, j| c * (h + j) / j) };
    let mut h = 1;
    while count(h + 1) <= n.max(m) {
        h += 1;
    }
    let mut out = Vec::new();
    let mut cur = vec![0usize; m];
    fn fill(i: usize, left: usize, h: usize, cur: &mut Vec<usize>, out: &mut Vec<Vec<f64>>) {
        let m = cur.len();
        if i == m - 1 {
            cur[i] = left;
            out.push(cur.iter().map(|&c| c as f64 / h as f64).collect());
            return;
        }
        for c in 0..=left {
            cur[i] = c;
            fill(i + 1, left - c, h, cur, out);
        }
    }
    fill(0, h, h, &mut cur, &mut out);
    out
}

impl Problem for MultiTest {
    fn name(&self) -> String {
        self.function.id().to_string()
    }

    fn bounds(&self) -> &[Bounds] {
        &self.bounds
    }

    fn objective(&self) -> tmdopt_algorithms::Objective<'_> {
        tmdopt_algorithms::Objective::Multi(self)
    }
}

impl tmdopt_algorithms::MultiObjective for MultiTest {
    fn objectives(&self) -> usize {
        self.objectives
    }

    fn evaluate_multi(&self, x: &[f64]) -> Result<MultiValue, EvalError> {
        Ok(MultiValue::new(self.value(x)))
    }

    /// Sequential: a test problem costs well under a microsecond, far less than handing
    /// work to rayon's threads.
    fn evaluate_multi_batch(&self, xs: &[Vec<f64>], out: &mut [Result<MultiValue, EvalError>]) {
        for (x, o) in xs.iter().zip(out.iter_mut()) {
            *o = self.evaluate_multi(x);
        }
    }

    fn reference_point(&self) -> Option<Vec<f64>> {
        Some(vec![1.1; self.objectives])
    }

    fn known_front(&self, n: usize) -> Option<Vec<Vec<f64>>> {
        let n = n.max(2);
        let line = |lo: f64, hi: f64, k: usize| -> Vec<f64> {
            (0..k)
                .map(|i| lo + (hi - lo) * i as f64 / (k - 1).max(1) as f64)
                .collect()
        };
        let front = match self.function {
            MultiFunction::Zdt1 | MultiFunction::Zdt4 => line(0.0, 1.0, n)
                .into_iter()
                .map(|f| vec![f, 1.0 - f.sqrt()])
                .collect(),
            MultiFunction::Zdt2 => line(0.0, 1.0, n)
                .into_iter()
                .map(|f| vec![f, 1.0 - f * f])
                .collect(),
            MultiFunction::Zdt3 => {
                let total: f64 = MultiFunction::ZDT3_PIECES.iter().map(|p| p[1] - p[0]).sum();
                MultiFunction::ZDT3_PIECES
                    .iter()
                    .flat_map(|p| {
                        let k = ((n as f64 * (p[1] - p[0]) / total).round() as usize).max(2);
                        line(p[0], p[1], k)
                    })
                    .map(|f| vec![f, 1.0 - f.sqrt() - f * (10.0 * PI * f).sin()])
                    .collect()
            }
            MultiFunction::Zdt6 => line(zdt6_f1_min(), 1.0, n)
                .into_iter()
                .map(|f| vec![f, 1.0 - f * f])
                .collect(),
            MultiFunction::Dtlz1 => simplex_grid(self.objectives, n)
                .into_iter()
                .map(|p| p.into_iter().map(|v| 0.5 * v).collect())
                .collect(),
            MultiFunction::Dtlz2 => simplex_grid(self.objectives, n)
                .into_iter()
                .map(|p| {
                    let norm = p.iter().map(|v| v * v).sum::<f64>().sqrt();
                    p.into_iter().map(|v| v / norm).collect()
                })
                .collect(),
        };
        Some(front)
    }
}
/// The smallest value of ZDT6's `f1 = 1 − e^{−4x} sin⁶(6πx)` on [0, 1]: at the first
/// maximum of `e^{−4x} sin⁶(6πx)`, found by golden-section search on [0, 1/6] (where
/// `sin(6πx)` has its first peak); about 0.2807753191.
fn zdt6_f1_min() -> f64 {
    let f = |x: f64| 1.0 - (-4.0 * x).exp() * (6.0 * PI * x).sin().powi(6);
    let (mut a, mut b) = (0.0, 1.0 / 6.0);
    let r = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..200 {
        let c = b - r * (b - a);
        let d = a + r * (b - a);
        if f(c) < f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    f(0.5 * (a + b))
}

#[cfg(test)]
mod tests;
