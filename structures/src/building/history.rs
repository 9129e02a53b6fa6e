//! Response to a ground-acceleration record in the time domain, exact for a record that is
//! linear between its samples (first-order hold).
//!
//! With the state `s = [x; u; ẋ; u̇]` (floors, TMD strokes), `ṡ = A s + b a_g(t)`, and `a_g` linear on every step
//! `[t_k, t_k + h]`, the state at the next sample is `s_{k+1} = Φ s_k + Γ₁ a_k + Γ₂
//! (a_{k+1} − a_k)`, where `Φ = e^{Ah}` and `Γ₁`, `Γ₂` are the last two columns of the
//! first block row of `exp(E h)`, `E = [[A, b, 0], [0, 0, 1/h], [0, 0, 0]]` (Van Loan's
//! block exponential). That is exact for any system, damped or not, classically damped or
//! not, with no stability limit on `h`: the only errors are rounding and the matrix
//! exponential's (nalgebra's scaling and squaring with a Padé approximant, accurate to
//! about machine precision). The record's samples are the output times; the system
//! starts at rest.

use nalgebra::{DMatrix, DVector};

use super::model::{ResponseMap, System};

/// Peak and RMS (over the samples) of every response of [`System::responses`], in its
/// order, and optionally the time series of chosen responses.
#[derive(Debug, Clone, Default)]
pub struct History {
    /// max |y| over the samples, per response.
    pub peak: Vec<f64>,
    /// √(mean y²) over the samples, per response.
    pub rms: Vec<f64>,
    /// The time series of the responses asked for (one `Vec` per response, one value per
    /// sample).
    pub series: Vec<Vec<f64>>,
}

/// The discrete propagator of a system for a time step.
#[derive(Debug, Clone)]
pub struct Propagator {
    phi: DMatrix<f64>,
    g1: DVector<f64>,
    g2: DVector<f64>,
    map: ResponseMap,
    /// The response rows transposed: column `r` is row `r`, contiguous.
    rows_t: DMatrix<f64>,
}

impl Propagator {
    /// The exact first-order-hold propagator of `system` for a step `h` (s).
    pub fn new(system: &System, h: f64) -> Self {
        let (a, b) = system.state_space();
        let n = a.nrows();
        let mut e = DMatrix::zeros(n + 2, n + 2);
        e.view_mut((0, 0), (n, n)).copy_from(&(&a * h));
        for i in 0..n {
            e[(i, n)] = b[i] * h;
        }
        e[(n, n + 1)] = 1.0;
        let x = e.exp();
        let map = system.responses();
        Self {
            phi: x.view((0, 0), (n, n)).into_owned(),
            g1: x.view((0, n), (n, 1)).column(0).into_owned(),
            g2: x.view((0, n + 1), (n, 1)).column(0).into_owned(),
            rows_t: map.rows.transpose(),
            map,
        }
    }

    /// Number of responses (rows of [`System::responses`]).
    pub fn responses(&self) -> usize {
        self.map.len()
    }

    /// The responses to the record `a` (m/s², samples every `h` s of [`Propagator::new`]);
    /// `series` lists the responses (rows of [`System::responses`]) whose time series to
    /// keep.
    pub fn run(&self, a: &[f64], series: &[usize]) -> History {
        let all: Vec<usize> = (0..self.map.len()).collect();
        self.run_rows(a, series, &all)
    }

    /// As [`Propagator::run`], computing only the responses `active` (their peak and RMS;
    /// the others are left at 0), for an objective that needs a few of them. `series` must
    /// be among `active`.
    pub fn run_rows(&self, a: &[f64], series: &[usize], active: &[usize]) -> History {
        debug_assert!(series.iter().all(|s| active.contains(s)));
        debug_assert!(a.len() >= 2, "a record has at least 2 samples");
        let n = self.phi.nrows();
        let r = self.map.len();
        let mut s = DVector::zeros(n);
        let mut next = DVector::zeros(n);
        let mut y = DVector::zeros(r);
        let mut peak = vec![0.0f64; r];
        let mut sq = vec![0.0f64; r];
        let mut out: Vec<Vec<f64>> = series.iter().map(|_| Vec::with_capacity(a.len())).collect();
        for k in 0..a.len() {
            if k > 0 {
                let (a0, a1) = (a[k - 1], a[k]);
                next.gemv(1.0, &self.phi, &s, 0.0);
                next.axpy(a0, &self.g1, 1.0);
                next.axpy(a1 - a0, &self.g2, 1.0);
                std::mem::swap(&mut s, &mut next);
            }
            for &i in active {
                let v = self.rows_t.column(i).dot(&s);
                y[i] = v;
                peak[i] = peak[i].max(v.abs());
                sq[i] += v * v;
            }
            for (o, &i) in out.iter_mut().zip(series) {
                o.push(y[i]);
            }
        }
        let len = a.len().max(1) as f64;
        History {
            peak,
            rms: sq.iter().map(|v| (v / len).sqrt()).collect(),
            series: out,
        }
    }
}
