//! Is the time step fine enough for the modes that matter?
//!
//! Newmark's average-acceleration rule is unconditionally stable, so a coarse Δt never
//! blows up: it silently filters the response instead (Δt = 20 ms on the paper case gives
//! DAF 1.22 against the converged 2.26). The modes that matter for d_max are the bridge's
//! first mode, the vehicle's modes on the road (body bounce and pitch, axle hop) and every
//! TMD's own frequency √(k/m). Newmark's relative period error at a mode of circular
//! frequency ω is about (ωΔt)²/12.
//!
//! - **Error** (`dt`): fewer than [`HARD_STEPS`] steps per period of the bridge's first
//!   mode or of any TMD: the response of the mode being designed is not resolved.
//! - **Warning**: fewer than [`SOFT_STEPS`] steps per period of any mode that matters
//!   (period error above 0.8%). On the paper case the d_max error at 2 ms (48 steps per
//!   period of the 10.4 Hz modes) is −0.6% to +0.1% on five class C roads, up to about
//!   four times the period error (docs/VALIDATION.md), and it scales with Δt².

use super::system::{Crossing, Tmd};
use crate::error::ConfigError;

/// Fewest steps per period of the bridge's first mode or of a TMD.
pub const HARD_STEPS: f64 = 10.0;

/// Fewest steps per period of any mode that matters before a warning.
pub const SOFT_STEPS: f64 = 20.0;

/// A mode that matters, by name and frequency (Hz).
type Mode = (String, f64);

/// The modes under the hard limit (bridge mode 1, TMDs) and under the soft one (vehicle).
fn modes(crossing: &Crossing, tmds: &[Tmd]) -> (Vec<Mode>, Vec<Mode>) {
    let mut hard = vec![(
        "the bridge's first mode".to_string(),
        crossing.beam().omega1() / (2.0 * std::f64::consts::PI),
    )];
    for (i, t) in tmds.iter().enumerate() {
        if t.k > 0.0 {
            let f = (t.k / t.mass).sqrt() / (2.0 * std::f64::consts::PI);
            hard.push((format!("tmd[{i}]"), f));
        }
    }
    let soft = crossing
        .vehicle()
        .frequencies_hz()
        .into_iter()
        .enumerate()
        .map(|(i, f)| (format!("vehicle mode {}", i + 1), f))
        .collect();
    (hard, soft)
}

/// Checks the crossing's Δt against the bridge's first mode, the vehicle's modes and the
/// TMDs `tmds` (those with k > 0). An error names `dt`; the warnings (one line each) say
/// which mode is coarsely resolved and the period error to expect.
pub fn check_time_step(crossing: &Crossing, tmds: &[Tmd]) -> Result<Vec<String>, ConfigError> {
    let dt = crossing.dt();
    let (hard, soft) = modes(crossing, tmds);
    for (name, f) in &hard {
        let steps = 1.0 / (f * dt);
        if steps < HARD_STEPS {
            return Err(ConfigError::param(
                "dt",
                format!(
                    "{dt} s gives {steps:.1} steps per period of {name} ({f:.3} Hz); \
                     at least {HARD_STEPS} are needed, so dt <= {:.2e} s",
                    1.0 / (HARD_STEPS * f)
                ),
            ));
        }
    }
    let mut warnings = Vec::new();
    let (name, f) = hard
        .iter()
        .chain(&soft)
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("the bridge's first mode is always there");
    let steps = 1.0 / (f * dt);
    if steps < SOFT_STEPS {
        let w = 2.0 * std::f64::consts::PI * f * dt;
        warnings.push(format!(
            "dt = {dt} s gives {steps:.1} steps per period of {name} ({f:.3} Hz): Newmark's \
             period error there is {:.1}%, and d_max may be off by a few times that; \
             dt <= {:.2e} s keeps {SOFT_STEPS} steps per period",
            w * w / 12.0 * 100.0,
            1.0 / (SOFT_STEPS * f)
        ));
    }
    Ok(warnings)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bridge::model::beam::Beam;
    use crate::bridge::model::road::Road;
    use crate::bridge::model::vehicle::Vehicle;

    fn paper(dt: f64) -> Crossing {
        Crossing::new(Beam::paper(), Vehicle::paper(), Road::Smooth, 25.0, dt).unwrap()
    }

    /// The paper's 2 ms passes without a word; 5 ms (19 steps per period of the 10.4 Hz
    /// axle-hop mode) warns; 20 ms (4.8 per period of the 10.36 Hz first mode) and a TMD
    /// at 60 Hz with 2 ms (8.3 per period) are errors naming `dt`.
    #[test]
    fn coarse_steps_are_refused_or_flagged() {
        assert_eq!(
            check_time_step(&paper(2e-3), &[]).unwrap(),
            Vec::<String>::new()
        );
        let w = check_time_step(&paper(5e-3), &[]).unwrap();
        assert_eq!(w.len(), 1);
        assert!(w[0].contains("steps per period of vehicle mode"), "{w:?}");
        let e = check_time_step(&paper(0.02), &[]).unwrap_err().to_string();
        assert!(
            e.starts_with("dt: 0.02 s gives 4.8 steps per period of the bridge's first mode"),
            "{e}"
        );
        let fast_tmd = Tmd {
            node: 18,
            mass: 1000.0,
            k: 1000.0 * (2.0 * std::f64::consts::PI * 60.0f64).powi(2),
            c: 0.0,
        };
        let e = check_time_step(&paper(2e-3), &[fast_tmd])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("8.3 steps per period of tmd[0] (60.000 Hz)"),
            "{e}"
        );
        // A TMD without a spring has no frequency to resolve.
        let loose = Tmd { k: 0.0, ..fast_tmd };
        assert!(check_time_step(&paper(2e-3), &[loose]).is_ok());
    }
}
