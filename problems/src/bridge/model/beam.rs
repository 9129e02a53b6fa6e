//! Euler–Bernoulli beam finite elements (cubic Hermite), assembly and modal analysis.
//!
//! Nodes are numbered 1..=n+1 from the entrance (user-facing); DOFs per node: vertical
//! displacement `v` (m, positive upwards) and rotation `θ` (rad). Supports fix `v` at the
//! first and last node (simply supported); rotations are free.
//!
//! ## References
//! - J. S. Przemieniecki (1968). *Theory of Matrix Structural Analysis*. McGraw-Hill
//!   (element stiffness and consistent mass).

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::error::ConfigError;

/// Beam parameters as written in a config (`[bridge]`). Defaults: the paper's bridge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BeamConfig {
    /// Span L (m). Defaults to 17.
    pub span: f64,
    /// Number of equal elements. Defaults to 34.
    pub elements: usize,
    /// Young's modulus E (Pa). Defaults to 30e9.
    pub youngs_modulus: f64,
    /// Second moment of area I (m⁴). Defaults to 1.068.
    pub inertia: f64,
    /// Cross-section area A (m²). Defaults to 3.6.
    pub area: f64,
    /// Density ρ (kg/m³). Defaults to 2450.
    pub density: f64,
    /// Damping ratio ζ₁ of the first mode (stiffness-proportional damping). Defaults to 0.03.
    pub damping_ratio: f64,
    /// Bridge modes the fast path integrates: `"all"` (exact), or the lowest N with the
    /// static correction of the rest ([`Modes`]). Unset: [`DEFAULT_MODES`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modes: Option<Modes>,
    /// Keep the modes up to this frequency (Hz), at least one, with the static
    /// correction of the rest; exclusive with `modes`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mode_cutoff_hz: Option<f64>,
}

/// The modal basis of the fast path (`[bridge] modes`).
///
/// With `Lowest(n)`, the lowest n bridge modes are integrated by Newmark and the others
/// enter as their static (residual-flexibility) response to the loads of the step: the
/// quasi-static part of the response stays exact and only the dynamics of the truncated
/// modes (above a few hundred Hz on the paper bridge) is left out. See
/// `docs/VALIDATION.md` for the error study that set [`DEFAULT_MODES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "ModesRaw", into = "ModesRaw")]
pub enum Modes {
    /// Every mode (one per free DOF): the exact path, equal to the dense one to rounding.
    All,
    /// The lowest n modes plus the static correction of the others.
    Lowest(usize),
}

/// The basis used when `[bridge]` sets neither `modes` nor `mode_cutoff_hz`.
pub const DEFAULT_MODES: Modes = Modes::Lowest(8);

/// `modes` as written: `"all"` or a count.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
enum ModesRaw {
    Count(usize),
    Name(String),
}

impl TryFrom<ModesRaw> for Modes {
    type Error = String;
    fn try_from(raw: ModesRaw) -> Result<Self, String> {
        match raw {
            ModesRaw::Count(n) => Ok(Modes::Lowest(n)),
            ModesRaw::Name(s) if s == "all" => Ok(Modes::All),
            ModesRaw::Name(s) => Err(format!(
                "expected \"all\" or a number of modes, got \"{s}\""
            )),
        }
    }
}

impl std::str::FromStr for Modes {
    type Err = String;
    /// `all` (any case) or a count, as a command-line flag writes it.
    fn from_str(s: &str) -> Result<Self, String> {
        match s.parse::<usize>() {
            Ok(n) => Ok(Modes::Lowest(n)),
            Err(_) if s.eq_ignore_ascii_case("all") => Ok(Modes::All),
            Err(_) => Self::try_from(ModesRaw::Name(s.to_string())),
        }
    }
}

impl From<Modes> for ModesRaw {
    fn from(m: Modes) -> Self {
        match m {
            Modes::All => ModesRaw::Name("all".into()),
            Modes::Lowest(n) => ModesRaw::Count(n),
        }
    }
}

impl Default for BeamConfig {
    fn default() -> Self {
        Self {
            span: 17.0,
            elements: 34,
            youngs_modulus: 30e9,
            inertia: 1.068,
            area: 3.6,
            density: 2450.0,
            damping_ratio: 0.03,
            modes: None,
            mode_cutoff_hz: None,
        }
    }
}

pub(crate) fn positive(field: &str, v: f64, unit: &str) -> Result<f64, ConfigError> {
    if !v.is_finite() || v <= 0.0 {
        return Err(ConfigError::param(
            field,
            format!("must be a positive finite number ({unit}), got {v}"),
        ));
    }
    Ok(v)
}

pub(crate) fn non_negative(field: &str, v: f64, unit: &str) -> Result<f64, ConfigError> {
    if !v.is_finite() || v < 0.0 {
        return Err(ConfigError::param(
            field,
            format!("must be a finite number >= 0 ({unit}), got {v}"),
        ));
    }
    Ok(v)
}

impl BeamConfig {
    /// Validates every field (positive span, section and material; at least 2 elements;
    /// damping ratio in [0, 1)).
    pub fn check(&self) -> Result<Beam, ConfigError> {
        positive("bridge.span", self.span, "m")?;
        positive("bridge.youngs_modulus", self.youngs_modulus, "Pa")?;
        positive("bridge.inertia", self.inertia, "m^4")?;
        positive("bridge.area", self.area, "m^2")?;
        positive("bridge.density", self.density, "kg/m^3")?;
        non_negative("bridge.damping_ratio", self.damping_ratio, "-")?;
        if self.damping_ratio >= 1.0 {
            return Err(ConfigError::param(
                "bridge.damping_ratio",
                format!("must be below 1, got {}", self.damping_ratio),
            ));
        }
        if self.elements < 2 {
            return Err(ConfigError::param(
                "bridge.elements",
                format!("must be at least 2, got {}", self.elements),
            ));
        }
        let dofs = 2 * self.elements;
        match (self.modes, self.mode_cutoff_hz) {
            (Some(_), Some(_)) => {
                return Err(ConfigError::param(
                    "bridge.mode_cutoff_hz",
                    "set either bridge.modes or bridge.mode_cutoff_hz, not both",
                ))
            }
            (Some(Modes::Lowest(n)), None) if n == 0 || n > dofs => {
                return Err(ConfigError::param(
                    "bridge.modes",
                    format!(
                        "must be \"all\" or 1 to {dofs} (one mode per free DOF of \
                         {} elements), got {n}",
                        self.elements
                    ),
                ))
            }
            (None, Some(f)) => {
                positive("bridge.mode_cutoff_hz", f, "Hz")?;
            }
            _ => {}
        }
        Ok(Beam { c: self.clone() })
    }
}

/// A validated simply supported beam.
#[derive(Debug, Clone, PartialEq)]
pub struct Beam {
    c: BeamConfig,
}

impl Beam {
    /// The paper's bridge.
    pub fn paper() -> Self {
        BeamConfig::default()
            .check()
            .expect("paper bridge is valid")
    }

    /// Its parameters.
    pub fn config(&self) -> &BeamConfig {
        &self.c
    }

    /// Span (m).
    pub fn span(&self) -> f64 {
        self.c.span
    }

    /// Number of elements.
    pub fn elements(&self) -> usize {
        self.c.elements
    }

    /// Number of nodes.
    pub fn nodes(&self) -> usize {
        self.c.elements + 1
    }

    /// Element length (m).
    pub fn element_length(&self) -> f64 {
        self.c.span / self.c.elements as f64
    }

    /// Bending stiffness EI (N·m²).
    pub fn ei(&self) -> f64 {
        self.c.youngs_modulus * self.c.inertia
    }

    /// Mass per length ρA (kg/m).
    pub fn mass_per_length(&self) -> f64 {
        self.c.density * self.c.area
    }

    /// Total mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.mass_per_length() * self.c.span
    }

    /// Number of free DOFs (all DOFs but `v` at the two supports).
    pub fn free_dofs(&self) -> usize {
        2 * self.nodes() - 2
    }

    /// Index among the free DOFs of the full DOF `full` (`2·node0 + {0: v, 1: θ}`), or
    /// `None` for a fixed one.
    pub fn free_index(&self, full: usize) -> Option<usize> {
        let last_v = 2 * (self.nodes() - 1);
        match full {
            0 => None,
            f if f == last_v => None,
            f if f < last_v => Some(f - 1),
            f => Some(f - 2),
        }
    }

    /// Free index of the vertical DOF of 1-based node `node`, `None` at a support.
    pub fn vertical_dof(&self, node: usize) -> Option<usize> {
        if node == 0 || node > self.nodes() {
            return None;
        }
        self.free_index(2 * (node - 1))
    }

    /// Whether 1-based `node` is a support.
    pub fn is_support(&self, node: usize) -> bool {
        node == 1 || node == self.nodes()
    }

    /// Element stiffness EI/l³·[12 6l −12 6l; 6l 4l² −6l 2l²; …].
    fn element_stiffness(&self) -> [[f64; 4]; 4] {
        let l = self.element_length();
        let k = self.ei() / l.powi(3);
        [
            [12.0 * k, 6.0 * l * k, -12.0 * k, 6.0 * l * k],
            [6.0 * l * k, 4.0 * l * l * k, -6.0 * l * k, 2.0 * l * l * k],
            [-12.0 * k, -6.0 * l * k, 12.0 * k, -6.0 * l * k],
            [6.0 * l * k, 2.0 * l * l * k, -6.0 * l * k, 4.0 * l * l * k],
        ]
    }

    /// Consistent element mass ρA·l/420·[156 22l 54 −13l; …].
    fn element_mass(&self) -> [[f64; 4]; 4] {
        let l = self.element_length();
        let m = self.mass_per_length() * l / 420.0;
        [
            [156.0 * m, 22.0 * l * m, 54.0 * m, -13.0 * l * m],
            [
                22.0 * l * m,
                4.0 * l * l * m,
                13.0 * l * m,
                -3.0 * l * l * m,
            ],
            [54.0 * m, 13.0 * l * m, 156.0 * m, -22.0 * l * m],
            [
                -13.0 * l * m,
                -3.0 * l * l * m,
                -22.0 * l * m,
                4.0 * l * l * m,
            ],
        ]
    }

    /// Free indices of element `e`'s four DOFs (v_i, θ_i, v_j, θ_j).
    pub fn element_dofs(&self, e: usize) -> [Option<usize>; 4] {
        [
            self.free_index(2 * e),
            self.free_index(2 * e + 1),
            self.free_index(2 * e + 2),
            self.free_index(2 * e + 3),
        ]
    }

    /// Assembled stiffness and mass on the free DOFs (N/m, kg; dense).
    pub fn assemble(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.free_dofs();
        let mut k = DMatrix::zeros(n, n);
        let mut m = DMatrix::zeros(n, n);
        let (ke, me) = (self.element_stiffness(), self.element_mass());
        for e in 0..self.elements() {
            let d = self.element_dofs(e);
            for a in 0..4 {
                for b in 0..4 {
                    if let (Some(i), Some(j)) = (d[a], d[b]) {
                        k[(i, j)] += ke[a][b];
                        m[(i, j)] += me[a][b];
                    }
                }
            }
        }
        (k, m)
    }

    /// Element index and Hermite shape functions (free-DOF indices and values) at
    /// position `x` (m) on the beam, `0 <= x <= L`. The values interpolate `v` at `x`.
    pub fn shape_at(&self, x: f64) -> [(Option<usize>, f64); 4] {
        let l = self.element_length();
        let e = ((x / l).floor() as usize).min(self.elements() - 1);
        let xi = ((x - e as f64 * l) / l).clamp(0.0, 1.0);
        let n = [
            1.0 - 3.0 * xi * xi + 2.0 * xi.powi(3),
            l * (xi - 2.0 * xi * xi + xi.powi(3)),
            3.0 * xi * xi - 2.0 * xi.powi(3),
            l * (xi.powi(3) - xi * xi),
        ];
        let d = self.element_dofs(e);
        [(d[0], n[0]), (d[1], n[1]), (d[2], n[2]), (d[3], n[3])]
    }

    /// Natural circular frequencies (rad/s, ascending) and mass-normalised mode shapes
    /// (columns, on the free DOFs) of the bridge alone.
    pub fn modes(&self) -> (DVector<f64>, DMatrix<f64>) {
        let (k, m) = self.assemble();
        generalized_eigen(&k, &m)
    }

    /// First circular frequency ω₁ (rad/s) of the bridge alone.
    pub fn omega1(&self) -> f64 {
        self.modes().0[0]
    }

    /// Stiffness-proportional damping coefficient β = 2ζ₁/ω₁ (s).
    pub fn rayleigh_beta(&self) -> f64 {
        2.0 * self.c.damping_ratio / self.omega1()
    }

    /// How many of the bridge's modes (circular frequencies `omega`, rad/s, ascending) the
    /// fast path integrates: all of them for [`Modes::All`], else the lowest n, or those
    /// up to `mode_cutoff_hz` (at least one).
    pub fn kept_modes(&self, omega: &DVector<f64>) -> usize {
        let n = omega.len();
        if let Some(f) = self.c.mode_cutoff_hz {
            let w = 2.0 * std::f64::consts::PI * f;
            return omega.iter().filter(|&&o| o <= w).count().max(1);
        }
        match self.c.modes.unwrap_or(DEFAULT_MODES) {
            Modes::All => n,
            Modes::Lowest(k) => k.min(n),
        }
    }

    /// Analytic frequency of mode j of a simply supported beam (Hz):
    /// (j²π / 2L²)·√(EI/ρA).
    pub fn analytic_frequency_hz(&self, j: usize) -> f64 {
        let j = j as f64;
        j * j * std::f64::consts::PI / (2.0 * self.span().powi(2))
            * (self.ei() / self.mass_per_length()).sqrt()
    }
}

/// Solves K φ = ω² M φ for symmetric K and symmetric positive definite M; returns ω
/// (ascending) and M-orthonormal modes, with ω² as the modes' Rayleigh quotients.
pub fn generalized_eigen(k: &DMatrix<f64>, m: &DMatrix<f64>) -> (DVector<f64>, DMatrix<f64>) {
    let l = m
        .clone()
        .cholesky()
        .expect("mass matrix is positive definite");
    let linv = l.l().try_inverse().expect("Cholesky factor is invertible");
    let a = &linv * k * linv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let n = k.nrows();
    let mut w = DVector::zeros(n);
    let mut phi = DMatrix::zeros(n, n);
    let back = linv.transpose();
    for (c, &i) in order.iter().enumerate() {
        let v = &back * eig.eigenvectors.column(i);
        // Rayleigh quotient: exact to second order in the mode's error, where the
        // eigenvalue itself carries an absolute error of ~eps·λ_max (1e-9 relative on
        // the paper bridge's first mode).
        let rq = v.dot(&(k * &v)) / v.dot(&(m * &v));
        w[c] = rq.max(0.0).sqrt();
        phi.set_column(c, &v);
    }
    (w, phi)
}
