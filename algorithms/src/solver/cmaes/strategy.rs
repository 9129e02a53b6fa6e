//! The (μ/μ_w, λ)-CMA-ES of Hansen's tutorial (arXiv:1604.00772v2): default strategy
//! parameters (Appendix A, Table 1, with the active negative weights), sampling and one
//! generation's update (the algorithm summary of Appendix A, with `c_m = 1`). Equation
//! numbers refer to that summary.

use nalgebra::{DMatrix, SymmetricEigen};
use serde::{Deserialize, Serialize};

/// The default strategy parameters for dimension `n` and population `λ` (Table 1).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Strategy {
    /// Dimension (free variables).
    pub n: usize,
    /// Population size λ.
    pub lambda: usize,
    /// Parents μ = ⌊λ/2⌋: the samples with a positive weight.
    pub mu: usize,
    /// `w_1 … w_λ`: the first μ positive and summing to 1, the others zero or negative
    /// (scaled by `min(α_μ⁻, α_μeff⁻, α_posdef⁻)` so that their sum is minus it).
    pub weights: Vec<f64>,
    /// Variance effective selection mass of the positive weights.
    pub mueff: f64,
    /// Learning rate of the evolution path `p_c`.
    pub cc: f64,
    /// Learning rate of the conjugate evolution path `p_σ`.
    pub cs: f64,
    /// Learning rate of the rank-one update.
    pub c1: f64,
    /// Learning rate of the rank-μ update.
    pub cmu: f64,
    /// Damping of the step-size update `d_σ`.
    pub ds: f64,
    /// `E‖N(0, I)‖ ≈ √n (1 − 1/(4n) + 1/(21n²))`.
    pub chi_n: f64,
}

impl Strategy {
    /// Table 1 of the tutorial, with `α_cov = 2` and `c_m = 1`.
    pub fn new(n: usize, lambda: usize) -> Self {
        let nf = n as f64;
        let mu = lambda / 2;
        let raw: Vec<f64> = (1..=lambda)
            .map(|i| (((lambda + 1) as f64) / 2.0).ln() - (i as f64).ln())
            .collect();
        let (pos, neg) = raw.split_at(mu);
        let sum_pos: f64 = pos.iter().sum();
        let mueff = sum_pos * sum_pos / pos.iter().map(|w| w * w).sum::<f64>();
        let sum_neg: f64 = neg.iter().map(|w| w.abs()).sum();
        let mueff_neg = if sum_neg > 0.0 {
            sum_neg * sum_neg / neg.iter().map(|w| w * w).sum::<f64>()
        } else {
            0.0
        };
        let alpha_cov = 2.0;
        let c1 = alpha_cov / ((nf + 1.3).powi(2) + mueff);
        let cmu = (1.0 - c1).min(
            alpha_cov * (0.25 + mueff + 1.0 / mueff - 2.0)
                / ((nf + 2.0).powi(2) + alpha_cov * mueff / 2.0),
        );
        let alpha_mu = 1.0 + c1 / cmu;
        let alpha_mueff = 1.0 + 2.0 * mueff_neg / (mueff + 2.0);
        let alpha_posdef = (1.0 - c1 - cmu) / (nf * cmu);
        let neg_scale = if sum_neg > 0.0 {
            alpha_mu.min(alpha_mueff).min(alpha_posdef) / sum_neg
        } else {
            0.0
        };
        let weights = raw
            .iter()
            .enumerate()
            .map(|(i, &w)| if i < mu { w / sum_pos } else { w * neg_scale })
            .collect();
        let cs = (mueff + 2.0) / (nf + mueff + 5.0);
        Self {
            n,
            lambda,
            mu,
            weights,
            mueff,
            cc: (4.0 + mueff / nf) / (nf + 4.0 + 2.0 * mueff / nf),
            cs,
            c1,
            cmu,
            ds: 1.0 + 2.0 * (((mueff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + cs,
            chi_n: nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf)),
        }
    }

    /// Generations between two eigendecompositions: `1/(10 n (c1 + cμ))` (the tutorial's
    /// lazy update, B.2), at least one.
    pub fn decomposition_gap(&self) -> f64 {
        1.0 / (10.0 * self.n as f64 * (self.c1 + self.cmu))
    }
}

/// The search distribution `N(m, σ² C)` in the normalised genotype space and its paths.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct Distribution {
    /// Mean `m`.
    pub mean: Vec<f64>,
    /// Step size `σ`.
    pub sigma: f64,
    /// Covariance matrix `C`, row-major `n × n`.
    pub c: Vec<f64>,
    /// Eigenvectors of `C` at the last decomposition, row-major, one per column.
    pub b: Vec<f64>,
    /// Square roots of the eigenvalues of `C` at the last decomposition.
    pub d: Vec<f64>,
    /// Evolution path `p_c`.
    pub pc: Vec<f64>,
    /// Conjugate evolution path `p_σ`.
    pub ps: Vec<f64>,
    /// Generations (updates) done.
    pub generation: u64,
    /// The generation of the last eigendecomposition.
    pub decomposed_at: u64,
}

/// One sampled generation: the standard normal vectors `z_k`, the steps `y_k = B D z_k`
/// and the genotypes `m + σ y_k`.
pub(super) struct Sample {
    pub z: Vec<Vec<f64>>,
    pub y: Vec<Vec<f64>>,
    pub x: Vec<Vec<f64>>,
}

impl Distribution {
    /// `N(mean, σ² I)`.
    pub fn new(mean: Vec<f64>, sigma: f64) -> Self {
        let n = mean.len();
        let eye: Vec<f64> = (0..n * n)
            .map(|k| if k / n == k % n { 1.0 } else { 0.0 })
            .collect();
        Self {
            sigma,
            c: eye.clone(),
            b: eye,
            d: vec![1.0; n],
            pc: vec![0.0; n],
            ps: vec![0.0; n],
            mean,
            generation: 0,
            decomposed_at: 0,
        }
    }

    /// Dimension.
    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    /// `C_ii`.
    pub fn c_diag(&self, i: usize) -> f64 {
        self.c[i * self.dim() + i]
    }

    /// The columns of `B·diag(D)` (with `scaled`) or of `B`, each contiguous: column
    /// `j` is `cols[j n .. (j + 1) n]`, its entries `b_ij·d_j` as Eq. (39) multiplies.
    fn columns(&self, scaled: bool) -> Vec<f64> {
        let n = self.dim();
        let mut cols = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                let b = self.b[i * n + j];
                cols[j * n + i] = if scaled { b * self.d[j] } else { b };
            }
        }
        cols
    }

    /// `B z`, which is `C^{-1/2} y` for `y = B D z` (with the `B`, `D` that sampled `y`).
    fn bz(&self, z: &[f64]) -> Vec<f64> {
        times_columns(&self.columns(false), z)
    }

    /// λ samples from the given standard normal vectors (Eqs. (38)–(40)).
    pub fn sample(&self, z: Vec<Vec<f64>>) -> Sample {
        // `B D z` (Eq. (39)) for every point, from one copy of the columns of `B D`.
        let bd = self.columns(true);
        let y: Vec<Vec<f64>> = z.iter().map(|zk| times_columns(&bd, zk)).collect();
        let x = y
            .iter()
            .map(|yk| {
                self.mean
                    .iter()
                    .zip(yk)
                    .map(|(m, v)| m + self.sigma * v)
                    .collect()
            })
            .collect();
        Sample { z, y, x }
    }

    /// One generation's update from a sample and its ranking (`order[0]` the best):
    /// recombination and mean (Eqs. (41)–(42)), `p_σ` (43), `σ` (44), `h_σ` and `p_c`
    /// (45), `C` (47) with the active weights `w°` of Eq. (46). Returns `h_σ`. The
    /// eigendecomposition is not renewed here (see [`Distribution::decompose_if_due`]).
    pub fn update(&mut self, sp: &Strategy, sample: &Sample, order: &[usize]) -> bool {
        let n = self.dim();
        let mut y_w = vec![0.0; n];
        let mut z_w = vec![0.0; n];
        for (k, &idx) in order.iter().take(sp.mu).enumerate() {
            let w = sp.weights[k];
            for i in 0..n {
                y_w[i] += w * sample.y[idx][i];
                z_w[i] += w * sample.z[idx][i];
            }
        }
        // Eq. (42) with c_m = 1.
        for (m, y) in self.mean.iter_mut().zip(&y_w) {
            *m += self.sigma * y;
        }
        // Eq. (43): p_σ ← (1 − cσ) p_σ + √(cσ(2 − cσ)μeff) C^{-1/2} ⟨y⟩_w.
        let inv_sqrt_c_yw = self.bz(&z_w);
        let a = (sp.cs * (2.0 - sp.cs) * sp.mueff).sqrt();
        for (p, v) in self.ps.iter_mut().zip(&inv_sqrt_c_yw) {
            *p = (1.0 - sp.cs) * *p + a * v;
        }
        let ps_norm = norm(&self.ps);
        // Eq. (45): h_σ, with g + 1 the number of this generation.
        let g1 = (self.generation + 1) as f64;
        let hsig = ps_norm / (1.0 - (1.0 - sp.cs).powf(2.0 * g1)).sqrt()
            < (1.4 + 2.0 / (n as f64 + 1.0)) * sp.chi_n;
        let h = if hsig { 1.0 } else { 0.0 };
        let a = h * (sp.cc * (2.0 - sp.cc) * sp.mueff).sqrt();
        for (p, y) in self.pc.iter_mut().zip(&y_w) {
            *p = (1.0 - sp.cc) * *p + a * y;
        }
        // Eqs. (46)–(47).
        let delta_h = (1.0 - h) * sp.cc * (2.0 - sp.cc);
        let sum_w: f64 = sp.weights.iter().sum();
        let keep = 1.0 + sp.c1 * delta_h - sp.c1 - sp.cmu * sum_w;
        let rank_mu: Vec<(f64, &[f64])> = order
            .iter()
            .enumerate()
            .map(|(k, &idx)| {
                let w = sp.weights[k];
                let w_circ = if w >= 0.0 {
                    w
                } else {
                    // ‖C^{-1/2} y‖² = ‖B z‖² = ‖z‖².
                    let z2: f64 = sample.z[idx].iter().map(|v| v * v).sum();
                    if z2 > 0.0 {
                        w * n as f64 / z2
                    } else {
                        0.0
                    }
                };
                (sp.cmu * w_circ, sample.y[idx].as_slice())
            })
            .filter(|(w, _)| *w != 0.0)
            .collect();
        // Element (i, j) is `keep·c + c1·pc_i·pc_j`, then `+ w·y_i·y_j` for each point
        // in turn: the same operations in the same order as a loop over the points inside
        // the element's, but with the elements of a row independent (they vectorise).
        for i in 0..n {
            let row = &mut self.c[i * n..(i + 1) * n];
            let c1_pc_i = sp.c1 * self.pc[i];
            for (v, pc_j) in row.iter_mut().zip(&self.pc) {
                *v = keep * *v + c1_pc_i * pc_j;
            }
            for (w, y) in &rank_mu {
                let w_y_i = w * y[i];
                for (v, y_j) in row.iter_mut().zip(y.iter()) {
                    *v += w_y_i * y_j;
                }
            }
        }
        // Eq. (44).
        self.sigma *= ((sp.cs / sp.ds) * (ps_norm / sp.chi_n - 1.0)).exp();
        self.generation += 1;
        hsig
    }

    /// Renews `B` and `D` from `C` once `sp.decomposition_gap()` generations have passed
    /// since the last decomposition (symmetrising `C` first). Returns `false` if `C` is no
    /// longer positive definite (a numerical breakdown: the run must stop).
    pub fn decompose_if_due(&mut self, sp: &Strategy) -> bool {
        if ((self.generation - self.decomposed_at) as f64) < sp.decomposition_gap() {
            return true;
        }
        self.decomposed_at = self.generation;
        let n = self.dim();
        for i in 0..n {
            for j in 0..i {
                let v = 0.5 * (self.c[i * n + j] + self.c[j * n + i]);
                self.c[i * n + j] = v;
                self.c[j * n + i] = v;
            }
        }
        if self.c.iter().any(|v| !v.is_finite()) {
            return false;
        }
        let eig = SymmetricEigen::new(DMatrix::from_row_slice(n, n, &self.c));
        if eig.eigenvalues.iter().any(|&e| !(e > 0.0 && e.is_finite())) {
            return false;
        }
        self.d = eig.eigenvalues.iter().map(|e| e.sqrt()).collect();
        for i in 0..n {
            for j in 0..n {
                self.b[i * n + j] = eig.eigenvectors[(i, j)];
            }
        }
        true
    }

    /// Condition number of `C` at the last decomposition (`max D² / min D²`).
    pub fn condition(&self) -> f64 {
        let max = self.d.iter().cloned().fold(0.0, f64::max);
        let min = self.d.iter().cloned().fold(f64::INFINITY, f64::min);
        (max / min).powi(2)
    }
}

/// Euclidean norm.
/// `M z` from the columns of `M` (`cols[j n .. (j + 1) n]` is column `j`): for every row
/// `i`, the sum of `m_ij·z_j` over ascending `j` from the neutral element of
/// `Iterator::sum`, the same operations in the same order as
/// `(0..n).map(|j| m_ij * z[j]).sum()`, bit for bit; but the rows' sums are independent
/// and the columns contiguous, so they vectorise (the row-by-row form was one chain of
/// dependent additions, a sixth of a generation at n = 40).
fn times_columns(cols: &[f64], z: &[f64]) -> Vec<f64> {
    let n = z.len();
    let zero: f64 = std::iter::empty::<f64>().sum();
    let mut out = vec![zero; n];
    for (col, &zj) in cols.chunks_exact(n).zip(z) {
        for (o, m) in out.iter_mut().zip(col) {
            *o += m * zj;
        }
    }
    out
}

pub(super) fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}
