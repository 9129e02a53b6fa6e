//! Stationary random response in the frequency domain, exactly, by the Lyapunov equation.
//!
//! The ground acceleration is white noise `w` of two-sided power spectral density `S₀`
//! ((m/s²)²·s/rad; `E[w(t) w(t+τ)] = 2π S₀ δ(τ)`), optionally shaped by the Kanai–Tajimi
//! filter and then the Clough–Penzien filter. With the building, its TMDs and the filters
//! as one linear system `ṡ = A s + b w`, the stationary covariance `P` of the state solves
//! `A P + P Aᵀ + 2π S₀ b bᵀ = 0`, and the variance of a response `y = r·s` is `r P rᵀ`:
//! the exact value of `∫ |H(ω)|² S(ω) dω` over all frequencies, without quadrature error.
//!
//! The Lyapunov equation is solved by the Bartels–Stewart method on the complex Schur form
//! `A = Q T Q*` (nalgebra): `T Y + Y T* = −Q* W Q` is solved column by column from the
//! last, each column a triangular solve, and `P = Q Y Q*`; `O(n³)` for `n` states.
//!
//! A TMD with `k = 0` has no restoring force: its displacement has no stationary variance
//! (its stroke is infinite) but it does not act on the building, so its displacement state
//! is left out and every other response stays finite. A spring below 1e-12 of the
//! stiffest storey counts as none (its pole, ≈ −k/c, would otherwise put ~1/k into the
//! covariance and wash out the floors' digits). With `c = 0` too, the TMD is not
//! connected at all and its velocity is left out as well. A system that is not
//! asymptotically stable otherwise (an undamped mode: an eigenvalue on the imaginary axis
//! to rounding) has infinite variances.
//!
//! ## References
//! - R. H. Bartels, G. W. Stewart (1972). Solution of the matrix equation AX + XB = C.
//!   *Communications of the ACM* 15(9), 820–826.
//! - K. Kanai (1957); H. Tajimi (1960): the ground filter. R. W. Clough, J. Penzien
//!   (1975). *Dynamics of Structures*, §21: the high-pass second filter.

use nalgebra::{Complex, DMatrix, DVector, Schur};

use super::model::System;

/// The spectrum of a stationary ground acceleration; every `s0` is a two-sided power
/// spectral density in circular frequency ((m/s²)²·s/rad), every ω (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spectrum {
    /// `S(ω) = S₀`.
    WhiteNoise {
        /// PSD level S₀.
        s0: f64,
    },
    /// `S(ω) = S₀ (ω_g⁴ + 4ζ_g²ω_g²ω²) / ((ω_g² − ω²)² + 4ζ_g²ω_g²ω²)`.
    KanaiTajimi {
        /// PSD level S₀ of the bedrock white noise.
        s0: f64,
        /// Ground frequency ω_g (rad/s).
        omega_g: f64,
        /// Ground damping ratio ζ_g.
        zeta_g: f64,
    },
    /// Kanai–Tajimi times `ω⁴ / ((ω_f² − ω²)² + 4ζ_f²ω_f²ω²)`.
    CloughPenzien {
        /// PSD level S₀ of the bedrock white noise.
        s0: f64,
        /// Ground frequency ω_g (rad/s).
        omega_g: f64,
        /// Ground damping ratio ζ_g.
        zeta_g: f64,
        /// High-pass frequency ω_f (rad/s).
        omega_f: f64,
        /// High-pass damping ratio ζ_f.
        zeta_f: f64,
    },
}

/// A linear filter from white noise `w` to the ground acceleration:
/// `ż = A z + b w`, `a_g = c·z + d w`.
struct Filter {
    a: DMatrix<f64>,
    b: DVector<f64>,
    c: DVector<f64>,
    d: f64,
}

impl Spectrum {
    /// The PSD level S₀ of the white noise that drives it.
    pub fn s0(&self) -> f64 {
        match *self {
            Spectrum::WhiteNoise { s0 }
            | Spectrum::KanaiTajimi { s0, .. }
            | Spectrum::CloughPenzien { s0, .. } => s0,
        }
    }

    /// The two-sided PSD `S(ω)` of the ground acceleration ((m/s²)²·s/rad).
    pub fn psd(&self, omega: f64) -> f64 {
        let w2 = omega * omega;
        let kt = |s0: f64, wg: f64, zg: f64| {
            let (wg2, z) = (wg * wg, 4.0 * zg * zg * wg * wg * w2);
            s0 * (wg2 * wg2 + z) / ((wg2 - w2).powi(2) + z)
        };
        match *self {
            Spectrum::WhiteNoise { s0 } => s0,
            Spectrum::KanaiTajimi {
                s0,
                omega_g,
                zeta_g,
            } => kt(s0, omega_g, zeta_g),
            Spectrum::CloughPenzien {
                s0,
                omega_g,
                zeta_g,
                omega_f,
                zeta_f,
            } => {
                let wf2 = omega_f * omega_f;
                kt(s0, omega_g, zeta_g) * w2 * w2
                    / ((wf2 - w2).powi(2) + 4.0 * zeta_f * zeta_f * wf2 * w2)
            }
        }
    }

    fn filter(&self) -> Filter {
        // Kanai–Tajimi: ẍ_f + 2ζ_gω_g ẋ_f + ω_g² x_f = −w, a_g = −(2ζ_gω_g ẋ_f + ω_g² x_f).
        let kt = |wg: f64, zg: f64| {
            (
                DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -wg * wg, -2.0 * zg * wg]),
                DVector::from_vec(vec![0.0, -1.0]),
                DVector::from_vec(vec![-wg * wg, -2.0 * zg * wg]),
            )
        };
        match *self {
            Spectrum::WhiteNoise { .. } => Filter {
                a: DMatrix::zeros(0, 0),
                b: DVector::zeros(0),
                c: DVector::zeros(0),
                d: 1.0,
            },
            Spectrum::KanaiTajimi {
                omega_g, zeta_g, ..
            } => {
                let (a, b, c) = kt(omega_g, zeta_g);
                Filter { a, b, c, d: 0.0 }
            }
            Spectrum::CloughPenzien {
                omega_g,
                zeta_g,
                omega_f,
                zeta_f,
                ..
            } => {
                // ÿ + 2ζ_fω_f ẏ + ω_f² y = a_KT, a_g = ÿ = a_KT − 2ζ_fω_f ẏ − ω_f² y.
                let (akt, bkt, ckt) = kt(omega_g, zeta_g);
                let mut a = DMatrix::zeros(4, 4);
                a.view_mut((0, 0), (2, 2)).copy_from(&akt);
                a[(2, 3)] = 1.0;
                let (wf2, cf) = (omega_f * omega_f, 2.0 * zeta_f * omega_f);
                for j in 0..2 {
                    a[(3, j)] = ckt[j];
                }
                a[(3, 2)] = -wf2;
                a[(3, 3)] = -cf;
                let b = DVector::from_vec(vec![bkt[0], bkt[1], 0.0, 0.0]);
                let c = DVector::from_vec(vec![ckt[0], ckt[1], -wf2, -cf]);
                Filter { a, b, c, d: 0.0 }
            }
        }
    }
}

/// Standard deviations (RMS about the zero mean) of every response of
/// [`System::responses`] under the stationary ground acceleration `spectrum`, in the
/// responses' order; `∞` where the response has no stationary variance.
pub fn rms(system: &System, spectrum: &Spectrum) -> Vec<f64> {
    let storey = (0..system.floors())
        .map(|i| system.k_s[(i, i)])
        .fold(0.0, f64::max);
    let system = &system.without_springs_below(1e-12 * storey);
    let (a_s, b_s) = system.state_space();
    let map = system.responses();
    let f = spectrum.filter();
    let (ns, nf) = (a_s.nrows(), f.a.nrows());
    let n = ns + nf;
    let mut a = DMatrix::zeros(n, n);
    a.view_mut((0, 0), (ns, ns)).copy_from(&a_s);
    a.view_mut((ns, ns), (nf, nf)).copy_from(&f.a);
    let mut b = DVector::zeros(n);
    for i in 0..ns {
        for j in 0..nf {
            a[(i, ns + j)] = b_s[i] * f.c[j];
        }
        b[i] = b_s[i] * f.d;
    }
    for j in 0..nf {
        b[ns + j] = f.b[j];
    }
    // States without stationary variance (see the module doc).
    let (floors, dofs) = (system.floors(), system.dofs());
    let mut drop = vec![false; n];
    for (j, t) in system.tmds().iter().enumerate() {
        if t.k == 0.0 {
            drop[floors + j] = true;
            if t.c == 0.0 {
                drop[dofs + floors + j] = true;
            }
        }
    }
    let keep: Vec<usize> = (0..n).filter(|&i| !drop[i]).collect();
    let a = a.select_rows(&keep).select_columns(&keep);
    let b = b.select_rows(&keep);
    let p = lyapunov(&a, &b, 2.0 * std::f64::consts::PI * spectrum.s0());
    (0..map.len())
        .map(|r| {
            let row = map.rows.row(r);
            let touches_dropped = (0..row.len()).any(|i| drop[i] && row[i] != 0.0);
            match &p {
                Some(p) if !touches_dropped => {
                    // Responses do not read the filter states (no feed-through).
                    let at = |i: usize| if i < row.len() { row[i] } else { 0.0 };
                    let rk = DVector::from_iterator(keep.len(), keep.iter().map(|&i| at(i)));
                    (rk.dot(&(p * &rk))).max(0.0).sqrt()
                }
                _ => f64::INFINITY,
            }
        })
        .collect()
}

/// The stationary covariance `P` of `ṡ = A s + b w` with `E[w(t)w(t+τ)] = q δ(τ)`, the
/// solution of `A P + P Aᵀ + q b bᵀ = 0`; `None` unless every eigenvalue of `A` has a
/// negative real part.
pub fn lyapunov(a: &DMatrix<f64>, b: &DVector<f64>, q: f64) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    let scale = a.amax().max(f64::MIN_POSITIVE);
    let ac = a.map(|v| Complex::new(v, 0.0));
    let (qm, t) = Schur::try_new(ac, 1e-14, 100 * n.max(10))?.unpack();
    // Stable: every eigenvalue (the diagonal of T) in the left half-plane. An undamped
    // mode's eigenvalue ±iω comes out with a real part of rounding size (~1e-16 of ‖A‖)
    // and either sign; a slow real pole (−k/c of a soft TMD) is tiny too but not small
    // against its own modulus.
    let unstable = |l: Complex<f64>| l.re >= -1e-13 * scale && l.re >= -1e-6 * l.norm();
    if (0..n).any(|i| unstable(t[(i, i)])) {
        return None;
    }
    // F = Q* (q b bᵀ) Q = q g g*, g = Q* b.
    let g = qm.adjoint() * b.map(|v| Complex::new(v, 0.0));
    let mut y = DMatrix::<Complex<f64>>::zeros(n, n);
    let mut rhs = DVector::<Complex<f64>>::zeros(n);
    for j in (0..n).rev() {
        // (T + conj(t_jj) I) y_j = −f_j − Σ_{k>j} conj(t_jk) y_k.
        for i in 0..n {
            let mut s = -g[i] * g[j].conj() * q;
            for k in j + 1..n {
                s -= t[(j, k)].conj() * y[(i, k)];
            }
            rhs[i] = s;
        }
        let shift = t[(j, j)].conj();
        for i in (0..n).rev() {
            let mut s = rhs[i];
            for k in i + 1..n {
                s -= t[(i, k)] * y[(k, j)];
            }
            y[(i, j)] = s / (t[(i, i)] + shift);
        }
    }
    let p = &qm * y * qm.adjoint();
    Some(p.map(|z| z.re))
}
