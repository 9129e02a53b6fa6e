//! How tyres meet the surface: bilateral (the paper's model) or unilateral, with the
//! active-set sweep that finds, per time step, which tyres are on the surface.

use serde::{Deserialize, Serialize};

use crate::ModelError;

/// How a tyre meets the surface (config key `contact`: `"bilateral"` or `"unilateral"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Contact {
    /// The tyre stays on the surface and its force may go negative (tension): the paper's
    /// model (docs/MODEL.md §5), the default.
    #[default]
    Bilateral,
    /// The tyre carries no tension: while its force would be negative it is off the
    /// surface (no spring, damper or static load on the bridge; its vehicle DOF carries
    /// the unbalanced weight −P_i), and it lands when its spring–damper would push again.
    Unilateral,
}

/// Active-set sweeps that flip every violated tyre at once before the least-index rule.
pub(crate) const FULL_SWEEPS: usize = 4;

/// Most re-solves of one time step before the contact iteration gives up.
pub(crate) const MAX_CONTACT_SWEEPS: usize = 64;

/// One sweep of the unilateral active set from the tyre forces at t_{n+1} (N; for a
/// lifted tyre the would-be force of its spring–damper): a tyre on the surface (`on`)
/// with a negative force lifts, a lifted tyre with a positive would-be force lands. With
/// `single`, only the first violated tyre flips (Murty's least-index rule). Returns
/// whether anything flipped.
pub(crate) fn contact_sweep(force: &[f64], on: &mut [bool], single: bool) -> bool {
    let mut changed = false;
    for (o, &f) in on.iter_mut().zip(force) {
        if (*o && f < 0.0) || (!*o && f > 0.0) {
            *o = !*o;
            changed = true;
            if single {
                break;
            }
        }
    }
    changed
}

/// The error of a contact iteration that did not settle at `step`.
pub(crate) fn contact_unsettled(step: usize, dt: f64) -> ModelError {
    ModelError::failed(format!(
        "contact: unilateral contact: the set of tyres on the surface did not settle within \
         {MAX_CONTACT_SWEEPS} re-solves at step {step} (t = {:.6} s); try a smaller dt",
        step as f64 * dt
    ))
}
