//! Is the time step fine enough for the modes that matter? And the step `dt = "auto"`
//! chooses.
//!
//! Newmark's average-acceleration rule is unconditionally stable, so a coarse Δt never
//! blows up: it silently filters the response instead (Δt = 20 ms on the paper case gives
//! DAF 1.22 against the converged 2.26). The modes that matter are those an output is made
//! of: for d_max the bridge's first mode, the vehicle's modes on the road (body bounce and
//! pitch, axle hop) and every TMD's own frequency √(k/m); for the deck acceleration of a
//! railway bridge also every bridge mode inside its cut-off (EN 1991-2 §6.4.6.5(3):
//! max(30 Hz, 1.5·f₁, f₃)). Newmark's relative period error at a mode of circular
//! frequency ω is about (ωΔt)²/12.
//!
//! - **Error** (`dt`): fewer than [`HARD_STEPS`] steps per period of the bridge's first
//!   mode or of any TMD: the response of the mode being designed is not resolved.
//! - **Warning**: fewer than [`SOFT_STEPS`] steps per period of any mode that matters
//!   (period error above 0.8%), one line per output (d_max, deck acceleration). On the
//!   paper case the d_max error at 2 ms (48 steps per period of the 10.4 Hz modes) is
//!   −0.6% to +0.1% on five class C roads, up to about four times the period error
//!   (docs/VALIDATION.md), and it scales with Δt². On the shipped railway span (20 m,
//!   modes to 45 Hz) the deck acceleration at 2 ms (11 steps per period of the 45 Hz
//!   mode, period error 2.7%) was 6.9% high.
//! - **`dt = "auto"`** ([`auto_dt`]): the largest step of the 1–2–5 series with at least
//!   [`AUTO_STEPS`] steps per period of every mode that matters, a period error of at most
//!   (2π/40)²/12 = 0.21%; 2 ms on the paper case, 0.5 ms on the railway span.

use super::beam::Beam;
use super::system::{Crossing, Tmd};
use super::vehicle::{Forcing, Vehicle};
use crate::ModelError;

/// Fewest steps per period of the bridge's first mode or of a TMD.
pub const HARD_STEPS: f64 = 10.0;

/// Fewest steps per period of any mode that matters before a warning.
pub const SOFT_STEPS: f64 = 20.0;

/// Steps of a crossing beyond which it is warned as long (seconds per design).
pub const LONG_CROSSING_STEPS: f64 = 1e6;

/// Steps per period of the highest mode that matters that `dt = "auto"` keeps at least.
pub const AUTO_STEPS: f64 = 40.0;

/// What a mode's resolution affects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Output {
    /// d_max, DAF, strokes: the bridge's first mode, TMDs, vehicle modes.
    Deflection,
    /// The deck accelerations of a crossing with a cut-off.
    DeckAcceleration,
}

/// A mode that matters: its name, frequency (Hz) and which output it is part of.
#[derive(Debug, Clone)]
struct Mode {
    name: String,
    hz: f64,
    output: Output,
    /// Below [`HARD_STEPS`] steps per period an error, not a warning.
    hard: bool,
}

/// The modes that matter on `beam` under `vehicle` with deck accelerations up to
/// `cutoff_hz` (Hz; `None`: no deck acceleration is judged), TMDs aside.
fn crossing_modes(beam: &Beam, vehicle: &Vehicle, cutoff_hz: Option<f64>) -> Vec<Mode> {
    let tau = 2.0 * std::f64::consts::PI;
    let (omega, _) = beam.modes();
    let mut modes = vec![Mode {
        name: "the bridge's first mode".into(),
        hz: omega[0] / tau,
        output: Output::Deflection,
        hard: true,
    }];
    if let Some(cut) = cutoff_hz {
        // The same rule as the deck accelerations' filter (`Crossing::acceleration_modes`):
        // the modes up to the cut-off, at least one; the highest of them is the one to
        // resolve.
        let n = omega.iter().filter(|&&w| w <= tau * cut).count().max(1);
        modes.push(Mode {
            name: format!(
                "bridge mode {n}, the highest inside the deck-acceleration cut-off of {cut:.1} Hz"
            ),
            hz: omega[n - 1] / tau,
            output: Output::DeckAcceleration,
            hard: false,
        });
    }
    modes.extend(
        vehicle
            .frequencies_hz()
            .into_iter()
            .enumerate()
            .map(|(i, hz)| Mode {
                name: format!("vehicle mode {}", i + 1),
                hz,
                output: Output::Deflection,
                hard: false,
            }),
    );
    // A time-varying force drives the bridge at its own frequency.
    modes.extend(
        vehicle
            .axles
            .iter()
            .enumerate()
            .filter_map(|(i, a)| match a.forcing {
                Forcing::Constant => None,
                Forcing::Harmonic { frequency_hz, .. } => Some(Mode {
                    name: format!("the force of axle {}", i + 1),
                    hz: frequency_hz,
                    output: Output::Deflection,
                    hard: false,
                }),
            }),
    );
    modes
}

fn tmd_modes(tmds: &[Tmd]) -> impl Iterator<Item = Mode> + '_ {
    tmds.iter()
        .enumerate()
        .filter(|(_, t)| t.k > 0.0)
        .map(|(i, t)| Mode {
            name: format!("tmd[{i}]"),
            hz: (t.k / t.mass).sqrt() / (2.0 * std::f64::consts::PI),
            output: Output::Deflection,
            hard: true,
        })
}

/// The step `dt = "auto"` chooses (s) for `beam` under `vehicle` with deck accelerations
/// up to `cutoff_hz`: the largest of 1, 2 or 5 × 10ᵏ s with at least [`AUTO_STEPS`] steps
/// per period of every mode that matters, and a one-line account of it. TMDs are not
/// among them: a design's TMDs are tuned near a bridge mode that is, and each design is
/// still checked by [`check_time_step`].
pub fn auto_dt(beam: &Beam, vehicle: &Vehicle, cutoff_hz: Option<f64>) -> (f64, String) {
    let modes = crossing_modes(beam, vehicle, cutoff_hz);
    let top = modes
        .iter()
        .max_by(|a, b| a.hz.total_cmp(&b.hz))
        .expect("the bridge's first mode is always there");
    let dt = one_two_five_below(1.0 / (AUTO_STEPS * top.hz));
    let why = format!(
        "dt = auto: {dt} s, {:.1} steps per period of {} ({:.3} Hz), the highest mode that \
         matters (Newmark's period error {:.2}%)",
        1.0 / (top.hz * dt),
        top.name,
        top.hz,
        period_error(top.hz, dt) * 100.0
    );
    (dt, why)
}

/// The largest of 1, 2 or 5 × 10ᵏ that is at most `x` (> 0).
fn one_two_five_below(x: f64) -> f64 {
    let k = x.log10().floor() as i32;
    let decade = 10f64.powi(k);
    // `decade` may round above x by an ulp at exact powers of ten: take the lower decade.
    let decade = if decade > x { decade / 10.0 } else { decade };
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|&v| v <= x)
        .unwrap_or(decade)
}

/// Newmark's (average acceleration) relative period error at `hz` with step `dt`.
fn period_error(hz: f64, dt: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI * hz * dt;
    w * w / 12.0
}

/// The warning for a crossing of more than [`LONG_CROSSING_STEPS`] steps of `dt` (s),
/// with the time it will take.
fn long_crossing(steps: usize, dt: f64) -> Option<String> {
    (steps as f64 > LONG_CROSSING_STEPS).then(|| {
        format!(
            "the crossing has {:.2e} steps of dt = {dt:e} s: about {:.0} s per crossing and \
             design (1 µs a step), and {:.0} s for the static crossing of a vehicle on \
             tyres (0.1 ms a step)",
            steps as f64,
            steps as f64 * 1e-6,
            steps as f64 * 1e-4
        )
    })
}

/// Checks the crossing's Δt against the modes that matter: the bridge's first mode, the
/// vehicle's modes, the bridge modes inside the deck-acceleration cut-off (when the
/// crossing has one) and the TMDs `tmds` (those with k > 0). An error names `dt`; the
/// warnings (one line per output: d_max, deck acceleration) say which mode is coarsely
/// resolved and the period error to expect.
pub fn check_time_step(crossing: &Crossing, tmds: &[Tmd]) -> Result<Vec<String>, ModelError> {
    let dt = crossing.dt();
    let modes: Vec<Mode> = crossing_modes(
        crossing.beam(),
        crossing.vehicle(),
        crossing.acceleration_cutoff_hz(),
    )
    .into_iter()
    .chain(tmd_modes(tmds))
    .collect();
    for m in modes.iter().filter(|m| m.hard) {
        let steps = 1.0 / (m.hz * dt);
        if steps < HARD_STEPS {
            return Err(ModelError::param(
                "dt",
                format!(
                    "{dt} s gives {steps:.1} steps per period of {} ({:.3} Hz); \
                     at least {HARD_STEPS} are needed, so dt <= {:.2e} s",
                    m.name,
                    m.hz,
                    1.0 / (HARD_STEPS * m.hz)
                ),
            ));
        }
    }
    let mut warnings: Vec<String> = long_crossing(crossing.steps(), dt).into_iter().collect();
    for output in [Output::Deflection, Output::DeckAcceleration] {
        let Some(m) = modes
            .iter()
            .filter(|m| m.output == output)
            .max_by(|a, b| a.hz.total_cmp(&b.hz))
        else {
            continue;
        };
        let steps = 1.0 / (m.hz * dt);
        if steps >= SOFT_STEPS {
            continue;
        }
        let (what, scale) = match output {
            Output::Deflection => ("d_max", "a few times that"),
            Output::DeckAcceleration => ("the deck acceleration", "two to three times that"),
        };
        warnings.push(format!(
            "dt = {dt} s gives {steps:.1} steps per period of {} ({:.3} Hz): Newmark's \
             period error there is {:.1}%, and {what} may be off by {scale}; \
             dt <= {:.2e} s keeps {SOFT_STEPS} steps per period (or dt = \"auto\")",
            m.name,
            m.hz,
            period_error(m.hz, dt) * 100.0,
            1.0 / (SOFT_STEPS * m.hz)
        ));
    }
    Ok(warnings)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bridge::beam::{Basis, Beam, BeamParams, DampingModel, Modes};
    use crate::bridge::road::Road;
    use crate::bridge::train::Hslm;
    use crate::bridge::vehicle::Vehicle;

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
            at: 18,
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

    /// Above 10⁶ steps a crossing says how long it will take (a crossing that long costs
    /// seconds to build, so the rule is tested on the count).
    #[test]
    fn a_long_crossing_says_how_long_it_takes() {
        assert_eq!(long_crossing(1_000_000, 1e-6), None);
        assert_eq!(
            long_crossing(1_880_000, 5e-7).as_deref(),
            Some(
                "the crossing has 1.88e6 steps of dt = 5e-7 s: about 2 s per crossing \
                 and design (1 µs a step), and 188 s for the static crossing of a vehicle \
                 on tyres (0.1 ms a step)"
            )
        );
    }

    /// The 20 m railway span of `configs/rail-hslm-tmd.toml` (f₁ = 5.0 Hz, f₃ = 45 Hz).
    fn rail_span() -> Beam {
        BeamParams {
            spans: vec![20.0],
            elements_per_span: vec![40],
            youngs_modulus: 3.5e10,
            inertia: 0.695,
            area: 6.0,
            density: 2500.0,
            damping: DampingModel::Modal,
            damping_ratio: 0.01,
            basis: Basis::Modes(Modes::Lowest(3)),
            ..BeamParams::default()
        }
        .check()
        .unwrap()
    }

    fn hslm_a3() -> Vehicle {
        Vehicle::hslm(Hslm::A3)
    }

    fn rail(dt: f64) -> Crossing {
        let beam = rail_span();
        let cut = Crossing::en1991_acceleration_cutoff_hz(&beam);
        Crossing::new(beam, hslm_a3(), Road::Smooth, 110.0, dt)
            .unwrap()
            .with_acceleration_cutoff(Some(cut))
    }

    /// The deck acceleration of a railway bridge is made of every mode up to the
    /// cut-off: at 2 ms its 45 Hz third mode has 11.1 steps per period (the deck
    /// acceleration was 6.9% high there, with no word before this check); the warning
    /// names that mode, the period error (2.7%) and the output. At 1 ms (22 steps) no
    /// warning. Without a cut-off (road bridges) the rule does not apply.
    #[test]
    fn the_modes_inside_the_acceleration_cutoff_are_resolved() {
        let w = check_time_step(&rail(2e-3), &[]).unwrap();
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].starts_with(
                "dt = 0.002 s gives 11.1 steps per period of bridge mode 3, the highest \
                 inside the deck-acceleration cut-off of 45.0 Hz (45.007 Hz): Newmark's \
                 period error there is 2.7%, and the deck acceleration may be off"
            ),
            "{w:?}"
        );
        assert_eq!(
            check_time_step(&rail(1e-3), &[]).unwrap(),
            Vec::<String>::new()
        );
        let road = rail(2e-3).with_acceleration_cutoff(None);
        assert_eq!(check_time_step(&road, &[]).unwrap(), Vec::<String>::new());
    }

    /// `auto` keeps 40 steps per period of the highest mode that matters, on the 1–2–5
    /// series: 2 ms on the paper case (its highest mode that matters is the truck's 10.4
    /// Hz axle hop: 48 steps), 0.5 ms on the railway span (44 steps of its 45 Hz mode),
    /// and without the cut-off the railway span's highest mode is its first (a little above
    /// 5 Hz, so 40 steps need a little under 5 ms: 2 ms).
    #[test]
    fn auto_chooses_the_largest_step_that_resolves_every_mode_that_matters() {
        let (dt, why) = auto_dt(&Beam::paper(), &Vehicle::paper(), None);
        assert_eq!(dt, 2e-3, "{why}");
        assert!(why.starts_with("dt = auto: 0.002 s, 4"), "{why}");
        let beam = rail_span();
        let cut = Crossing::en1991_acceleration_cutoff_hz(&beam);
        let (dt, why) = auto_dt(&beam, &hslm_a3(), Some(cut));
        assert_eq!(dt, 5e-4, "{why}");
        assert!(
            why.contains("44.4 steps per period of bridge mode 3"),
            "{why}"
        );
        assert_eq!(auto_dt(&beam, &hslm_a3(), None).0, 2e-3);
        // Whatever `auto` chooses passes the check without a word.
        assert!(check_time_step(&rail(5e-4), &[]).unwrap().is_empty());
        for (x, want) in [
            (1.0, 1.0),
            (0.999, 0.5),
            (0.556e-3, 0.5e-3),
            (2.4e-3, 2e-3),
            (1e-3, 1e-3),
            (9.99e-5, 5e-5),
            (0.3, 0.2),
        ] {
            assert_eq!(one_two_five_below(x), want, "{x}");
        }
    }
}
