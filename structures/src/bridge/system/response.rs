//! What a crossing gives: the histories and envelopes of a dynamic crossing
//! ([`Response`]), the static crossing's ([`StaticResponse`]), and the filter that keeps
//! the deck accelerations below their cut-off.

use nalgebra::{DMatrix, DVector};

use super::super::beam::generalized_eigen;
use super::{Crossing, Tmd};

/// Results of one crossing.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    /// Time of every stored step (s), from 0.
    pub time: Vec<f64>,
    /// Midspan deflection, positive downwards (m).
    pub midspan: Vec<f64>,
    /// Midspan acceleration, positive downwards (m/s²).
    pub midspan_acceleration: Vec<f64>,
    /// Largest downward deflection of every node, supports included (m).
    pub node_max: Vec<f64>,
    /// Contact force of every axle at every step, compression positive (N): the static
    /// load minus the tyre's spring and damper forces,
    /// `P_i − k_t,i (w_i·q − r_i) − c_t,i (w_i·q̇ − ṙ_i)` (docs/MODEL.md §5); exactly 0 while a
    /// tyre with [`Contact::Unilateral`](super::Contact::Unilateral) is off the surface; the static load of an axle
    /// without a tyre. `[axle][step]`; empty vectors on the d_max-only path.
    pub contact: Vec<Vec<f64>>,
    /// Stroke of every TMD (its displacement relative to its node, positive upward) at
    /// every step (m).
    pub stroke: Vec<Vec<f64>>,
    /// Rate of every TMD's stroke at every step (m/s): the relative velocity its damper
    /// sees, as the integrator applies it (the fast path's modal velocities; the static
    /// correction of the truncated modes is quasi-static and has none). `[tmd][step]`.
    pub stroke_velocity: Vec<Vec<f64>>,
    /// Largest |vertical acceleration| of every node over the crossing (m/s², supports 0),
    /// from the bridge modes up to the crossing's acceleration cut-off
    /// ([`Crossing::acceleration_cutoff_hz`]); empty on the paths that skip it.
    pub node_max_acceleration: Vec<f64>,
    /// Rotation θ = dv/dx of the deck's first and last node at every step (rad, v
    /// upward: anticlockwise positive), `[end][step]`. Recorded for trains of moving
    /// forces ([`Crossing::simulate`], [`Crossing::simulate_deck`],
    /// [`Crossing::simulate_dense`]); empty for a vehicle on tyres and on the d_max-only
    /// path.
    pub end_rotation: [Vec<f64>; 2],
    /// Bending moment at the reference point (midspan of the longest span) at every step
    /// (N·m, sagging positive), by the equilibrium of its element (docs/MODEL.md §8);
    /// recorded where [`Response::end_rotation`] is.
    pub midspan_moment: Vec<f64>,
    /// Vertical acceleration of every car body's centre at every step (m/s², upward
    /// positive), `[body][step]`, for the vehicles that have bodies
    /// ([`Vehicle::bodies`](super::super::vehicle::Vehicle::bodies)): recorded by
    /// [`Crossing::simulate_interaction`] and [`Crossing::simulate_dense`].
    pub body_acceleration: Vec<Vec<f64>>,
}

impl Response {
    pub(crate) fn with_capacity(
        steps: usize,
        nodes: usize,
        (axles, bodies): (usize, usize),
        tmds: usize,
    ) -> Self {
        let hist = || Vec::with_capacity(steps + 1);
        Self {
            time: hist(),
            midspan: hist(),
            midspan_acceleration: hist(),
            node_max: vec![0.0; nodes],
            contact: (0..axles).map(|_| hist()).collect(),
            stroke: (0..tmds).map(|_| hist()).collect(),
            stroke_velocity: (0..tmds).map(|_| hist()).collect(),
            node_max_acceleration: vec![0.0; nodes],
            end_rotation: [Vec::new(), Vec::new()],
            midspan_moment: Vec::new(),
            body_acceleration: (0..bodies).map(|_| hist()).collect(),
        }
    }

    /// The largest |end rotation| over both ends and the crossing (rad); `None` where it
    /// was not recorded ([`Response::end_rotation`]).
    pub fn max_end_rotation(&self) -> Option<f64> {
        largest_magnitude(self.end_rotation.iter().flatten())
    }

    /// The largest |moment| at the reference point over the crossing (N·m); `None` where
    /// it was not recorded.
    pub fn max_midspan_moment(&self) -> Option<f64> {
        largest_magnitude(self.midspan_moment.iter())
    }

    /// Room for the section values of `steps + 1` steps (before a loop that records them).
    pub(crate) fn reserve_section(&mut self, steps: usize) {
        for v in self
            .end_rotation
            .iter_mut()
            .chain([&mut self.midspan_moment])
        {
            v.reserve_exact(steps + 1);
        }
    }

    /// Appends the section values `[θ first, θ last, M]` of one step.
    pub(crate) fn push_section(&mut self, [a, b, m]: [f64; 3]) {
        self.end_rotation[0].push(a);
        self.end_rotation[1].push(b);
        self.midspan_moment.push(m);
    }

    /// The largest |vertical acceleration| over all deck nodes and times (m/s²) and its
    /// 1-based node; `None` where it was not recorded.
    pub fn max_deck_acceleration(&self) -> Option<(f64, usize)> {
        self.node_max_acceleration
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(i, a)| (*a, i + 1))
    }

    /// The force of TMD `j`'s spring and damper on the deck at every step (N, positive
    /// upward: a TMD above its rest position pulls the deck up), as `(spring, damper)`
    /// histories: `k·s` and `c·ṡ` with `s` its stroke ([`Response::stroke`]) and `ṡ` its
    /// rate ([`Response::stroke_velocity`]). Their sum is the force the device's
    /// anchorage carries, and equals −m·ü of the TMD's mass.
    pub fn tmd_forces(&self, j: usize, tmd: &Tmd) -> (Vec<f64>, Vec<f64>) {
        (
            self.stroke[j].iter().map(|s| tmd.k * s).collect(),
            self.stroke_velocity[j].iter().map(|v| tmd.c * v).collect(),
        )
    }

    /// d_max: largest downward midspan deflection (m).
    pub fn d_max(&self) -> f64 {
        self.midspan
            .iter()
            .cloned()
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The largest |vertical acceleration| of every car body over the crossing (m/s²;
    /// [`Response::body_acceleration`]); NaN for a body whose history holds a NaN (a
    /// diverged crossing is not a quiet ride).
    pub fn max_body_acceleration(&self) -> Vec<f64> {
        self.body_acceleration
            .iter()
            .map(|h| {
                h.iter().fold(0.0f64, |m, a| {
                    if a.abs() > m || a.is_nan() {
                        a.abs()
                    } else {
                        m
                    }
                })
            })
            .collect()
    }

    /// The smallest contact force of every axle over its static load `loads[i]` (N):
    /// Q/Q₀, the wheel-load ratio of a train's wheelsets; axles of zero static load are
    /// skipped. `None` without recorded forces.
    pub fn min_load_ratio(&self, loads: &[f64]) -> Option<f64> {
        self.min_contact_force()
            .iter()
            .zip(loads)
            .filter(|(_, &q0)| q0 > 0.0)
            .map(|(q, q0)| q / q0)
            .reduce(f64::min)
    }

    /// The smallest contact force of every axle over the crossing (N, compression
    /// positive): negative where a bilateral tyre pulled on the surface, 0 where a
    /// unilateral one left it. `f64::INFINITY` for an axle without recorded forces (the
    /// d_max-only path [`Crossing::d_max`] records none: use [`Crossing::simulate`]).
    pub fn min_contact_force(&self) -> Vec<f64> {
        self.contact
            .iter()
            .map(|f| f.iter().cloned().fold(f64::INFINITY, f64::min))
            .collect()
    }

    /// For every axle, whether it lost contact at some step, i.e. its contact force fell
    /// to zero or below: with [`Contact::Bilateral`](super::Contact::Bilateral) the tyre went into tension (which
    /// that model allows), with [`Contact::Unilateral`](super::Contact::Unilateral) it left the surface (its recorded
    /// force is exactly 0 while airborne and never negative). `false` without recorded
    /// forces.
    pub fn contact_lost(&self) -> Vec<bool> {
        self.contact
            .iter()
            .map(|f| f.iter().any(|&f| f <= 0.0))
            .collect()
    }
}

/// The largest |x| of `values`, `None` if there are none.
fn largest_magnitude<'a>(values: impl Iterator<Item = &'a f64>) -> Option<f64> {
    values.fold(None, |m, x| {
        Some(m.map_or(x.abs(), |m: f64| m.max(x.abs())))
    })
}

/// The quasi-static crossing.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticResponse {
    /// Midspan deflection at every step, positive downwards (m).
    pub midspan: Vec<f64>,
    /// Largest downward deflection of every node (m).
    pub node_max: Vec<f64>,
    /// End rotations at every step (rad), as [`Response::end_rotation`]: recorded for
    /// moving forces, empty for a vehicle on tyres.
    pub end_rotation: [Vec<f64>; 2],
    /// Moment at the reference point at every step (N·m, sagging positive), as
    /// [`Response::midspan_moment`]; exact for a uniform beam (the element equilibrium).
    pub midspan_moment: Vec<f64>,
}

impl StaticResponse {
    /// d_static: the largest midspan deflection (m).
    pub fn d_static(&self) -> f64 {
        self.midspan.iter().cloned().fold(0.0, f64::max)
    }

    /// The largest static |end rotation| (rad); `None` where not recorded.
    pub fn max_end_rotation(&self) -> Option<f64> {
        largest_magnitude(self.end_rotation.iter().flatten())
    }

    /// The largest static |moment| at the reference point (N·m); `None` where not
    /// recorded.
    pub fn max_midspan_moment(&self) -> Option<f64> {
        largest_magnitude(self.midspan_moment.iter())
    }
}

/// The static peaks of a train of moving forces ([`Crossing::static_peaks`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticPeaks {
    /// d_static (m): [`StaticResponse::d_static`].
    pub d_static: f64,
    /// The largest |end rotation| (rad).
    pub end_rotation: f64,
    /// The largest |moment| at the reference point (N·m).
    pub midspan_moment: f64,
}

/// The dense path's modal filter of the deck accelerations: `a ↦ Φ_c Φ_cᵀ M a` with Φ_c
/// the bridge modes up to the cut-off (the identity without one).
pub(crate) struct DeckFilter {
    /// `(Φ_c, Φ_cᵀ M)`, `None` without a cut-off.
    proj: Option<(DMatrix<f64>, DMatrix<f64>)>,
}

impl DeckFilter {
    pub(crate) fn new(c: &Crossing) -> Self {
        if c.acceleration_cutoff_hz.is_none() {
            return Self { proj: None };
        }
        let (w, phi) = generalized_eigen(&c.kb, &c.mb);
        let n = c.acceleration_modes(w.iter().copied()).min(w.len());
        let pc = phi.columns(0, n).into_owned();
        let left = pc.transpose() * &c.mb;
        Self {
            proj: Some((pc, left)),
        }
    }

    pub(crate) fn apply(&self, a: &[f64]) -> Vec<f64> {
        match &self.proj {
            None => a.to_vec(),
            Some((pc, left)) => {
                let eta = left * DVector::from_column_slice(a);
                (pc * eta).as_slice().to_vec()
            }
        }
    }
}
