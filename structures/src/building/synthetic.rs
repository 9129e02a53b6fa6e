//! Synthetic ground-acceleration records by the spectral representation method.
//!
//! A stationary record with two-sided PSD `S(ω)` is
//! `a(t) = Σ_k √(4 S(ω_k) Δω) cos(ω_k t + φ_k)`, `ω_k = (k − ½) Δω`, `k = 1 … N`,
//! `Δω = ω_max / N`, with independent phases `φ_k` uniform on `[0, 2π)`: its variance is
//! `Σ 2 S(ω_k) Δω ≈ ∫ S dω` over `|ω| < ω_max`, and it is Gaussian as N grows. It changes
//! sign after `2π/Δω` (`a(t + 2π/Δω) = −a(t)`), so the config asks N to make that at least
//! twice the record. The record is then
//! multiplied by an envelope `e(t)` (none, Jennings or Saragoni–Hart) for the build-up and
//! decay of real shaking.
//!
//! Record `i` of a set draws its phases from ChaCha8 seeded with the set's seed on stream
//! `i`, so a set is the same on any machine and any thread count, and record `i` does not
//! change when more records are asked for.
//!
//! ## References
//! - M. Shinozuka, G. Deodatis (1991). Simulation of stochastic processes by spectral
//!   representation. *Applied Mechanics Reviews* 44(4), 191–204.
//! - P. C. Jennings, G. W. Housner, N. C. Tsai (1968). *Simulated earthquake motions*.
//!   EERL, Caltech.
//! - G. R. Saragoni, G. C. Hart (1974). Simulation of artificial earthquakes. *Earthquake
//!   Engineering & Structural Dynamics* 2, 249–267.

use rand::{Rng as _, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::stationary::Spectrum;

/// The amplitude envelope of a synthetic record, as a function of time (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Envelope {
    /// `e = 1`: stationary.
    None,
    /// Jennings et al. (1968): `(t/t₁)²` before `t₁`, 1 until `t₂`, `exp(−c (t − t₂))`
    /// after.
    Jennings {
        /// End of the build-up (s).
        t1: f64,
        /// Start of the decay (s).
        t2: f64,
        /// Decay rate c (1/s).
        decay: f64,
    },
    /// Saragoni & Hart (1974): `e = α t^β exp(−γ t)` with its peak 1 at `ε·T` and the
    /// value `η` at the end `T` of the record.
    SaragoniHart {
        /// Time of the peak as a fraction of the duration.
        epsilon: f64,
        /// Value at the end of the record.
        eta: f64,
    },
}

impl Envelope {
    /// The envelope at time `t` (s) of a record lasting `duration` (s).
    pub fn at(&self, t: f64, duration: f64) -> f64 {
        match *self {
            Envelope::None => 1.0,
            Envelope::Jennings { t1, t2, decay } => {
                if t < t1 {
                    (t / t1).powi(2)
                } else if t <= t2 {
                    1.0
                } else {
                    (-decay * (t - t2)).exp()
                }
            }
            Envelope::SaragoniHart { epsilon, eta } => {
                let beta = -epsilon * eta.ln() / (1.0 + epsilon * (epsilon.ln() - 1.0));
                let tp = epsilon * duration;
                let gamma = beta / tp;
                // α t^β e^{−γt} with α = (e/tp)^β: the peak at tp is 1.
                if t <= 0.0 {
                    0.0
                } else {
                    ((t / tp).ln() * beta - gamma * (t - tp)).exp()
                }
            }
        }
    }
}

/// What a set of synthetic records is drawn from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Synthetic {
    /// The target spectrum (band-limited to `omega_max`).
    pub spectrum: Spectrum,
    /// The envelope.
    pub envelope: Envelope,
    /// Number of records.
    pub records: usize,
    /// Duration (s).
    pub duration: f64,
    /// Sampling step (s).
    pub dt: f64,
    /// Highest frequency (rad/s).
    pub omega_max: f64,
    /// Number of frequencies N.
    pub frequencies: usize,
    /// Seed of the phases.
    pub seed: u64,
    /// Samples per record: `duration/dt + 1` (rounded).
    pub samples: usize,
}

impl Synthetic {
    /// Record `i` (m/s², every `dt`).
    pub fn record(&self, i: usize) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(i as u64);
        let n = self.frequencies;
        let dw = self.omega_max / n as f64;
        // Each component a·cos(ω t + φ) as the real part of a·z with z rotated by e^{iωdt}
        // every sample: no libm cos in the loop (faster, and the same digits on every
        // platform); |z| drifts by ~1e-16 per step, ~1e-12 over a long record.
        let mut re = Vec::with_capacity(n);
        let mut im = Vec::with_capacity(n);
        let mut rot = Vec::with_capacity(n);
        for k in 0..n {
            let w = (k as f64 + 0.5) * dw;
            let amp = (4.0 * self.spectrum.psd(w) * dw).sqrt();
            let phase = rng.random::<f64>() * std::f64::consts::TAU;
            re.push(amp * phase.cos());
            im.push(amp * phase.sin());
            rot.push(((w * self.dt).cos(), (w * self.dt).sin()));
        }
        (0..self.samples)
            .map(|s| {
                let a: f64 = re.iter().sum();
                for ((r, i), &(c, sn)) in re.iter_mut().zip(im.iter_mut()).zip(&rot) {
                    let (x, y) = (*r, *i);
                    *r = x * c - y * sn;
                    *i = x * sn + y * c;
                }
                a * self.envelope.at(s as f64 * self.dt, self.duration)
            })
            .collect()
    }

    /// Every record of the set.
    pub fn all(&self) -> Vec<Vec<f64>> {
        use rayon::prelude::*;
        (0..self.records)
            .into_par_iter()
            .map(|i| self.record(i))
            .collect()
    }
}
