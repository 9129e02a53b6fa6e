//! The TMDs of a `bridge-tmd` layout before their design: where each hangs, its mass and
//! the search box of its stiffness and damping, and the case study's layouts.

use super::spread::Spread;
use crate::error::ConfigError;

/// One TMD to design: where it hangs, its mass and the search box of (k, c).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TmdSpec {
    /// 1-based node.
    pub node: usize,
    /// Mass (kg).
    pub mass: f64,
    /// Stiffness bounds (N/m).
    pub k_bounds: [f64; 2],
    /// Damping bounds (N·s/m).
    pub c_bounds: [f64; 2],
}

impl TmdSpec {
    /// The layout of a spread for [`super::objective::BridgeTmd::new`]: every TMD at its node with an equal
    /// share of the mass (the bounds of k and c are unused: the spread's replace them in
    /// [`super::objective::BridgeTmd::with_spread`]).
    pub fn of_spread(s: &Spread) -> Vec<TmdSpec> {
        let share = s.total_mass / s.count() as f64;
        s.nodes
            .iter()
            .map(|&node| TmdSpec {
                node,
                mass: share,
                k_bounds: [0.0, 0.0],
                c_bounds: [0.0, 0.0],
            })
            .collect()
    }
}

/// The case study's TMD layouts (docs/MODEL.md §4): 3% of the bridge mass in 1, 2 or 3 TMDs.
pub fn scenario(n: u32) -> Result<Vec<TmdSpec>, ConfigError> {
    let t = |node, mass, k: f64, c: f64| TmdSpec {
        node,
        mass,
        k_bounds: [0.0, k],
        c_bounds: [0.0, c],
    };
    match n {
        1 => Ok(vec![t(18, 4498.2, 3e8, 3e5)]),
        2 => Ok(vec![
            t(15, 2249.1, 1.5e8, 1.5e5),
            t(21, 2249.1, 1.5e8, 1.5e5),
        ]),
        3 => Ok(vec![
            t(15, 1499.4, 1e8, 1e5),
            t(18, 1499.4, 1e8, 1e5),
            t(21, 1499.4, 1e8, 1e5),
        ]),
        other => Err(ConfigError::param(
            "scenario",
            format!("must be 1, 2 or 3, got {other}"),
        )),
    }
}
