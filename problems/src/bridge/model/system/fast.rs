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
use crate::error::ConfigError;

/// Most connections (tyres + TMDs) the fixed-size Woodbury system holds.
const MAX_CONN: usize = 16;

/// Design-independent data, built once per crossing.
#[derive(Debug, Clone)]
pub(crate) struct FastData {
    nb: usize,
    /// ω² of every bridge mode.
    omega2: Vec<f64>,
    /// 1 / (1 + (Δt/2·β + Δt²/4)·ω²): the inverse modal bridge block.
    dinv: Vec<f64>,
    /// Φ row-major: `phi[k·nb + j]` = mode j at free DOF k.
    phi: Vec<f64>,
    /// ψ under every axle at every step, `[(step · axles + axle) · nb ..]`, zeros off the bridge.
    psi: Vec<f64>,
    /// `D⁻¹ ψ`, same layout.
    dpsi: Vec<f64>,
    /// ψ at midspan.
    psi_mid: Vec<f64>,
    /// `ψ_iᵀ D⁻¹ ψ_j` of every pair of axles at every step, `[(step · axles + i) · axles + j]`.
    gaa: Vec<f64>,
    /// `Φ D⁻¹ ψ` under every axle at every step: entry d is the Woodbury coupling of the
    /// tyre with a TMD at free DOF d, `[(step · axles + axle) · nb + d]`.
    gad: Vec<f64>,
}

impl FastData {
    pub(crate) fn new(
        omega: &DVector<f64>,
        phi: &DMatrix<f64>,
        beta: f64,
        dt: f64,
        shapes: &[Option<Shape>],
        mid: &Shape,
        axles: usize,
    ) -> Self {
        let nb = omega.len();
        let omega2: Vec<f64> = omega.iter().map(|w| w * w).collect();
        let dinv: Vec<f64> = omega2
            .iter()
            .map(|w2| 1.0 / (1.0 + (0.5 * dt * beta + 0.25 * dt * dt) * w2))
            .collect();
        let phi: Vec<f64> = (0..nb * nb).map(|k| phi[(k / nb, k % nb)]).collect();
        let mut fd = Self {
            nb,
            omega2,
            dinv,
            phi,
            psi: vec![0.0; shapes.len() * nb],
            dpsi: vec![0.0; shapes.len() * nb],
            psi_mid: vec![0.0; nb],
            gaa: vec![0.0; shapes.len() * axles],
            gad: vec![0.0; shapes.len() * nb],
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
        for (i, sh) in shapes.iter().enumerate() {
            if sh.is_some() {
                let dpsi = &fd.dpsi[i * nb..(i + 1) * nb];
                for d in 0..nb {
                    fd.gad[i * nb + d] = dot(&fd.phi[d * nb..(d + 1) * nb], dpsi);
                }
            }
        }
        for (step, g) in fd.gaa.chunks_exact_mut(axles * axles).enumerate() {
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
        fd
    }

    /// `out = Φᵀ g` for a sparse bridge vector g.
    fn project(&self, g: &Shape, out: &mut [f64]) {
        out.fill(0.0);
        for &(d, val) in g {
            if val != 0.0 {
                axpy(val, self.row(d), out);
            }
        }
    }

    /// Row `d` of Φ: the modal vector of a unit load at free DOF d.
    fn row(&self, d: usize) -> &[f64] {
        &self.phi[d * self.nb..(d + 1) * self.nb]
    }
}

/// Dot product with four independent accumulators: a plain left-to-right sum is one long
/// chain of dependent additions, four times slower and not vectorisable.
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    (acc[0] + acc[2]) + (acc[1] + acc[3]) + tail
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
fn small_inverse(a: &DMatrix<f64>) -> Result<Vec<f64>, ConfigError> {
    let n = a.nrows();
    if n == 0 {
        return Ok(Vec::new());
    }
    let inv = a
        .clone()
        .cholesky()
        .ok_or_else(|| {
            ConfigError::param("vehicle", "vehicle/TMD mass block is not positive definite")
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
/// needed and the factorisation cannot break down).
fn solve_spd_small(h: &mut [[f64; MAX_CONN]; MAX_CONN], b: &mut [f64; MAX_CONN], r: usize) {
    for j in 0..r {
        let d = (h[j][j] - h[j][..j].iter().map(|x| x * x).sum::<f64>()).sqrt();
        h[j][j] = d;
        for i in j + 1..r {
            let s = h[i][j]
                - h[i][..j]
                    .iter()
                    .zip(&h[j][..j])
                    .map(|(a, c)| a * c)
                    .sum::<f64>();
            h[i][j] = s / d;
        }
    }
    for i in 0..r {
        let s = b[i]
            - h[i][..i]
                .iter()
                .zip(&b[..i])
                .map(|(a, c)| a * c)
                .sum::<f64>();
        b[i] = s / h[i][i];
    }
    for i in (0..r).rev() {
        let s = b[i] - (i + 1..r).map(|k| h[k][i] * b[k]).sum::<f64>();
        b[i] = s / h[i][i];
    }
}

/// ψ and D⁻¹ψ of a connection at one step; `None` for a tyre off the bridge.
type Vectors<'v> = Option<(&'v [f64], &'v [f64])>;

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
}

impl Crossing {
    /// Simulates the crossing with the given TMDs (fast path; agrees with
    /// [`Crossing::simulate_dense`] to rounding). With `envelope = false` the per-node
    /// maxima are skipped (`node_max` is empty), which saves a third of the time when
    /// only midspan results are needed.
    pub fn simulate_with(&self, tmds: &[Tmd], envelope: bool) -> Result<Response, ConfigError> {
        self.simulate_fast(tmds, envelope, true)
    }

    /// d_max (m) only: the crossing records nothing but the midspan deflection (about 15%
    /// faster than [`Crossing::simulate_with`]; same value).
    pub fn d_max(&self, tmds: &[Tmd]) -> Result<f64, ConfigError> {
        Ok(self.simulate_fast(tmds, false, false)?.d_max())
    }

    /// The fast crossing; `details = false` skips accelerations, contact forces and
    /// strokes (their vectors stay empty).
    fn simulate_fast(
        &self,
        tmds: &[Tmd],
        envelope: bool,
        details: bool,
    ) -> Result<Response, ConfigError> {
        check_tmds(&self.beam, tmds)?;
        let setup = DesignSetup::new(self, tmds, envelope, details)?;
        let (nb, nv, nt, ny) = (setup.nb, setup.nv, setup.nt, setup.ny);
        let (dt, hb, hg) = (setup.dt, setup.hb, setup.hg);
        let my_inv = &setup.my_inv;

        let mut out = self.empty_response(nt);
        if !envelope {
            out.node_max.clear();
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
        };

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
                eta, y, rb, ry, on, ..
            } = &mut w;
            setup.forces(&at0, (&eta[0], &eta[1]), (&y[0], &y[1]), on, rb, ry);
            eta[2].copy_from_slice(rb);
            for i in 0..ny {
                y[2][i] = (0..ny).map(|j| my_inv[i * ny + j] * ry[j]).sum();
            }
        }
        setup.record_modal(&mut out, &at0, &w);

        for step in 1..=self.steps {
            {
                let Work {
                    eta, y, eta_t, y_t, ..
                } = &mut w;
                predict(eta, eta_t, dt, hb, hg);
                predict(y, y_t, dt, hb, hg);
            }
            let at = setup.at(step);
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
            setup.record_modal(&mut out, &at, &w);
        }
        Ok(out)
    }

    /// Simulates the crossing with every output (fast path).
    pub fn simulate(&self, tmds: &[Tmd]) -> Result<Response, ConfigError> {
        self.simulate_with(tmds, true)
    }
}

/// The vectors of every connection at one step.
struct StepVectors<'v> {
    /// Step index (the step's time is `step · Δt`).
    step: usize,
    /// ψ and D⁻¹ψ of every connection, in the order of [`DesignSetup::conns`] (1/√kg).
    vecs: [Vectors<'v>; MAX_CONN],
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
    /// Axles, tyred or not.
    naxles: usize,
    /// Time step Δt (s).
    dt: f64,
    /// β·Δt² = Δt²/4 (s²).
    hb: f64,
    /// γ·Δt = Δt/2 (s).
    hg: f64,
    /// The connections: tyres in axle order, then TMDs in TMD order; at most [`MAX_CONN`].
    conns: Vec<Conn>,
    /// Stiffness of the y block, row-major `ny × ny` (N/m).
    ky: Vec<f64>,
    /// Damping of the y block, row-major `ny × ny` (N·s/m).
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
    /// `ψ_iᵀ D⁻¹ ψ_j` of every pair of TMDs, `[i · nt + j]` (1/kg).
    gtt: Vec<f64>,
    /// `(node − 1, free DOF)` of every node whose largest deflection is recorded; empty
    /// without the envelope.
    envelope_dofs: Vec<(usize, usize)>,
    /// Whether accelerations, contact forces and strokes are recorded.
    details: bool,
    /// Unilateral contact: the tyre connections switch on and off.
    unilateral: bool,
    /// Tyre connections: the first `ntyres` of [`DesignSetup::conns`].
    ntyres: usize,
}

impl<'c> DesignSetup<'c> {
    /// Builds the setup of `crossing` with `tmds` (already checked against the beam).
    fn new(
        crossing: &'c Crossing,
        tmds: &[Tmd],
        envelope: bool,
        details: bool,
    ) -> Result<Self, ConfigError> {
        let fd = &crossing.fast;
        let nb = fd.nb;
        let nv = crossing.vehicle.dofs();
        let nt = tmds.len();
        let ny = nv + nt;
        let naxles = crossing.vehicle.axles.len();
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
        let (cy, ky) = (flat(&cy), flat(&ky));

        let mut conns: Vec<Conn> = Vec::with_capacity(naxles + nt);
        for (i, axle) in crossing.vehicle.axles.iter().enumerate() {
            if let Some(t) = axle.tyre {
                conns.push(Conn {
                    y: t.dof,
                    k: t.k,
                    c: t.c,
                    sqrt_sigma: (hg * t.c + hb * t.k).sqrt(),
                    axle: Some(i),
                    tmd: 0,
                });
            }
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
            return Err(ConfigError::param(
                "tmd",
                format!("at most {MAX_CONN} tyres + TMDs, got {}", conns.len()),
            ));
        }
        let ntyres = conns.iter().filter(|c| c.axle.is_some()).count();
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
            gtt,
            envelope_dofs,
            details,
            unilateral: crossing.contact == Contact::Unilateral,
            ntyres,
        })
    }

    /// Solves one step for the accelerations at t_{n+1} from the predictors in `w` and
    /// the connections that are on (`w.on`), then corrects displacements and velocities.
    /// Repeatable: the predictors are not changed.
    #[inline]
    fn solve(&self, at: &StepVectors<'_>, w: &mut Work) {
        let fd = &self.crossing.fast;
        let (nb, nt, ny, naxles) = (self.nb, self.nt, self.ny, self.naxles);
        let (hb, hg) = (self.hb, self.hg);
        let (conns, ay_inv) = (&self.conns, &self.ay_inv);
        let (tmd_dof, gtt) = (&self.tmd_dof, &self.gtt);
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
            ..
        } = w;
        self.forces(at, (&eta_t[0], &eta_t[1]), (&y_t[0], &y_t[1]), on, rb, ry);
        // x0 = B⁻¹ rhs.
        let (ab, ay) = (&mut eta[2], &mut y[2]);
        for ((a, r), d) in ab.iter_mut().zip(rb.iter()).zip(&fd.dinv) {
            *a = r * d;
        }
        for i in 0..ny {
            ay[i] = (0..ny).map(|j| ay_inv[i * ny + j] * ry[j]).sum();
        }
        // Woodbury: (I + Σ G) z = Σ Wᵀ x0 with G_ab = ψ_aᵀ D⁻¹ ψ_b + (A_y⁻¹)_ab.
        let gaa = &fd.gaa[step * naxles * naxles..(step + 1) * naxles * naxles];
        for (ia, ca) in conns.iter().enumerate() {
            let va = at.vecs[ia];
            let mut q = ay[ca.y];
            if let Some((psi, _)) = va {
                q -= dot(psi, ab);
            }
            // Symmetric form: with s = √σ, (I + S G S) y = S q and z = S y.
            z[ia] = ca.sqrt_sigma * q;
            for (ib, cb) in conns.iter().enumerate().skip(ia) {
                // Bridge part ψ_aᵀ D⁻¹ ψ_b (symmetric), all from tables: tyre–tyre
                // and tyre–TMD per step, TMD–TMD per run.
                let tyre_tmd =
                    |axle: usize, tmd: usize| fd.gad[(step * naxles + axle) * nb + tmd_dof[tmd]];
                let bridge = match (va, at.vecs[ib], ca.axle, cb.axle) {
                    (Some(_), Some(_), Some(i), Some(j)) => gaa[i * naxles + j],
                    (Some(_), Some(_), None, None) => gtt[ca.tmd * nt + cb.tmd],
                    (Some(_), Some(_), Some(i), None) => tyre_tmd(i, cb.tmd),
                    (Some(_), Some(_), None, Some(j)) => tyre_tmd(j, ca.tmd),
                    _ => 0.0,
                };
                let g = ca.sqrt_sigma * (ay_inv[ca.y * ny + cb.y] + bridge) * cb.sqrt_sigma;
                h[ia][ib] = g;
                h[ib][ia] = g;
            }
            h[ia][ia] += 1.0;
        }
        if self.unilateral {
            // A tyre off the surface is no connection: identity row and column, z = 0.
            for a in (0..self.ntyres).filter(|&a| !on[a]) {
                for row in h.iter_mut().take(r) {
                    row[a] = 0.0;
                }
                h[a] = [0.0; MAX_CONN];
                h[a][a] = 1.0;
                z[a] = 0.0;
            }
        }
        solve_spd_small(h, z, r);
        for (za, c) in z.iter_mut().zip(conns) {
            *za *= c.sqrt_sigma;
        }
        // x = x0 − B⁻¹ W z, W = (−ψ ; e_y).
        for (((ca, &za), va), &on) in conns.iter().zip(z.iter()).zip(&at.vecs).zip(on.iter()) {
            if !on {
                continue;
            }
            if let Some((_, dpsi)) = va {
                axpy(za, dpsi, ab);
            }
            for (k, ak) in ay.iter_mut().enumerate() {
                *ak -= za * ay_inv[k * ny + ca.y];
            }
        }
        correct(eta, eta_t, hb, hg);
        correct(y, y_t, hb, hg);
    }

    /// The contact force of the tyre connection `c` (N, compression positive) in the state
    /// `w` at `step`: `P − k (δ − r) − c (δ̇ − ṙ)` with `δ = y_s − ψ·η` the tyre's
    /// elongation (`ψ = 0` off the bridge); the would-be force if the tyre is off the
    /// surface.
    #[inline]
    fn tyre_force(&self, c: &Conn, vc: Vectors<'_>, step: usize, w: &Work) -> f64 {
        let cr = self.crossing;
        let i = c.axle.expect("a tyre connection");
        let (u, v) = (&w.eta[0], &w.eta[1]);
        let ub = vc.map_or(0.0, |(psi, _)| dot(psi, u));
        let vb = vc.map_or(0.0, |(psi, _)| dot(psi, v));
        let (r, rdot) = cr.r[step][i];
        cr.vehicle.axles[i].load - c.k * (w.y[0][c.y] - ub - r) - c.c * (w.y[1][c.y] - vb - rdot)
    }

    /// Fills `w.force` with the force of every tyre connection in the state `w` at `at`.
    fn tyre_forces(&self, at: &StepVectors<'_>, w: &mut Work) {
        for a in 0..self.ntyres {
            w.force[a] = self.tyre_force(&self.conns[a], at.vecs[a], at.step, w);
        }
    }

    /// ψ and D⁻¹ψ of a connection at a step; `None` for a tyre off the bridge.
    fn vectors(&self, c: &Conn, step: usize) -> Vectors<'_> {
        let nb = self.nb;
        match c.axle {
            Some(i) => {
                self.crossing.shape(step, i)?;
                let fd = &self.crossing.fast;
                let o = (step * self.naxles + i) * nb;
                Some((&fd.psi[o..o + nb], &fd.dpsi[o..o + nb]))
            }
            None => Some((
                &self.tmd_psi[c.tmd * nb..(c.tmd + 1) * nb],
                &self.tmd_dpsi[c.tmd * nb..(c.tmd + 1) * nb],
            )),
        }
    }

    /// The vectors of every connection at `step` (fixed size: no allocation).
    fn at(&self, step: usize) -> StepVectors<'_> {
        let mut vecs = [None; MAX_CONN];
        for (o, c) in vecs.iter_mut().zip(&self.conns) {
            *o = self.vectors(c, step);
        }
        StepVectors { step, vecs }
    }

    /// `rb, ry = F − C v − K u` in modal/y coordinates at `(u, v)` (bridge, modal) and
    /// `(uy, vy)` (y DOFs): the bridge's own modal terms, the vehicle suspension, the
    /// connection forces `k(r − δ) + c(ṙ − δ̇)` along `w`, and the static axle loads on the
    /// bridge; a tyre that is not `on` (off the surface) adds only `−P` (N) on its vehicle
    /// DOF.
    fn forces(
        &self,
        at: &StepVectors<'_>,
        (u, v): (&[f64], &[f64]),
        (uy, vy): (&[f64], &[f64]),
        on: &[bool; MAX_CONN],
        rb: &mut [f64],
        ry: &mut [f64],
    ) {
        let cr = self.crossing;
        let step = at.step;
        let beta = cr.beta;
        for (((r, w2), ui), vi) in rb.iter_mut().zip(&cr.fast.omega2).zip(u).zip(v) {
            *r = -w2 * (ui + beta * vi);
        }
        let (ky, cy) = (&self.ky, &self.cy);
        let ny = ry.len();
        for i in 0..ny {
            let mut s = 0.0;
            for j in 0..ny {
                s += ky[i * ny + j] * uy[j] + cy[i * ny + j] * vy[j];
            }
            ry[i] = -s;
        }
        let nb = rb.len();
        let naxles = cr.vehicle.axles.len();
        for ((c, vc), &on) in self.conns.iter().zip(&at.vecs).zip(on) {
            if !on {
                // Off the surface: the weight its static force balanced is unbalanced.
                let load = c.axle.map_or(0.0, |i| cr.vehicle.axles[i].load);
                ry[c.y] -= load;
                continue;
            }
            let (mut d, mut dd) = (uy[c.y], vy[c.y]);
            if let Some((psi, _)) = vc {
                d -= dot(psi, u);
                dd -= dot(psi, v);
            }
            let (r, rdot) = c.axle.map_or((0.0, 0.0), |i| cr.r[step][i]);
            let f = c.k * (r - d) + c.c * (rdot - dd);
            ry[c.y] += f;
            if let Some((psi, _)) = vc {
                // Tyre force plus, for a tyre, the static axle load.
                let load = c.axle.map_or(0.0, |i| cr.vehicle.axles[i].load);
                axpy(-(f + load), psi, rb);
            }
        }
        // Static loads of axles without a tyre (moving forces).
        for (i, axle) in cr.vehicle.axles.iter().enumerate() {
            if axle.tyre.is_none() && cr.shape(step, i).is_some() {
                let o = (step * naxles + i) * nb;
                axpy(-axle.load, &cr.fast.psi[o..o + nb], rb);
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
        out.midspan.push(-dot(&fd.psi_mid, u));
        for &(node, d) in &self.envelope_dofs {
            let down = -dot(fd.row(d), u);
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
                    match (w.on[a], self.unilateral) {
                        (false, _) => 0.0,
                        (true, true) => w.force[a],
                        (true, false) => self.tyre_force(&self.conns[a], at.vecs[a], step, w),
                    }
                }
            };
            out.contact[i].push(force);
        }
        let nv = cr.vehicle.dofs();
        for (j, _) in self.tmd_dof.iter().enumerate() {
            out.stroke[j].push(w.y[0][nv + j] - dot(&self.tmd_psi[j * nb..(j + 1) * nb], u));
        }
    }
}
