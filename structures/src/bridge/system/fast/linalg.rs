//! The small dense linear algebra of the fast path's time step: dot products, row
//! combinations, the Woodbury block's inverse and solve, and Newmark's predictor and
//! corrector on modal coordinates. Nothing here allocates except the set-up helpers
//! (`small_inverse`, `flat`).

use nalgebra::DMatrix;

use super::super::Shape;
use super::MAX_CONN;
use crate::ModelError;

/// Dot product with two independent accumulators. The vectors of the step are short (a
/// few modes, a few vehicle DOFs): a plain left-to-right sum is one chain of dependent
/// additions, and wider unrolling costs more in loop set-up than it saves.
#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let (mut s0, mut s1) = (0.0, 0.0);
    let mut i = 0;
    while i + 1 < n {
        s0 += a[i] * b[i];
        s1 += a[i + 1] * b[i + 1];
        i += 2;
    }
    if i < n {
        s0 += a[i] * b[i];
    }
    s0 + s1
}

/// `(ψ·u, ψ·v)` in one pass: the displacement and velocity of the bridge under a
/// connection.
#[inline]
pub(crate) fn dot2(psi: &[f64], u: &[f64], v: &[f64]) -> (f64, f64) {
    let n = psi.len().min(u.len()).min(v.len());
    let (psi, u, v) = (&psi[..n], &u[..n], &v[..n]);
    let (mut su, mut sv) = (0.0, 0.0);
    for i in 0..n {
        su += psi[i] * u[i];
        sv += psi[i] * v[i];
    }
    (su, sv)
}

/// `out = Σ val · row d` over the entries `(d, val)` of the sparse vector g, rows of width
/// `width` taken from the row-major `rows`: `Φᵀ g` for the modes, `R g` for the residual.
#[inline]
pub(crate) fn combine_rows(rows: &[f64], width: usize, g: &Shape, out: &mut [f64]) {
    out.fill(0.0);
    for &(d, val) in g {
        if val != 0.0 {
            axpy(val, &rows[d * width..(d + 1) * width], out);
        }
    }
}

#[inline]
pub(crate) fn axpy(s: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += s * xi;
    }
}

/// Small dense inverse (row-major) of a symmetric positive definite matrix.
pub(crate) fn small_inverse(a: &DMatrix<f64>) -> Result<Vec<f64>, ModelError> {
    let n = a.nrows();
    if n == 0 {
        return Ok(Vec::new());
    }
    let inv = a
        .clone()
        .cholesky()
        .ok_or_else(|| {
            ModelError::failed("vehicle: vehicle/TMD mass block is not positive definite")
        })?
        .inverse();
    Ok((0..n * n).map(|k| inv[(k / n, k % n)]).collect())
}

pub(crate) fn flat(m: &DMatrix<f64>) -> Vec<f64> {
    let n = m.ncols();
    (0..m.nrows() * n).map(|k| m[(k / n, k % n)]).collect()
}

/// Solves the `r × r` symmetric positive definite system `h y = b` in place by Cholesky
/// (`h = I + S G S` with G a Gram matrix: its eigenvalues are ≥ 1, so no pivoting is
/// needed and the factorisation cannot break down). Reads the lower triangle of `h` only
/// and overwrites it with the factor, whose diagonal holds the reciprocals 1/l_jj (one
/// division per column instead of one per entry: this solve is on the critical path of
/// every step).
#[inline]
pub(crate) fn solve_spd_small(
    h: &mut [[f64; MAX_CONN]; MAX_CONN],
    b: &mut [f64; MAX_CONN],
    r: usize,
) {
    for j in 0..r {
        let (done, rest) = h.split_at_mut(j + 1);
        let row_j = &mut done[j];
        let inv = 1.0 / (row_j[j] - dot(&row_j[..j], &row_j[..j])).sqrt();
        row_j[j] = inv;
        for row_i in rest[..r - j - 1].iter_mut() {
            row_i[j] = (row_i[j] - dot(&row_i[..j], &row_j[..j])) * inv;
        }
    }
    for i in 0..r {
        b[i] = (b[i] - dot(&h[i][..i], &b[..i])) * h[i][i];
    }
    for i in (0..r).rev() {
        let s = b[i] - (i + 1..r).map(|k| h[k][i] * b[k]).sum::<f64>();
        b[i] = s * h[i][i];
    }
}

/// Newmark predictors `ũ = u + Δt·v + βΔt²·a`, `ṽ = v + γΔt·a` of `[u, v, a]`.
#[inline]
pub(crate) fn predict(x: &[Vec<f64>; 3], t: &mut [Vec<f64>; 2], dt: f64, hb: f64, hg: f64) {
    let [u, v, a] = x;
    let [ut, vt] = t;
    for ((((ut, vt), u), v), a) in ut.iter_mut().zip(vt.iter_mut()).zip(u).zip(v).zip(a) {
        *ut = u + dt * v + hb * a;
        *vt = v + hg * a;
    }
}

/// `u = ũ + βΔt²·a`, `v = ṽ + γΔt·a` with the new accelerations in `x[2]`.
#[inline]
pub(crate) fn correct(x: &mut [Vec<f64>; 3], t: &[Vec<f64>; 2], hb: f64, hg: f64) {
    let [u, v, a] = x;
    for ((((u, v), a), ut), vt) in u
        .iter_mut()
        .zip(v.iter_mut())
        .zip(a.iter())
        .zip(&t[0])
        .zip(&t[1])
    {
        *u = ut + hb * a;
        *v = vt + hg * a;
    }
}
