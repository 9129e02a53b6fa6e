//! A TMD on a bridge node and its checks against the beam.

use super::super::beam::Beam;
use crate::validate::{non_negative, positive};
use crate::ModelError;

/// A TMD on a bridge hangs from the vertical DOF of node `at` (1-based).
pub use crate::tmd::Tmd;

/// Validates TMDs against a beam: node exists and is not a support, mass > 0, k, c >= 0.
/// Errors name `tmd[i].field`.
pub fn check_tmds(beam: &Beam, tmds: &[Tmd]) -> Result<(), ModelError> {
    for (i, t) in tmds.iter().enumerate() {
        check_tmd(beam, t).map_err(|e| e.under(&format!("tmd[{i}]")))?;
    }
    Ok(())
}

/// Validates one TMD against a beam; errors name the field (`node`, `mass`, `k`, `c`).
pub fn check_tmd(beam: &Beam, t: &Tmd) -> Result<(), ModelError> {
    if t.at == 0 || t.at > beam.nodes() {
        return Err(ModelError::param(
            "node",
            format!(
                "node {} does not exist; nodes are 1..={}",
                t.at,
                beam.nodes()
            ),
        ));
    }
    if beam.is_support(t.at) {
        return Err(ModelError::param(
            "node",
            format!("node {} is a support and does not move", t.at),
        ));
    }
    positive("mass", t.mass, "kg")?;
    non_negative("k", t.k, "N/m")?;
    non_negative("c", t.c, "N s/m")?;
    Ok(())
}
