//! Newmark's average-acceleration rule: its constants and one step of a linear system.

use nalgebra::{DMatrix, DVector};

/// Newmark average-acceleration constants for a step `dt` (s).
#[allow(missing_docs)] // the textbook constants a0..a5
#[derive(Debug, Clone, Copy)]
pub struct Newmark {
    pub a0: f64,
    pub a1: f64,
    pub a2: f64,
    pub a3: f64,
    pub a4: f64,
    pub a5: f64,
    pub dt: f64,
}

impl Newmark {
    /// γ = 1/2, β = 1/4.
    pub fn average_acceleration(dt: f64) -> Self {
        let (gamma, beta) = (0.5, 0.25);
        Self {
            a0: 1.0 / (beta * dt * dt),
            a1: gamma / (beta * dt),
            a2: 1.0 / (beta * dt),
            a3: 1.0 / (2.0 * beta) - 1.0,
            a4: gamma / beta - 1.0,
            a5: dt / 2.0 * (gamma / beta - 2.0),
            dt,
        }
    }
}

/// Displacements, velocities and accelerations of the coupled DOFs at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    /// Displacements (m, rad).
    pub u: DVector<f64>,
    /// Velocities.
    pub v: DVector<f64>,
    /// Accelerations.
    pub a: DVector<f64>,
}

impl Newmark {
    /// One dense step of `M ü + C u̇ + K u = f` from `s` at t_n to t_{n+1}, with the
    /// matrices and load at t_{n+1}. `None` if the effective matrix is singular.
    pub fn step_dense(
        &self,
        m: &DMatrix<f64>,
        c: &DMatrix<f64>,
        k: &DMatrix<f64>,
        f: &DVector<f64>,
        s: &mut Kinematics,
    ) -> Option<()> {
        let khat = k + m * self.a0 + c * self.a1;
        let fhat = f
            + m * (&s.u * self.a0 + &s.v * self.a2 + &s.a * self.a3)
            + c * (&s.u * self.a1 + &s.v * self.a4 + &s.a * self.a5);
        let un = khat.lu().solve(&fhat)?;
        let an = (&un - &s.u) * self.a0 - &s.v * self.a2 - &s.a * self.a3;
        s.v += (&s.a + &an) * (0.5 * self.dt);
        s.u = un;
        s.a = an;
        Some(())
    }
}
