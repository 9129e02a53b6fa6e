//! The shear building with TMDs: matrices, modes and the responses it reports.
//!
//! Degrees of freedom: the floor displacements relative to the ground (floor 1, the
//! lowest, first), then one per TMD (its displacement relative to the ground), in list
//! order. Storey `i` (1-based) is a spring `kᵢ` between floor `i − 1` (the ground for
//! `i = 1`) and floor `i`. TMD `j` on floor `f` is a mass `m_d` joined to the floor by a
//! spring `k_d` and a dashpot `c_d`. The equation of motion under a ground acceleration
//! `a_g(t)` is `M ẍ + C ẋ + K x = −M 1 a_g`.
//!
//! The structural damping is defined on the bare building (without TMDs) and the TMDs'
//! dashpots are added to it:
//! - `modal`: `C_s = M_s Φ diag(2ζωᵢ) Φᵀ M_s` with `Φ` the mass-normalised modes of the
//!   bare building: the same ζ in every mode;
//! - `rayleigh`: `C_s = a₀ M_s + a₁ K_s` with ζ at two chosen modes.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use crate::validate::positive;
use crate::ModelError;

/// Structural damping of the bare building.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Damping {
    /// The same damping ratio ζ in every mode.
    Modal {
        /// Damping ratio ζ.
        zeta: f64,
    },
    /// Rayleigh damping with ratio ζ at modes `modes[0]` and `modes[1]` (1-based).
    Rayleigh {
        /// Damping ratio ζ at both modes.
        zeta: f64,
        /// The two modes (1-based, distinct).
        modes: [usize; 2],
    },
}

impl Damping {
    /// The damping ratio it prescribes.
    pub fn zeta(&self) -> f64 {
        match *self {
            Damping::Modal { zeta } | Damping::Rayleigh { zeta, .. } => zeta,
        }
    }
}

/// A TMD of a building sits on floor `at` (1 = lowest).
pub use crate::tmd::Tmd;

/// Natural circular frequencies (rad/s, ascending) and mass-normalised mode shapes
/// (columns, `Φᵀ M Φ = I`).
#[derive(Debug, Clone)]
pub struct Modes {
    /// Circular frequencies (rad/s), ascending.
    pub omega: Vec<f64>,
    /// Mode shapes as columns, mass-normalised.
    pub shapes: DMatrix<f64>,
}

/// Modes of `K φ = ω² M φ` with a diagonal `M` (masses, kg), via the symmetric problem
/// `M^{-1/2} K M^{-1/2}`.
pub fn modes(masses: &[f64], k: &DMatrix<f64>) -> Modes {
    let n = masses.len();
    let s: Vec<f64> = masses.iter().map(|m| 1.0 / m.sqrt()).collect();
    let a = DMatrix::from_fn(n, n, |i, j| s[i] * k[(i, j)] * s[j]);
    let eig = SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let omega = order
        .iter()
        .map(|&i| eig.eigenvalues[i].max(0.0).sqrt())
        .collect();
    let shapes = DMatrix::from_fn(n, n, |r, c| s[r] * eig.eigenvectors[(r, order[c])]);
    Modes { omega, shapes }
}

/// A checked shear building: floor masses (kg), storey stiffnesses (N/m), optional storey
/// heights (m) and its structural damping.
#[derive(Debug, Clone)]
pub struct Building {
    masses: Vec<f64>,
    stiffnesses: Vec<f64>,
    heights: Option<Vec<f64>>,
    damping: Damping,
    k_s: DMatrix<f64>,
    c_s: DMatrix<f64>,
    modes: Modes,
}

impl Building {
    /// A building of `masses` (kg, floor 1 to the roof), storey `stiffnesses` (N/m) and
    /// optional storey `heights` (m), damped by `damping`. Fails (naming the field) unless
    /// the masses and stiffnesses are positive and of the same length ≥ 1, the heights of
    /// that length too, ζ in [0, 1) and the Rayleigh modes two different floors' modes.
    pub fn new(
        masses: Vec<f64>,
        stiffnesses: Vec<f64>,
        heights: Option<Vec<f64>>,
        damping: Damping,
    ) -> Result<Self, ModelError> {
        let n = masses.len();
        if n == 0 {
            return Err(ModelError::param(
                "masses",
                "needs at least one floor (kg, floor 1 to the roof)",
            ));
        }
        if stiffnesses.len() != n {
            return Err(ModelError::param(
                "stiffnesses",
                format!(
                    "has {} storeys but building.masses has {n} floors; give one stiffness per storey (N/m)",
                    stiffnesses.len()
                ),
            ));
        }
        for (i, &m) in masses.iter().enumerate() {
            positive(&format!("masses[{i}]"), m, "kg")?;
        }
        for (i, &k) in stiffnesses.iter().enumerate() {
            positive(&format!("stiffnesses[{i}]"), k, "N/m")?;
        }
        if let Some(h) = &heights {
            if h.len() != n {
                return Err(ModelError::param(
                    "heights",
                    format!("has {} storeys but the building has {n}", h.len()),
                ));
            }
            for (i, &v) in h.iter().enumerate() {
                positive(&format!("heights[{i}]"), v, "m")?;
            }
        }
        let (Damping::Modal { zeta: z } | Damping::Rayleigh { zeta: z, .. }) = damping;
        if !z.is_finite() || !(0.0..1.0).contains(&z) {
            return Err(ModelError::param(
                "damping_ratio",
                format!("must be in [0, 1), got {z}"),
            ));
        }
        if let Damping::Rayleigh { modes: [i, j], .. } = damping {
            if i == j || i == 0 || j == 0 || i > n || j > n {
                return Err(ModelError::param(
                    "rayleigh_modes",
                    format!("must be two different modes in 1..={n}, got [{i}, {j}]"),
                ));
            }
        }
        let n = masses.len();
        let k_s = storey_stiffness(&stiffnesses, n);
        let modes = modes(&masses, &k_s);
        let m_s = DMatrix::from_diagonal(&DVector::from_vec(masses.clone()));
        let c_s = match damping {
            Damping::Modal { zeta } => {
                let d = DMatrix::from_diagonal(&DVector::from_iterator(
                    n,
                    modes.omega.iter().map(|w| 2.0 * zeta * w),
                ));
                let mp = &m_s * &modes.shapes;
                &mp * d * mp.transpose()
            }
            Damping::Rayleigh {
                zeta,
                modes: [i, j],
            } => {
                let (wi, wj) = (modes.omega[i - 1], modes.omega[j - 1]);
                let a0 = 2.0 * zeta * wi * wj / (wi + wj);
                let a1 = 2.0 * zeta / (wi + wj);
                &m_s * a0 + &k_s * a1
            }
        };
        Ok(Self {
            masses,
            stiffnesses,
            heights,
            damping,
            k_s,
            c_s,
            modes,
        })
    }

    /// Number of floors.
    pub fn floors(&self) -> usize {
        self.masses.len()
    }

    /// Floor masses (kg), floor 1 first.
    pub fn masses(&self) -> &[f64] {
        &self.masses
    }

    /// Storey stiffnesses (N/m), storey 1 first.
    pub fn stiffnesses(&self) -> &[f64] {
        &self.stiffnesses
    }

    /// Storey heights (m), if given.
    pub fn heights(&self) -> Option<&[f64]> {
        self.heights.as_deref()
    }

    /// Its structural damping.
    pub fn damping(&self) -> Damping {
        self.damping
    }

    /// Total floor mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.masses.iter().sum()
    }

    /// Modes of the bare building.
    pub fn modes(&self) -> &Modes {
        &self.modes
    }

    /// Natural frequencies of the bare building (Hz), ascending.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        hz(&self.modes.omega)
    }

    /// The building with `tmds` attached.
    ///
    /// # Panics
    /// If a TMD is not on a floor `1..=floors` or its mass is not positive: callers check
    /// both ([`check_floor`] and the mass; the problems crate's `TmdConfig::check`)
    /// before they get here.
    pub fn with_tmds(&self, tmds: &[Tmd]) -> System {
        for t in tmds {
            assert!(
                (1..=self.floors()).contains(&t.at) && t.mass > 0.0,
                "TMD on floor {} of mass {} kg: floors are 1..={}, masses positive",
                t.at,
                t.mass,
                self.floors()
            );
        }
        System {
            m_s: self.masses.clone(),
            k_s: self.k_s.clone(),
            c_s: self.c_s.clone(),
            tmds: tmds.to_vec(),
        }
    }
}

/// Stiffness matrix of a chain of storeys fixed at the ground.
fn storey_stiffness(k: &[f64], n: usize) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(n, n);
    for (i, &ki) in k.iter().enumerate() {
        m[(i, i)] += ki;
        if i > 0 {
            m[(i - 1, i - 1)] += ki;
            m[(i - 1, i)] -= ki;
            m[(i, i - 1)] -= ki;
        }
    }
    m
}

fn hz(omega: &[f64]) -> Vec<f64> {
    omega
        .iter()
        .map(|w| w / (2.0 * std::f64::consts::PI))
        .collect()
}

/// A building with its TMDs.
///
/// Its state is `s = [x; u; ẋ; u̇]`: the floor displacements relative to the ground and
/// the TMDs' strokes `u = x_d − x_floor`. In strokes, the spring and dashpot forces of a
/// TMD are `k u + c u̇` without the difference of two nearly equal displacements, so the
/// strokes and floor accelerations stay accurate however stiff a TMD is.
#[derive(Debug, Clone)]
pub struct System {
    /// Floor masses (kg).
    pub m_s: Vec<f64>,
    /// Stiffness matrix of the bare building (N/m).
    pub k_s: DMatrix<f64>,
    /// Damping matrix of the bare building (N·s/m).
    pub c_s: DMatrix<f64>,
    tmds: Vec<Tmd>,
}

/// Which responses a [`ResponseMap`] row is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Floor displacement relative to the ground (m).
    Displacement,
    /// Inter-storey drift `xᵢ − xᵢ₋₁` (m).
    Drift,
    /// Absolute floor acceleration (m/s²).
    Acceleration,
    /// TMD stroke `x_d − x_floor` (m).
    Stroke,
    /// Base shear `1ᵀ(C ẋ + K x)` (N).
    BaseShear,
}

/// The responses as linear functions of the state `[x; u; ẋ; u̇]`: rows `displacement` (one per
/// floor), `drift` (per storey), `acceleration` (per floor), `stroke` (per TMD) and one
/// `base shear`, in that order.
#[derive(Debug, Clone)]
pub struct ResponseMap {
    /// Row `r` gives response `r` from the state (length 2·dofs).
    pub rows: DMatrix<f64>,
    /// Floors.
    pub floors: usize,
    /// TMDs.
    pub tmds: usize,
}

impl ResponseMap {
    /// Number of responses: 3·floors + tmds + 1.
    pub fn len(&self) -> usize {
        self.rows.nrows()
    }

    /// Never empty (a building has a floor).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The rows of one kind of response.
    pub fn range(&self, q: Quantity) -> std::ops::Range<usize> {
        rows_of(q, self.floors, self.tmds)
    }
}

/// The rows of one kind of response in the response vector of a building with `floors`
/// floors and `tmds` TMDs (the layout of [`ResponseMap`]).
pub fn rows_of(q: Quantity, floors: usize, tmds: usize) -> std::ops::Range<usize> {
    let n = floors;
    match q {
        Quantity::Displacement => 0..n,
        Quantity::Drift => n..2 * n,
        Quantity::Acceleration => 2 * n..3 * n,
        Quantity::Stroke => 3 * n..3 * n + tmds,
        Quantity::BaseShear => 3 * n + tmds..3 * n + tmds + 1,
    }
}

impl System {
    /// Number of floors.
    pub fn floors(&self) -> usize {
        self.m_s.len()
    }

    /// Its TMDs.
    pub fn tmds(&self) -> &[Tmd] {
        &self.tmds
    }

    /// Degrees of freedom: floors + TMDs.
    pub fn dofs(&self) -> usize {
        self.m_s.len() + self.tmds.len()
    }

    /// The same system with every TMD spring softer than `k_min` (N/m) set to 0.
    pub fn without_springs_below(&self, k_min: f64) -> System {
        let mut s = self.clone();
        for t in &mut s.tmds {
            if t.k < k_min {
                t.k = 0.0;
            }
        }
        s
    }

    /// Mass (kg), stiffness (N/m) and damping (N·s/m) matrices over the floors then the
    /// TMDs, every DOF relative to the ground.
    pub fn matrices(&self) -> (Vec<f64>, DMatrix<f64>, DMatrix<f64>) {
        let (n, d) = (self.floors(), self.dofs());
        let mut m = self.m_s.clone();
        let mut k = DMatrix::zeros(d, d);
        let mut c = DMatrix::zeros(d, d);
        k.view_mut((0, 0), (n, n)).copy_from(&self.k_s);
        c.view_mut((0, 0), (n, n)).copy_from(&self.c_s);
        for (j, t) in self.tmds.iter().enumerate() {
            let (f, q) = (t.at - 1, n + j);
            m.push(t.mass);
            for (mat, v) in [(&mut k, t.k), (&mut c, t.c)] {
                mat[(f, f)] += v;
                mat[(q, q)] += v;
                mat[(f, q)] -= v;
                mat[(q, f)] -= v;
            }
        }
        (m, k, c)
    }

    /// Undamped natural frequencies (Hz) of the building with its TMDs, ascending.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        let (m, k, _) = self.matrices();
        hz(&modes(&m, &k).omega)
    }

    /// The absolute floor accelerations as rows over the state: `M_s⁻¹(−K_s x − C_s ẋ +
    /// Σ_TMD (k u + c u̇) at its floor)`.
    fn floor_accelerations(&self) -> DMatrix<f64> {
        let (n, d) = (self.floors(), self.dofs());
        let mut a = DMatrix::zeros(n, 2 * d);
        for i in 0..n {
            let inv = 1.0 / self.m_s[i];
            for j in 0..n {
                a[(i, j)] = -self.k_s[(i, j)] * inv;
                a[(i, d + j)] = -self.c_s[(i, j)] * inv;
            }
        }
        for (j, t) in self.tmds.iter().enumerate() {
            let (f, inv) = (t.at - 1, 1.0 / self.m_s[t.at - 1]);
            a[(f, n + j)] += t.k * inv;
            a[(f, d + n + j)] += t.c * inv;
        }
        a
    }

    /// State matrix `A` of `ṡ = A s + b a_g` with `s = [x; u; ẋ; u̇]`, and `b` (`−1` on
    /// the floor velocities: a TMD's stroke is driven by its floor's absolute
    /// acceleration, in which `a_g` is already included).
    pub fn state_space(&self) -> (DMatrix<f64>, DVector<f64>) {
        let (n, d) = (self.floors(), self.dofs());
        let mut a = DMatrix::zeros(2 * d, 2 * d);
        let mut b = DVector::zeros(2 * d);
        for i in 0..d {
            a[(i, d + i)] = 1.0;
        }
        let acc = self.floor_accelerations();
        for i in 0..n {
            for j in 0..2 * d {
                a[(d + i, j)] = acc[(i, j)];
            }
            b[d + i] = -1.0;
        }
        // ü = −(absolute floor acceleration) − (k u + c u̇)/m_d.
        for (j, t) in self.tmds.iter().enumerate() {
            let (r, f) = (d + n + j, t.at - 1);
            for c in 0..2 * d {
                a[(r, c)] = -acc[(f, c)];
            }
            a[(r, n + j)] -= t.k / t.mass;
            a[(r, d + n + j)] -= t.c / t.mass;
        }
        (a, b)
    }

    /// The responses as rows over the state `[x; u; ẋ; u̇]` (see [`ResponseMap`]).
    pub fn responses(&self) -> ResponseMap {
        let (n, d, nt) = (self.floors(), self.dofs(), self.tmds.len());
        let mut rows = DMatrix::zeros(3 * n + nt + 1, 2 * d);
        let acc = self.floor_accelerations();
        for i in 0..n {
            rows[(i, i)] = 1.0;
            rows[(n + i, i)] = 1.0;
            if i > 0 {
                rows[(n + i, i - 1)] = -1.0;
            }
            for j in 0..2 * d {
                rows[(2 * n + i, j)] = acc[(i, j)];
            }
        }
        for j in 0..nt {
            rows[(3 * n + j, n + j)] = 1.0;
        }
        // Base shear: minus the inertia forces of every mass, = 1ᵀ(K_s x + C_s ẋ) (the
        // TMDs' forces are internal).
        let v = 3 * n + nt;
        for j in 0..n {
            rows[(v, j)] = (0..n).map(|i| self.k_s[(i, j)]).sum();
            rows[(v, d + j)] = (0..n).map(|i| self.c_s[(i, j)]).sum();
        }
        ResponseMap {
            rows,
            floors: n,
            tmds: nt,
        }
    }
}

/// Checks a floor number against an `n`-floor building.
pub fn check_floor(field: &str, floor: usize, n: usize) -> Result<usize, ModelError> {
    if floor == 0 || floor > n {
        return Err(ModelError::param(
            field,
            format!("must be a floor in 1..={n} (1 = lowest, {n} = roof), got {floor}"),
        ));
    }
    Ok(floor)
}
