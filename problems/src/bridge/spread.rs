//! Multiple TMDs with a frequency spread: `[problem.spread]` of `bridge-tmd`
//! (docs/MODEL.md §6, multiple TMDs).
//!
//! `n` TMDs of total mass `M` are described by four numbers instead of `2 n`: a centre
//! frequency ratio `r` (to the bridge's first frequency ω₁), a bandwidth `β`, one damping
//! ratio `ζ` and, optionally, a mass slope `s`. With `u_j = 2 j/(n − 1) − 1` spread
//! evenly over `[−1, 1]` (`u = 0` for one TMD), TMD `j` has
//!
//! - frequency `ω_j = r·ω₁·(1 + β·u_j/2)`, so the frequencies run from `r·ω₁·(1 − β/2)`
//!   to `r·ω₁·(1 + β/2)` and `β = (ω_max − ω_min)/(r·ω₁)`;
//! - mass `m_j = (M/n)·(1 + s·u_j)` (`s = 0`, equal masses, unless the mass distribution
//!   is designed); the `u_j` sum to zero, so the masses sum to `M` for any `s`;
//! - stiffness `k_j = m_j·ω_j²` and damping `c_j = 2 ζ m_j ω_j`.
//!
//! This is the parameterisation of Xu & Igusa (1992) and Yamaguchi & Harnpornchai (1993):
//! evenly spaced frequencies about a centre, one damping ratio, a mass distribution; its
//! point is robustness against detuning (a band of frequencies keeps some TMDs near the
//! structure's frequency when either drifts). With `β = 0` the `n` TMDs move as one of
//! mass `M` (the check in the tests).

use serde::{Deserialize, Serialize};
use tmdopt_algorithms::Bounds;

use super::model::beam::Beam;
use super::model::classical::{antinode_design, Method};
use super::model::system::Tmd;
use crate::error::ConfigError;

/// How the total mass is split between the TMDs of a spread.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MassDistribution {
    /// Equal masses `M/n`.
    #[default]
    Uniform,
    /// A linear distribution whose slope `s` (`mass_slope_bounds`) is a design variable.
    Designed,
}

/// `[problem.spread]`: `count` TMDs with a frequency spread, designed by their centre
/// frequency ratio, bandwidth, damping ratio (and mass slope).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpreadConfig {
    /// Number of TMDs (at least 2).
    pub count: usize,
    /// The 1-based node every TMD hangs at, or
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// one node per TMD, in the order of their frequencies (lowest first).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nodes: Option<Vec<usize>>,
    /// Total mass of the TMDs (kg).
    pub total_mass: f64,
    /// `[min, max]` centre frequency / the bridge's first frequency. Defaults to
    /// [0.7, 1.3].
    #[serde(default = "default_ratio")]
    pub frequency_ratio_bounds: [f64; 2],
    /// `[min, max]` bandwidth β = (ω_max − ω_min)/ω_centre, below 2. Defaults to [0, 0.4].
    #[serde(default = "default_bandwidth")]
    pub bandwidth_bounds: [f64; 2],
    /// `[min, max]` damping ratio of every TMD. Defaults to [0, 0.3].
    #[serde(default = "default_damping")]
    pub damping_ratio_bounds: [f64; 2],
    /// `uniform` (default, equal masses) or `designed` (a mass slope variable).
    #[serde(default)]
    pub mass_distribution: MassDistribution,
    /// `[min, max]` mass slope s for `designed`, within (−1, 1). Defaults to [−0.8, 0.8].
    #[serde(default = "default_slope")]
    pub mass_slope_bounds: [f64; 2],
}

fn default_ratio() -> [f64; 2] {
    [0.7, 1.3]
}
fn default_bandwidth() -> [f64; 2] {
    [0.0, 0.4]
}
fn default_damping() -> [f64; 2] {
    [0.0, 0.3]
}
fn default_slope() -> [f64; 2] {
    [-0.8, 0.8]
}

/// A checked spread: the TMDs of a design of its variables.
#[derive(Debug, Clone, PartialEq)]
pub struct Spread {
    /// Node of every TMD (1-based), lowest frequency first.
    pub nodes: Vec<usize>,
    /// Total mass (kg).
    pub total_mass: f64,
    /// The bridge's first circular frequency ω₁ (rad/s).
    pub omega1: f64,
    /// Bounds of (r, β, ζ[, s]).
    pub bounds: Vec<Bounds>,
}

impl SpreadConfig {
    /// Validates the spread for `beam`; errors name the field (`spread.count`,
    /// `spread.node`, …).
    pub fn check(&self, beam: &Beam) -> Result<Spread, ConfigError> {
        let (nodes, omega1) = (beam.nodes(), beam.omega1());
        let field = |k: &str| format!("spread.{k}");
        if self.count < 2 {
            return Err(ConfigError::param(
                field("count"),
                format!(
                    "must be at least 2 (one TMD is a [[problem.tmd]]: its bandwidth would do nothing), got {}",
                    self.count
                ),
            ));
        }
        let nodes_of = match (self.node, &self.nodes) {
            (Some(_), Some(_)) => {
                return Err(ConfigError::param(
                    field("nodes"),
                    "give either `node` (all TMDs at one node) or `nodes`, not both",
                ))
            }
            (None, None) => {
                return Err(ConfigError::param(
                    field("node"),
                    "missing: the node of the TMDs, or `nodes` (one per TMD)",
                ))
            }
            (Some(n), None) => vec![n; self.count],
            (None, Some(list)) => {
                if list.len() != self.count {
                    return Err(ConfigError::param(
                        field("nodes"),
                        format!("lists {} nodes for {} TMDs", list.len(), self.count),
                    ));
                }
                list.clone()
            }
        };
        if let Some(n) = nodes_of.iter().find(|&&n| n < 1 || n > nodes) {
            return Err(ConfigError::param(
                field(if self.node.is_some() { "node" } else { "nodes" }),
                format!("node {n} does not exist; nodes are 1..={nodes}"),
            ));
        }
        if let Some(n) = nodes_of.iter().find(|&&n| beam.is_support(n)) {
            return Err(ConfigError::param(
                field(if self.node.is_some() { "node" } else { "nodes" }),
                format!("node {n} is a support and does not move"),
            ));
        }
        if !(self.total_mass.is_finite() && self.total_mass > 0.0) {
            return Err(ConfigError::param(
                field("total_mass"),
                format!("must be a positive mass (kg), got {}", self.total_mass),
            ));
        }
        let range = |key: &str, b: [f64; 2], min: f64, max: f64, open: bool| {
            bounds_within(&field(key), b, min, max, open)
        };
        let mut bounds = vec![
            range(
                "frequency_ratio_bounds",
                self.frequency_ratio_bounds,
                0.0,
                10.0,
                true,
            )?,
            // β < 2 keeps the lowest frequency positive.
            range("bandwidth_bounds", self.bandwidth_bounds, 0.0, 1.99, false)?,
            range(
                "damping_ratio_bounds",
                self.damping_ratio_bounds,
                0.0,
                10.0,
                false,
            )?,
        ];
        if self.mass_distribution == MassDistribution::Designed {
            // |s| < 1 keeps every mass positive.
            bounds.push(range(
                "mass_slope_bounds",
                self.mass_slope_bounds,
                -0.99,
                0.99,
                false,
            )?);
        } else if self.mass_slope_bounds != default_slope() {
            return Err(ConfigError::param(
                field("mass_slope_bounds"),
                "only with mass_distribution = \"designed\"",
            ));
        }
        Ok(Spread {
            nodes: nodes_of,
            total_mass: self.total_mass,
            omega1,
            bounds,
        })
    }
}

/// `[lo, hi]` of field `field` as bounds within `[min, max]` (`(min, max]` if `open`),
/// finite and ordered; the error names the field and the values.
pub(super) fn bounds_within(
    field: &str,
    [lo, hi]: [f64; 2],
    min: f64,
    max: f64,
    open: bool,
) -> Result<Bounds, ConfigError> {
    let inside = |v: f64| v.is_finite() && v >= min && v <= max && !(open && v == min);
    if !(inside(lo) && inside(hi)) || lo > hi {
        let low = if open { "(" } else { "[" };
        return Err(ConfigError::param(
            field,
            format!("must be [min, max] within {low}{min}, {max}], got [{lo}, {hi}]"),
        ));
    }
    Ok(Bounds {
        lower: lo,
        upper: hi,
    })
}

impl Spread {
    /// Number of TMDs.
    pub fn count(&self) -> usize {
        self.nodes.len()
    }

    /// `u_j` of TMD `j`: evenly over [−1, 1], 0 for one TMD.
    fn position(&self, j: usize) -> f64 {
        let n = self.count();
        if n == 1 {
            0.0
        } else {
            2.0 * j as f64 / (n - 1) as f64 - 1.0
        }
    }

    /// The TMDs of design `x = (r, β, ζ[, s])`.
    pub fn tmds(&self, x: &[f64]) -> Vec<Tmd> {
        let (r, beta, zeta) = (x[0], x[1], x[2]);
        let s = x.get(3).copied().unwrap_or(0.0);
        let share = self.total_mass / self.count() as f64;
        (0..self.count())
            .map(|j| {
                let u = self.position(j);
                let mass = share * (1.0 + s * u);
                let omega = r * self.omega1 * (1.0 + 0.5 * beta * u);
                Tmd {
                    at: self.nodes[j],
                    mass,
                    k: mass * omega * omega,
                    c: 2.0 * zeta * mass * omega,
                }
            })
            .collect()
    }

    /// The design of one TMD of the total mass with frequency ratio `f` and damping ratio
    /// `zeta` as a spread of no bandwidth (equal masses), clamped into the bounds.
    pub fn single(&self, f: f64, zeta: f64) -> Vec<f64> {
        let mut x = vec![f, 0.0, zeta, 0.0];
        x.truncate(self.bounds.len());
        x.iter_mut()
            .zip(&self.bounds)
            .for_each(|(v, b)| *v = b.clamp(*v));
        x
    }

    /// The classical seed: one TMD of the total mass designed by `method` at the
    /// spread's node where the first mode moves most (the smallest modal mass), as a
    /// spread of no bandwidth.
    pub fn classical(&self, beam: &Beam, method: Method) -> Result<Vec<f64>, ConfigError> {
        let d = antinode_design(beam, method, self.total_mass, &self.nodes).ok_or_else(|| {
            ConfigError::param(
                "spread.node",
                "no node of the spread moves in the first mode",
            )
        })?;
        Ok(self.single(d.f, d.zeta))
    }

    /// Names of the variables.
    pub fn variable_names(&self) -> Vec<String> {
        [
            "spread.frequency_ratio",
            "spread.bandwidth",
            "spread.damping_ratio",
            "spread.mass_slope",
        ][..self.bounds.len()]
            .iter()
            .map(|s| s.to_string())
            .collect()
    }
}

#[cfg(test)]
mod tests;
