//! The fast path of the coupled crossing: the same equations and the same Newmark scheme
//! as [`Crossing::simulate_dense`], solved by exploiting their structure.
//!
//! 1. **Bridge in modal coordinates, all modes kept.** With the mass-normalised modes Φ
//!    of the bridge alone, `u_b = Φ η` turns M_b, K_b and C_b = βK_b into I, Ω² and βΩ².
//!    Newmark is invariant under a constant linear change of coordinates, so keeping all
//!    `nb` modes is exact (no truncation): results agree with the physical dense path to
//!    rounding.
//! 2. **Acceleration form.** With `ũ = u + Δt·v + Δt²/4·a`, `ṽ = v + Δt/2·a`, the new
//!    accelerations solve `A a = F − C ṽ − K ũ`, `A = M + Δt/2·C + Δt²/4·K`.
//! 3. **Woodbury over the connections.** `A = blockdiag(D, A_y) + Σ_c σ_c w_c w_cᵀ`: D is
//!    the (diagonal) modal bridge block, A_y the small vehicle + TMD-mass block, and each
//!    tyre or TMD spring–damper is a rank-one term with `w = (−ψ ; e_y)`, `ψ = Φᵀ g`, g the
//!    shape functions under the tyre (or the unit vector of the TMD's node),
//!    `σ = Δt/2·c + Δt²/4·k`. A step costs a few dozen length-`nb` vector operations
//!    and a connections × connections solve.
//!
//! 4. **Unilateral contact** ([`Contact::Unilateral`], see the parent module): a tyre off
//!    the surface is no connection. Its row and column of the Woodbury matrix become the
//!    identity's (so its `z` is 0: exactly the system without it), its spring–damper
//!    force and its static load leave the right-hand side and its vehicle DOF carries
//!    `−P_i` instead. The Newmark predictors do not depend on the set of tyres on the
//!    surface, so a re-solve of the step only recomputes the right-hand side, the small
//!    Woodbury system and the corrector. Bilateral runs skip all of it.
//!
//! Everything that depends only on the bridge, the vehicle's path and Δt (the ψ of every
//! tyre at every step, `D⁻¹ψ`, their mutual products) is computed once when the
//! [`Crossing`] is built; a TMD design changes only the small blocks. Nothing is
//! allocated inside the time loop. A test checks this path against the dense one to 1e-9.

use nalgebra::{DMatrix, DVector};

use super::{
    check_tmds, contact_sweep, contact_unsettled, Contact, Crossing, Response, Shape, Tmd,
    FULL_SWEEPS, MAX_CONTACT_SWEEPS,
};
use crate::ModelError;

mod lanes;
#[cfg(test)]
pub(crate) use lanes::Simd;
pub use lanes::LANES;

/// Above this many modes the tyre–TMD Woodbury couplings `Φ_d D⁻¹ψ` come from a table of
/// every free DOF built with the crossing; at or below it they are computed in the step
/// (a dot product of the kept modes), which keeps the crossing's tables small enough to
/// stay in cache when a robust problem cycles through its samples.
pub(crate) const GAD_TABLE_MODES: usize = 16;

/// Most connections (tyres + TMDs) the fixed-size Woodbury system holds.
const MAX_CONN: usize = 16;

/// Design-independent data, built once per crossing.
#[derive(Debug, Clone)]
pub(crate) struct FastData {
    /// Bridge modes integrated by Newmark (the lowest `nb`).
    nb: usize,
    /// Free bridge DOFs.
    nf: usize,
    /// ω² of every kept bridge mode (rad²/s²).
    omega2: Vec<f64>,
    /// Modal damping `2ζ_j ω_j` of every kept bridge mode (1/s).
    cmodal: Vec<f64>,
    /// 1 / (1 + Δt/2·c_j + Δt²/4·ω_j²): the inverse modal bridge block.
    dinv: Vec<f64>,
    /// Φ row-major over the kept modes: `phi[k·nb + j]` = mode j at free DOF k.
    phi: Vec<f64>,
    /// ψ under every tyre at every step, `[(step · tyres + tyre) · nb ..]`, zeros off the
    /// bridge. (Moving forces have no table: their loads are projected in the step.)
    psi: Vec<f64>,
    /// `D⁻¹ ψ`, same layout.
    dpsi: Vec<f64>,
    /// ψ at midspan.
    psi_mid: Vec<f64>,
    /// `ψ_iᵀ D⁻¹ ψ_j` of every pair of tyres at every step, `[(step · tyres + i) · tyres + j]`.
    gaa: Vec<f64>,
    /// `Φ D⁻¹ ψ` under every tyre at every step: entry d is the Woodbury coupling of the
    /// tyre with a TMD at free DOF d, `[(step · tyres + tyre) · nf + d]`; empty with at
    /// most [`GAD_TABLE_MODES`] modes (computed in the step).
    gad: Vec<f64>,
    /// The static correction of the truncated modes; `None` with every mode kept.
    pub(crate) residual: Option<Residual>,
}

/// The residual flexibility `R = K⁻¹ − Φ_r Ω_r⁻² Φ_rᵀ` (m/N) of the modes left out of the
/// basis, at the points where loads act and responses are read: the truncated modes'
/// static response to the loads of the step (the mode-acceleration method). With it the
/// quasi-static part of the response is exact whatever the basis; only the inertia and
/// damping of the truncated modes are left out.
#[derive(Debug, Clone)]
pub(crate) struct Residual {
    /// R on the free DOFs, row-major `nf × nf`.
    full: Vec<f64>,
    /// `g_iᵀ R g_j` of every pair of tyres at every step, `[(step · tyres + i) · tyres + j]`.
    raa: Vec<f64>,
    /// `g_midᵀ R g` under every tyre at every step, `[step · tyres + tyre]`.
    mid_axle: Vec<f64>,
    /// `R g_mid` (the midspan row of R), length `nf`.
    mid: Vec<f64>,
}

impl FastData {
    /// The tables of a crossing: `omega` (rad/s) and `phi` (mass-normalised columns) the
    /// modes of the bridge alone, `kb` its stiffness (N/m; for the residual flexibility
    /// when `kept` < all modes), `cmodal` the modal damping of every mode (1/s,
    /// [`Beam::modal_damping`](super::super::beam::Beam::modal_damping)), Δt (s), the
    /// shape functions under every tyre at every step and at midspan.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        omega: &DVector<f64>,
        phi: &DMatrix<f64>,
        kb: &DMatrix<f64>,
        kept: usize,
        cmodal: &[f64],
        dt: f64,
        shapes: &[Option<Shape>],
        mid: &Shape,
        axles: usize,
    ) -> Self {
        let nf = omega.len();
        let nb = kept.clamp(1, nf);
        let omega2: Vec<f64> = omega.iter().take(nb).map(|w| w * w).collect();
        let cmodal = cmodal[..nb].to_vec();
        let dinv: Vec<f64> = omega2
            .iter()
            .zip(&cmodal)
            .map(|(w2, c)| 1.0 / (1.0 + 0.5 * dt * c + 0.25 * dt * dt * w2))
            .collect();
        let phi_r: Vec<f64> = (0..nf * nb).map(|k| phi[(k / nb, k % nb)]).collect();
        let mut fd = Self {
            nb,
            nf,
            omega2,
            cmodal,
            dinv,
            phi: phi_r,
            psi: vec![0.0; shapes.len() * nb],
            dpsi: vec![0.0; shapes.len() * nb],
            psi_mid: vec![0.0; nb],
            gaa: vec![0.0; shapes.len() * axles],
            gad: Vec::new(),
            residual: None,
        };
        for (i, sh) in shapes.iter().enumerate() {
            if let Some(sh) = sh {
                let mut psi = vec![0.0; nb];
                fd.project(sh, &mut psi);
                for ((dp, d), p) in fd.dpsi[i * nb..(i + 1) * nb]
                    .iter_mut()
                    .zip(&fd.dinv)
                    .zip(&psi)
                {
                    *dp = d * p;
                }
                fd.psi[i * nb..(i + 1) * nb].copy_from_slice(&psi);
            }
        }
        if nb > GAD_TABLE_MODES {
            fd.gad = vec![0.0; shapes.len() * nf];
        }
        for (i, sh) in shapes.iter().enumerate() {
            if sh.is_some() && !fd.gad.is_empty() {
                let dpsi = &fd.dpsi[i * nb..(i + 1) * nb];
                for d in 0..nf {
                    fd.gad[i * nf + d] = dot(&fd.phi[d * nb..(d + 1) * nb], dpsi);
                }
            }
        }
        for (step, g) in fd.gaa.chunks_exact_mut((axles * axles).max(1)).enumerate() {
            for i in 0..axles {
                for j in 0..axles {
                    let (oi, oj) = ((step * axles + i) * nb, (step * axles + j) * nb);
                    g[i * axles + j] = dot(&fd.psi[oi..oi + nb], &fd.dpsi[oj..oj + nb]);
                }
            }
        }
        let mut pm = vec![0.0; nb];
        fd.project(mid, &mut pm);
        fd.psi_mid = pm;
        if nb < nf {
            fd.residual = Some(Residual::new(omega, phi, kb, nb, shapes, mid, axles));
        }
        fd
    }

    /// `out = Φᵀ g` for a sparse bridge vector g.
    fn project(&self, g: &Shape, out: &mut [f64]) {
        combine_rows(&self.phi, self.nb, g, out);
    }

    /// Row `d` of Φ: the modal vector of a unit load at free DOF d.
    fn row(&self, d: usize) -> &[f64] {
        &self.phi[d * self.nb..(d + 1) * self.nb]
    }

    /// Bridge modes integrated by Newmark.
    pub(crate) fn modes(&self) -> usize {
        self.nb
    }
}

impl Residual {
    /// `(R g)_d`: the static correction at free DOF d per unit load on shape `g` (m/N).
    #[inline]
    fn at(&self, g: &Shape, d: usize) -> f64 {
        let nf = self.mid.len();
        let row = &self.full[d * nf..(d + 1) * nf];
        g.iter().map(|&(k, val)| val * row[k]).sum()
    }

    fn new(
        omega: &DVector<f64>,
        phi: &DMatrix<f64>,
        kb: &DMatrix<f64>,
        nb: usize,
        shapes: &[Option<Shape>],
        mid: &Shape,
        axles: usize,
    ) -> Self {
        let nf = omega.len();
        let mut r = kb
            .clone()
            .cholesky()
            .expect("bridge stiffness is positive definite")
            .inverse();
        for j in 0..nb {
            let col = phi.column(j);
            r.ger(-1.0 / (omega[j] * omega[j]), &col, &col, 1.0);
        }
        let r = (&r + r.transpose()) * 0.5;
        let full: Vec<f64> = (0..nf * nf).map(|k| r[(k / nf, k % nf)]).collect();
        let apply = |g: &Shape, out: &mut [f64]| combine_rows(&full, nf, g, out);
        let at = |v: &[f64], g: &Shape| g.iter().map(|&(d, val)| val * v[d]).sum::<f64>();
        let mut raa = vec![0.0; shapes.len() * axles];
        let mut mid_axle = vec![0.0; shapes.len()];
        let mut rj = vec![0.0; nf];
        for (k, sh) in shapes.iter().enumerate() {
            let Some(sh) = sh else { continue };
            let (step, j) = (k / axles, k % axles);
            apply(sh, &mut rj);
            let rj = &rj[..];
            mid_axle[k] = at(rj, mid);
            for i in 0..axles {
                if let Some(si) = &shapes[step * axles + i] {
                    raa[(step * axles + i) * axles + j] = at(rj, si);
                }
            }
        }
        let mut mid_row = vec![0.0; nf];
        apply(mid, &mut mid_row);
        Self {
            full,
            raa,
            mid_axle,
            mid: mid_row,
        }
    }
}

/// Dot product with two independent accumulators. The vectors of the step are short (a
/// few modes, a few vehicle DOFs): a plain left-to-right sum is one chain of dependent
/// additions, and wider unrolling costs more in loop set-up than it saves.
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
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
fn dot2(psi: &[f64], u: &[f64], v: &[f64]) -> (f64, f64) {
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
fn combine_rows(rows: &[f64], width: usize, g: &Shape, out: &mut [f64]) {
    out.fill(0.0);
    for &(d, val) in g {
        if val != 0.0 {
            axpy(val, &rows[d * width..(d + 1) * width], out);
        }
    }
}

#[inline]
fn axpy(s: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += s * xi;
    }
}

/// One spring–damper between a "y" DOF (vehicle or TMD, index into the y block) and the
/// bridge.
#[derive(Debug, Clone, Copy)]
struct Conn {
    y: usize,
    k: f64,
    c: f64,
    /// √σ, σ = Δt/2·c + Δt²/4·k ≥ 0.
    sqrt_sigma: f64,
    /// Axle index for a tyre, TMD index for a TMD.
    axle: Option<usize>,
    tmd: usize,
}

/// Small dense inverse (row-major) of a symmetric positive definite matrix.
fn small_inverse(a: &DMatrix<f64>) -> Result<Vec<f64>, ModelError> {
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

fn flat(m: &DMatrix<f64>) -> Vec<f64> {
    let n = m.ncols();
    (0..m.nrows() * n).map(|k| m[(k / n, k % n)]).collect()
}

/// Solves the `r × r` symmetric positive definite system `h y = b` in place by Cholesky
/// (`h = I + S G S` with G a Gram matrix: its eigenvalues are ≥ 1, so no pivoting is
/// needed and the factorisation cannot break down). Reads the lower triangle of `h` only
/// and overwrites it with the factor, whose diagonal holds the reciprocals 1/l_jj (one
/// division per column instead of one per entry: this solve is on the critical path of
/// every step).
fn solve_spd_small(h: &mut [[f64; MAX_CONN]; MAX_CONN], b: &mut [f64; MAX_CONN], r: usize) {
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
fn predict(x: &[Vec<f64>; 3], t: &mut [Vec<f64>; 2], dt: f64, hb: f64, hg: f64) {
    let [u, v, a] = x;
    let [ut, vt] = t;
    for ((((ut, vt), u), v), a) in ut.iter_mut().zip(vt.iter_mut()).zip(u).zip(v).zip(a) {
        *ut = u + dt * v + hb * a;
        *vt = v + hg * a;
    }
}

/// `u = ũ + βΔt²·a`, `v = ṽ + γΔt·a` with the new accelerations in `x[2]`.
fn correct(x: &mut [Vec<f64>; 3], t: &[Vec<f64>; 2], hb: f64, hg: f64) {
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

/// Per-step mutable buffers: the state of the modal bridge (η) and the y DOFs, their
/// predictors, the right-hand sides and the Woodbury system. Allocated once, before the
/// time loop.
struct Work {
    eta: [Vec<f64>; 3],
    y: [Vec<f64>; 3],
    eta_t: [Vec<f64>; 2],
    y_t: [Vec<f64>; 2],
    rb: Vec<f64>,
    ry: Vec<f64>,
    /// The Woodbury matrix `I + S G S` (dimensionless), then its Cholesky factor.
    h: [[f64; MAX_CONN]; MAX_CONN],
    /// The Woodbury right-hand side `S q` (√kg·m/s²), solved in place for y, then scaled
    /// to `z = S y` (N).
    z: [f64; MAX_CONN],
    /// Whether each connection acts: a unilateral tyre off the surface does not; TMDs and
    /// bilateral tyres always do.
    on: [bool; MAX_CONN],
    /// Contact force (N) of every tyre connection at t_{n+1}, the would-be force of its
    /// spring–damper for a tyre off the surface (unilateral contact only).
    force: [f64; MAX_CONN],
    /// Static correction (m, upward) of the bridge displacement at every connection in
    /// this step: the truncated modes' response to the loads of the last settled step
    /// (zero with every mode kept).
    s: [f64; MAX_CONN],
    /// Loads on the bridge (N, upward) of the last settled state: every tyre, then every
    /// TMD (reduced basis only).
    p: Vec<f64>,
    /// Shape functions and loads (N) of the moving forces on the bridge in this step.
    fsh: Vec<(Shape, f64)>,
}

impl Crossing {
    /// Simulates the crossing with the given TMDs (fast path; agrees with
    /// [`Crossing::simulate_dense`] to rounding). With `envelope = false` the per-node
    /// maxima are skipped (`node_max` is empty), which saves a third of the time when
    /// only midspan results are needed.
    /// The deck accelerations are skipped (`node_max_acceleration` is empty).
    pub fn simulate_with(&self, tmds: &[Tmd], envelope: bool) -> Result<Response, ModelError> {
        self.simulate_fast(tmds, envelope, true, false)
    }

    /// [`Crossing::simulate_with`] without the envelope but with the deck accelerations
    /// ([`Response::node_max_acceleration`]).
    pub fn simulate_deck(&self, tmds: &[Tmd]) -> Result<Response, ModelError> {
        self.simulate_fast(tmds, false, true, true)
    }

    /// d_max (m) only: the crossing records nothing but the midspan deflection (about 15%
    /// faster than [`Crossing::simulate_with`]; same value).
    pub fn d_max(&self, tmds: &[Tmd]) -> Result<f64, ModelError> {
        Ok(self.simulate_fast(tmds, false, false, false)?.d_max())
    }

    /// The fast crossing; `details = false` skips accelerations, contact forces and
    /// strokes (their vectors stay empty), `deck = false` the deck accelerations.
    fn simulate_fast(
        &self,
        tmds: &[Tmd],
        envelope: bool,
        details: bool,
        deck: bool,
    ) -> Result<Response, ModelError> {
        check_tmds(&self.beam, tmds)?;
        let setup = DesignSetup::new(self, tmds, envelope, details)?;
        let deck_setup = deck.then(|| setup.deck());
        let (nb, nv, nt, ny) = (setup.nb, setup.nv, setup.nt, setup.ny);
        let (dt, hb, hg) = (setup.dt, setup.hb, setup.hg);
        let my_inv = &setup.my_inv;

        let mut out = self.empty_response(nt);
        if !envelope {
            out.node_max.clear();
        }
        if !deck {
            out.node_max_acceleration.clear();
        }
        let z0 = || vec![0.0; nb];
        let y0v = || vec![0.0; ny];
        let mut w = Work {
            eta: [z0(), z0(), z0()],
            y: [y0v(), y0v(), y0v()],
            eta_t: [z0(), z0()],
            y_t: [y0v(), y0v()],
            rb: z0(),
            ry: y0v(),
            h: [[0.0; MAX_CONN]; MAX_CONN],
            z: [0.0; MAX_CONN],
            on: [true; MAX_CONN],
            force: [0.0; MAX_CONN],
            s: [0.0; MAX_CONN],
            p: vec![0.0; setup.naxles + nt],
            fsh: Vec::with_capacity(self.force_axles.len()),
        };
        self.force_shapes(0, &mut w.fsh);

        // t = 0: vehicle in static equilibrium on the profile under its tyres, at rest; a
        // unilateral tyre whose force there is negative starts off the surface.
        w.y[0][..nv].copy_from_slice(self.vehicle_start()?.as_slice());
        let at0 = setup.at(0);
        if setup.unilateral {
            setup.tyre_forces(&at0, &mut w);
            for ((on, &f), _) in w.on.iter_mut().zip(&w.force).zip(0..setup.ntyres) {
                *on = f >= 0.0;
            }
        }
        // Initial accelerations from the equation of motion (modal M_b = I).
        {
            let Work {
                eta,
                y,
                rb,
                ry,
                on,
                s,
                fsh,
                ..
            } = &mut w;
            setup.forces(
                &at0,
                (&eta[0], &eta[1]),
                (&y[0], &y[1]),
                (on, s),
                fsh,
                rb,
                ry,
            );
            eta[2].copy_from_slice(rb);
            for i in 0..ny {
                y[2][i] = (0..ny).map(|j| my_inv[i * ny + j] * ry[j]).sum();
            }
        }
        setup.settle_loads(&at0, &mut w);
        setup.record_modal(&mut out, &at0, &w);
        if let Some(d) = &deck_setup {
            setup.record_deck(&mut out, d, &w);
        }

        for step in 1..=self.steps {
            {
                let Work {
                    eta, y, eta_t, y_t, ..
                } = &mut w;
                predict(eta, eta_t, dt, hb, hg);
                predict(y, y_t, dt, hb, hg);
            }
            self.force_shapes(step, &mut w.fsh);
            let at = setup.at(step);
            setup.static_correction(&at, &mut w);
            let mut sweeps = 0;
            loop {
                setup.solve(&at, &mut w);
                if !setup.unilateral {
                    break;
                }
                setup.tyre_forces(&at, &mut w);
                let n = setup.ntyres;
                if !contact_sweep(&w.force[..n], &mut w.on[..n], sweeps >= FULL_SWEEPS) {
                    break;
                }
                sweeps += 1;
                if sweeps >= MAX_CONTACT_SWEEPS {
                    return Err(contact_unsettled(step, dt));
                }
            }
            setup.settle_loads(&at, &mut w);
            setup.record_modal(&mut out, &at, &w);
            if let Some(d) = &deck_setup {
                setup.record_deck(&mut out, d, &w);
            }
        }
        Ok(out)
    }

    /// Simulates the crossing with every output (fast path).
    pub fn simulate(&self, tmds: &[Tmd]) -> Result<Response, ModelError> {
        self.simulate_fast(tmds, true, true, true)
    }
}

/// What the deck accelerations read: `(node − 1, free vertical DOF)` of every node that
/// moves, and how many of the lowest modes they contain.
struct Deck {
    dofs: Vec<(usize, usize)>,
    modes: usize,
}

/// The vectors of every connection at one step.
struct StepVectors<'v> {
    /// Step index (the step's time is `step · Δt`).
    step: usize,
    /// ψ of every connection, in the order of [`DesignSetup::conns`] (1/√kg); zeros for
    /// a tyre off the bridge, so that no branch is needed: every product with it is 0.
    psi: [&'v [f64]; MAX_CONN],
    /// D⁻¹ψ of every connection, same order (1/√kg).
    dpsi: [&'v [f64]; MAX_CONN],
}

/// Everything fixed for one crossing with one TMD design: the y block, the connections,
/// the TMDs' modal vectors and the Δt constants. Built once per run, before the time loop.
struct DesignSetup<'c> {
    /// The crossing: bridge, vehicle, road under the axles and the design-independent
    /// tables of [`FastData`].
    crossing: &'c Crossing,
    /// Bridge modes (all of them: one per free bridge DOF).
    nb: usize,
    /// Vehicle DOFs.
    nv: usize,
    /// TMDs.
    nt: usize,
    /// Size of the y block, `nv + nt`.
    ny: usize,
    /// Tyres (the axles of the tables; moving forces are not among them).
    naxles: usize,
    /// Time step Δt (s).
    dt: f64,
    /// β·Δt² = Δt²/4 (s²).
    hb: f64,
    /// γ·Δt = Δt/2 (s).
    hg: f64,
    /// The connections: tyres in axle order, then TMDs in TMD order; at most [`MAX_CONN`].
    conns: Vec<Conn>,
    /// Stiffness of the vehicle, row-major `nv × nv` (N/m); the TMD rows of the y block
    /// are zero.
    ky: Vec<f64>,
    /// Damping of the vehicle, row-major `nv × nv` (N·s/m).
    cy: Vec<f64>,
    /// Inverse mass of the y block, row-major `ny × ny` (1/kg).
    my_inv: Vec<f64>,
    /// Inverse of `A_y = M_y + γΔt·C_y + βΔt²·K_y`, row-major `ny × ny` (1/kg).
    ay_inv: Vec<f64>,
    /// Free bridge DOF of every TMD's node.
    tmd_dof: Vec<usize>,
    /// ψ = Φᵀ e_d of every TMD, `[tmd · nb ..]` (1/√kg).
    tmd_psi: Vec<f64>,
    /// D⁻¹ψ of every TMD, same layout (1/√kg).
    tmd_dpsi: Vec<f64>,
    /// `(node − 1, free DOF)` of every node whose largest deflection is recorded; empty
    /// without the envelope.
    envelope_dofs: Vec<(usize, usize)>,
    /// Whether accelerations, contact forces and strokes are recorded.
    details: bool,
    /// Unilateral contact: the tyre connections switch on and off.
    unilateral: bool,
    /// Tyre connections: the first `ntyres` of [`DesignSetup::conns`].
    ntyres: usize,
    /// The connection of every tyre.
    axle_conn: Vec<Option<usize>>,
    /// The tyre of every tyre connection (the first `ntyres`).
    conn_axle: [usize; MAX_CONN],
    /// √σ of every connection (√(N/m)·s).
    sqrt_sigma: [f64; MAX_CONN],
    /// The run-constant part of the Woodbury matrix, `I + S (A_y⁻¹ + G_TMD–TMD) S`
    /// (lower triangle; dimensionless).
    h0: [[f64; MAX_CONN]; MAX_CONN],
}

impl<'c> DesignSetup<'c> {
    /// Builds the setup of `crossing` with `tmds` (already checked against the beam).
    fn new(
        crossing: &'c Crossing,
        tmds: &[Tmd],
        envelope: bool,
        details: bool,
    ) -> Result<Self, ModelError> {
        let fd = &crossing.fast;
        let nb = fd.nb;
        let nv = crossing.vehicle.dofs();
        let nt = tmds.len();
        let ny = nv + nt;
        let naxles = crossing.tyres();
        let dt = crossing.dt;
        let (hb, hg) = (0.25 * dt * dt, 0.5 * dt); // β·Δt², γ·Δt

        // y block: vehicle matrices plus the TMD masses.
        let mut my = DMatrix::zeros(ny, ny);
        let mut cy = DMatrix::zeros(ny, ny);
        let mut ky = DMatrix::zeros(ny, ny);
        my.view_mut((0, 0), (nv, nv))
            .copy_from(&crossing.vehicle.mass);
        cy.view_mut((0, 0), (nv, nv))
            .copy_from(&crossing.vehicle.damping);
        ky.view_mut((0, 0), (nv, nv))
            .copy_from(&crossing.vehicle.stiffness);
        for (j, t) in tmds.iter().enumerate() {
            my[(nv + j, nv + j)] = t.mass;
        }
        let ay_inv = small_inverse(&(&my + &cy * hg + &ky * hb))?;
        let my_inv = small_inverse(&my)?;
        let cy = flat(&crossing.vehicle.damping);
        let ky = flat(&crossing.vehicle.stiffness);

        let mut conns: Vec<Conn> = Vec::with_capacity(naxles + nt);
        for k in 0..naxles {
            let t = crossing.vehicle.axles[crossing.tyre_axle(k)]
                .tyre
                .expect("a tyred axle");
            conns.push(Conn {
                y: t.dof,
                k: t.k,
                c: t.c,
                sqrt_sigma: (hg * t.c + hb * t.k).sqrt(),
                axle: Some(k),
                tmd: 0,
            });
        }
        // TMD modal vectors ψ and D⁻¹ψ: fixed for the run.
        let mut tmd_psi = vec![0.0; nt * nb];
        let mut tmd_dpsi = vec![0.0; nt * nb];
        let mut tmd_dof = Vec::with_capacity(nt);
        for (j, t) in tmds.iter().enumerate() {
            let d = crossing
                .beam
                .vertical_dof(t.node)
                .expect("checked TMD node");
            tmd_dof.push(d);
            tmd_psi[j * nb..(j + 1) * nb].copy_from_slice(fd.row(d));
            for m in 0..nb {
                tmd_dpsi[j * nb + m] = fd.dinv[m] * tmd_psi[j * nb + m];
            }
            conns.push(Conn {
                y: nv + j,
                k: t.k,
                c: t.c,
                sqrt_sigma: (hg * t.c + hb * t.k).sqrt(),
                axle: None,
                tmd: j,
            });
        }
        let mut gtt = vec![0.0; nt * nt];
        for i in 0..nt {
            for j in 0..nt {
                gtt[i * nt + j] = dot(
                    &tmd_psi[i * nb..(i + 1) * nb],
                    &tmd_dpsi[j * nb..(j + 1) * nb],
                );
            }
        }
        if conns.len() > MAX_CONN {
            return Err(ModelError::param(
                "tmd",
                format!("at most {MAX_CONN} tyres + TMDs, got {}", conns.len()),
            ));
        }
        let ntyres = conns.iter().filter(|c| c.axle.is_some()).count();
        let mut axle_conn = vec![None; naxles];
        let mut conn_axle = [0; MAX_CONN];
        let mut sqrt_sigma = [0.0; MAX_CONN];
        for (a, c) in conns.iter().enumerate() {
            if let Some(i) = c.axle {
                axle_conn[i] = Some(a);
                conn_axle[a] = i;
            }
            sqrt_sigma[a] = c.sqrt_sigma;
        }
        let mut h0 = [[0.0; MAX_CONN]; MAX_CONN];
        for (a, ca) in conns.iter().enumerate() {
            for (b, cb) in conns.iter().enumerate().take(a + 1) {
                let tmd_tmd = match (ca.axle, cb.axle) {
                    (None, None) => gtt[ca.tmd * nt + cb.tmd],
                    _ => 0.0,
                };
                h0[a][b] = ca.sqrt_sigma * (ay_inv[ca.y * ny + cb.y] + tmd_tmd) * cb.sqrt_sigma;
            }
            h0[a][a] += 1.0;
        }
        let envelope_dofs: Vec<(usize, usize)> = if envelope {
            (1..=crossing.beam.nodes())
                .filter_map(|node| crossing.beam.vertical_dof(node).map(|d| (node - 1, d)))
                .collect()
        } else {
            Vec::new()
        };
        Ok(Self {
            crossing,
            nb,
            nv,
            nt,
            ny,
            naxles,
            dt,
            hb,
            hg,
            conns,
            ky,
            cy,
            my_inv,
            ay_inv,
            tmd_dof,
            tmd_psi,
            tmd_dpsi,
            envelope_dofs,
            details,
            unilateral: crossing.contact == Contact::Unilateral,
            ntyres,
            axle_conn,
            conn_axle,
            sqrt_sigma,
            h0,
        })
    }

    /// Solves one step for the accelerations at t_{n+1} from the predictors in `w` and
    /// the connections that are on (`w.on`), then corrects displacements and velocities.
    /// Repeatable: the predictors are not changed.
    #[inline]
    fn solve(&self, at: &StepVectors<'_>, w: &mut Work) {
        let fd = &self.crossing.fast;
        let (nb, nf, ny, naxles) = (self.nb, fd.nf, self.ny, self.naxles);
        let (hb, hg) = (self.hb, self.hg);
        let (conns, ay_inv) = (&self.conns, &self.ay_inv);
        let tmd_dof = &self.tmd_dof;
        let r = conns.len();
        let step = at.step;
        let Work {
            eta,
            y,
            eta_t,
            y_t,
            rb,
            ry,
            h,
            z,
            on,
            s,
            fsh,
            ..
        } = w;
        self.forces(
            at,
            (&eta_t[0], &eta_t[1]),
            (&y_t[0], &y_t[1]),
            (on, s),
            fsh,
            rb,
            ry,
        );
        // x0 = B⁻¹ rhs.
        let (ab, ay) = (&mut eta[2], &mut y[2]);
        for ((a, r), d) in ab.iter_mut().zip(rb.iter()).zip(&fd.dinv) {
            *a = r * d;
        }
        for i in 0..ny {
            ay[i] = (0..ny).map(|j| ay_inv[i * ny + j] * ry[j]).sum();
        }
        // Woodbury: (I + Σ G) z = Σ Wᵀ x0 with G_ab = ψ_aᵀ D⁻¹ ψ_b + (A_y⁻¹)_ab. In the
        // symmetric form with s = √σ, (I + S G S) y = S q and z = S y. The parts of
        // I + S G S fixed for the run (A_y⁻¹, TMD–TMD) are `h0`; the tyre rows change
        // with the step. Only the lower triangle is filled (all the solve reads).
        let sq = &self.sqrt_sigma;
        for a in 0..r {
            h[a][..=a].copy_from_slice(&self.h0[a][..=a]);
            let q = ay[conns[a].y] - dot(at.psi[a], ab);
            z[a] = sq[a] * q;
        }
        let nty = self.ntyres;
        let gaa = &fd.gaa[step * naxles * naxles..(step + 1) * naxles * naxles];
        for b in 0..nty {
            let j = self.conn_axle[b];
            for a in b..nty {
                h[a][b] += sq[a] * gaa[self.conn_axle[a] * naxles + j] * sq[b];
            }
            for (t, &d) in tmd_dof.iter().enumerate() {
                let g = if fd.gad.is_empty() {
                    dot(&self.tmd_psi[t * nb..(t + 1) * nb], at.dpsi[b])
                } else {
                    fd.gad[(step * naxles + j) * nf + d]
                };
                h[nty + t][b] += sq[nty + t] * g * sq[b];
            }
        }
        if self.unilateral {
            // A tyre off the surface is no connection: identity row and column, z = 0.
            for a in (0..nty).filter(|&a| !on[a]) {
                for row in h.iter_mut().take(r) {
                    row[a] = 0.0;
                }
                h[a] = [0.0; MAX_CONN];
                h[a][a] = 1.0;
                z[a] = 0.0;
            }
        }
        solve_spd_small(h, z, r);
        // x = x0 − B⁻¹ W z, W = (−ψ ; e_y); a tyre off the surface has z = 0.
        for a in 0..r {
            let za = z[a] * sq[a];
            axpy(za, at.dpsi[a], ab);
            axpy(-za, &ay_inv[conns[a].y * ny..(conns[a].y + 1) * ny], ay);
        }
        correct(eta, eta_t, hb, hg);
        correct(y, y_t, hb, hg);
    }

    /// The contact force of the tyre connection `c` (N, compression positive) in the state
    /// `w` at `step`: `P − k (δ − r) − c (δ̇ − ṙ)` with `δ = y_s − ψ·η` the tyre's
    /// elongation (`ψ = 0` off the bridge); the would-be force if the tyre is off the
    /// surface.
    #[inline]
    fn tyre_force(&self, a: usize, psi: &[f64], step: usize, w: &Work) -> f64 {
        let cr = self.crossing;
        let c = &self.conns[a];
        let i = c.axle.expect("a tyre connection");
        let (u, v) = (&w.eta[0], &w.eta[1]);
        let (ub, vb) = dot2(psi, u, v);
        let ub = ub + w.s[a];
        let (r, rdot) = cr.r[step][i];
        cr.vehicle.axles[cr.tyre_axle(i)].load
            - c.k * (w.y[0][c.y] - ub - r)
            - c.c * (w.y[1][c.y] - vb - rdot)
    }

    /// Fills `w.force` with the force of every tyre connection in the state `w` at `at`.
    fn tyre_forces(&self, at: &StepVectors<'_>, w: &mut Work) {
        for a in 0..self.ntyres {
            w.force[a] = self.tyre_force(a, at.psi[a], at.step, w);
        }
    }

    /// The vectors of every connection at `step` (fixed size: no allocation).
    fn at(&self, step: usize) -> StepVectors<'_> {
        let (nb, na) = (self.nb, self.naxles);
        let fd = &self.crossing.fast;
        let empty: &[f64] = &[];
        let mut psi = [empty; MAX_CONN];
        let mut dpsi = [empty; MAX_CONN];
        for (a, c) in self.conns.iter().enumerate() {
            let (p, d) = match c.axle {
                Some(i) => {
                    let o = (step * na + i) * nb;
                    (&fd.psi[o..o + nb], &fd.dpsi[o..o + nb])
                }
                None => {
                    let o = c.tmd * nb;
                    (&self.tmd_psi[o..o + nb], &self.tmd_dpsi[o..o + nb])
                }
            };
            psi[a] = p;
            dpsi[a] = d;
        }
        StepVectors { step, psi, dpsi }
    }

    /// `rb, ry = F − C v − K u` in modal/y coordinates at `(u, v)` (bridge, modal) and
    /// `(uy, vy)` (y DOFs): the bridge's own modal terms, the vehicle suspension, the
    /// connection forces `k(r − δ) + c(ṙ − δ̇)` along `w`, and the static axle loads on the
    /// bridge, and the moving forces `fsh` on the bridge; a tyre that is not `on` (off the
    /// surface) adds only `−P` (N) on its vehicle DOF.
    #[allow(clippy::too_many_arguments)]
    fn forces(
        &self,
        at: &StepVectors<'_>,
        (u, v): (&[f64], &[f64]),
        (uy, vy): (&[f64], &[f64]),
        (on, res): (&[bool; MAX_CONN], &[f64; MAX_CONN]),
        fsh: &[(Shape, f64)],
        rb: &mut [f64],
        ry: &mut [f64],
    ) {
        let cr = self.crossing;
        let step = at.step;
        let fd = &cr.fast;
        for ((((r, w2), c), ui), vi) in rb.iter_mut().zip(&fd.omega2).zip(&fd.cmodal).zip(u).zip(v)
        {
            *r = -(w2 * ui + c * vi);
        }
        // The y block's own stiffness and damping are the vehicle's (TMD rows are zero:
        // a TMD's spring–damper is a connection).
        let nv = self.nv;
        let (ky, cy) = (&self.ky, &self.cy);
        for (i, r) in ry.iter_mut().enumerate() {
            *r = if i < nv {
                let (k, c) = (&ky[i * nv..(i + 1) * nv], &cy[i * nv..(i + 1) * nv]);
                -k.iter()
                    .zip(c)
                    .zip(uy.iter().zip(vy))
                    .map(|((k, c), (u, v))| k * u + c * v)
                    .sum::<f64>()
            } else {
                0.0
            };
        }
        let loads = &cr.vehicle.axles;
        for (a, c) in self.conns.iter().enumerate() {
            let load = c.axle.map_or(0.0, |i| loads[cr.tyre_axle(i)].load);
            if !on[a] {
                // Off the surface: the weight its static force balanced is unbalanced.
                ry[c.y] -= load;
                continue;
            }
            let psi = at.psi[a];
            let (pu, pv) = dot2(psi, u, v);
            let (d, dd) = (uy[c.y] - pu, vy[c.y] - pv);
            // The static correction s raises the bridge under the connection like the
            // road raises it under a tyre.
            let (r, rdot) = c.axle.map_or((0.0, 0.0), |i| cr.r[step][i]);
            let f = c.k * (r + res[a] - d) + c.c * (rdot - dd);
            ry[c.y] += f;
            // Connection force plus, for a tyre, the static axle load.
            axpy(-(f + load), psi, rb);
        }
        // Moving forces on the bridge: −P Φᵀ g.
        for (g, load) in fsh {
            for &(d, val) in g {
                if val != 0.0 {
                    axpy(-load * val, fd.row(d), rb);
                }
            }
        }
    }

    /// The deck-acceleration recording: every node's free vertical DOF and the modes
    /// below the crossing's acceleration cut-off.
    fn deck(&self) -> Deck {
        let cr = self.crossing;
        let modes = cr
            .acceleration_modes(cr.fast.omega2.iter().map(|w2| w2.sqrt()))
            .min(self.nb);
        let dofs = (1..=cr.beam.nodes())
            .filter_map(|node| cr.beam.vertical_dof(node).map(|d| (node - 1, d)))
            .collect();
        Deck { dofs, modes }
    }

    /// Raises every node's largest |acceleration| to the state `w` (modes below the
    /// cut-off only).
    fn record_deck(&self, out: &mut Response, deck: &Deck, w: &Work) {
        let fd = &self.crossing.fast;
        let a = &w.eta[2][..deck.modes];
        for &(node, d) in &deck.dofs {
            let v = dot(&fd.row(d)[..deck.modes], a).abs();
            if v > out.node_max_acceleration[node] {
                out.node_max_acceleration[node] = v;
            }
        }
    }

    /// Appends the state `w` at `at.step` to `out`.
    fn record_modal(&self, out: &mut Response, at: &StepVectors<'_>, w: &Work) {
        let cr = self.crossing;
        let step = at.step;
        let fd = &cr.fast;
        let nb = fd.nb;
        let (u, a) = (&w.eta[0], &w.eta[2]);
        out.time.push(step as f64 * cr.dt);
        let res = fd.residual.as_ref();
        let mid_res = res.map_or(0.0, |r| self.residual_mid(r, step, (&w.p, &w.fsh)));
        out.midspan.push(-(dot(&fd.psi_mid, u) + mid_res));
        for &(node, d) in &self.envelope_dofs {
            let down = -(dot(fd.row(d), u)
                + res.map_or(0.0, |r| self.residual_dof(r, step, d, (&w.p, &w.fsh))));
            if down > out.node_max[node] {
                out.node_max[node] = down;
            }
        }
        if !self.details {
            return;
        }
        out.midspan_acceleration.push(-dot(&fd.psi_mid, a));
        // Tyre connections in axle order; with unilateral contact `w.force` already holds
        // the forces of the settled state.
        let mut tyres = 0..self.ntyres;
        for (i, axle) in cr.vehicle.axles.iter().enumerate() {
            let force = match axle.tyre {
                None => axle.load,
                Some(_) => {
                    let a = tyres.next().expect("one connection per tyre");
                    match (w.on[a], self.unilateral || res.is_some()) {
                        (false, _) => 0.0,
                        (true, true) => w.force[a],
                        (true, false) => self.tyre_force(a, at.psi[a], step, w),
                    }
                }
            };
            out.contact[i].push(force);
        }
        let nv = cr.vehicle.dofs();
        for (j, &d) in self.tmd_dof.iter().enumerate() {
            let node = dot(&self.tmd_psi[j * nb..(j + 1) * nb], u)
                + res.map_or(0.0, |r| self.residual_dof(r, step, d, (&w.p, &w.fsh)));
            out.stroke[j].push(w.y[0][nv + j] - node);
        }
    }

    /// Reduced basis: the static correction of every connection for this step, `w.s`, from
    /// the loads of the last settled step `w.p` and the flexibility at this step's
    /// positions. The loads lag one step: the correction is a fraction k·R ≤ 1e-3 of a
    /// connection's force on the paper case, so the lag changes the response by far less
    /// than the truncation itself (see the error study in docs/VALIDATION.md).
    fn static_correction(&self, at: &StepVectors<'_>, w: &mut Work) {
        let Some(res) = &self.crossing.fast.residual else {
            return;
        };
        for (a, c) in self.conns.iter().enumerate() {
            w.s[a] = match c.axle {
                Some(i) => self.residual_axle(res, at.step, i, (&w.p, &w.fsh)),
                None => self.residual_dof(res, at.step, self.tmd_dof[c.tmd], (&w.p, &w.fsh)),
            };
        }
    }

    /// Reduced basis: the loads on the bridge (N, upward) of the settled state in `w`
    /// into `w.p` (every axle, then every TMD), and the force of every tyre connection
    /// into `w.force`.
    fn settle_loads(&self, at: &StepVectors<'_>, w: &mut Work) {
        if self.crossing.fast.residual.is_none() {
            return;
        }
        let cr = self.crossing;
        let step = at.step;
        let na = self.naxles;
        for i in 0..na {
            w.p[i] = match self.axle_conn[i] {
                Some(a) if w.on[a] => {
                    w.force[a] = self.tyre_force(a, at.psi[a], step, w);
                    -w.force[a]
                }
                _ => 0.0,
            };
        }
        let nv = cr.vehicle.dofs();
        let nb = self.nb;
        for t in 0..self.nt {
            let c = &self.conns[self.ntyres + t];
            let psi = &self.tmd_psi[t * nb..(t + 1) * nb];
            let (ub, vb) = dot2(psi, &w.eta[0], &w.eta[1]);
            let ub = ub + w.s[self.ntyres + t];
            // Force of the spring–damper on the TMD mass (up); the bridge gets its opposite.
            let f = c.k * (ub - w.y[0][nv + t]) + c.c * (vb - w.y[1][nv + t]);
            w.p[na + t] = -f;
        }
    }

    /// Static correction (m, upward) under tyre `i` at `step` from the loads `p` (tyres,
    /// then TMDs) and the moving forces `fsh`.
    fn residual_axle(&self, res: &Residual, step: usize, i: usize, (p, fsh): Loads<'_>) -> f64 {
        let na = self.naxles;
        let raa = &res.raa[(step * na + i) * na..(step * na + i + 1) * na];
        let Some(g) = self.crossing.shape(step, i) else {
            return 0.0;
        };
        dot(raa, &p[..na])
            + self
                .tmd_dof
                .iter()
                .zip(&p[na..])
                .map(|(&d, pt)| res.at(g, d) * pt)
                .sum::<f64>()
            - fsh
                .iter()
                .map(|(gf, load)| load * g.iter().map(|&(d, v)| v * res.at(gf, d)).sum::<f64>())
                .sum::<f64>()
    }

    /// Static correction (m, upward) at free DOF `d` at `step` from the loads `p` and the
    /// moving forces `fsh`.
    fn residual_dof(&self, res: &Residual, step: usize, d: usize, (p, fsh): Loads<'_>) -> f64 {
        let (na, nf) = (self.naxles, self.crossing.fast.nf);
        let axles: f64 = (0..na)
            .filter_map(|j| self.crossing.shape(step, j).map(|g| res.at(g, d) * p[j]))
            .sum();
        let row = &res.full[d * nf..(d + 1) * nf];
        axles
            + self
                .tmd_dof
                .iter()
                .zip(&p[na..])
                .map(|(&dt, pt)| row[dt] * pt)
                .sum::<f64>()
            - fsh.iter().map(|(g, load)| load * res.at(g, d)).sum::<f64>()
    }

    /// Static correction (m, upward) at midspan at `step` from the loads `p` and the
    /// moving forces `fsh`.
    fn residual_mid(&self, res: &Residual, step: usize, (p, fsh): Loads<'_>) -> f64 {
        let na = self.naxles;
        dot(&res.mid_axle[step * na..(step + 1) * na], &p[..na])
            + self
                .tmd_dof
                .iter()
                .zip(&p[na..])
                .map(|(&d, pt)| res.mid[d] * pt)
                .sum::<f64>()
            - fsh
                .iter()
                .map(|(g, load)| load * g.iter().map(|&(d, v)| v * res.mid[d]).sum::<f64>())
                .sum::<f64>()
    }
}

/// The loads of a static correction: tyres then TMDs (N, upward), and the moving forces
/// on the bridge (shape, load (N, downward)).
type Loads<'a> = (&'a [f64], &'a [(Shape, f64)]);
