//! How many TMDs, where, and how to split a mass budget: `[problem.mass_budget]` of
//! `bridge-tmd` (docs/MODEL.md §6, mass budget).
//!
//! Up to `n_max` TMDs share a total mass `M`. Each TMD `i` is designed by its frequency
//! ratio `f_i` (to the bridge's first frequency ω₁), its damping ratio `ζ_i` and, with
//! more than one TMD possible, a mass share `w_i`; with candidate nodes, by its node; and
//! with `count = { from, to }`, the number `n` of TMDs in use is an integer variable.
//! The first `n` TMDs are built:
//!
//! - mass `m_i = M·w_i / Σ_{j<n} w_j`, so the masses in use always sum to `M`;
//! - stiffness `k_i = m_i·(f_i ω₁)²` and damping `c_i = 2 ζ_i m_i f_i ω₁`.
//!
//! The variables of the TMDs beyond `n` are not used by the design (a conditional
//! variable, the usual fixed-length coding of a variable number of components): they
//! keep their place so that every design has the same length. Tuning by `(f, ζ)` rather
//! than `(k, c)` keeps the search box the same whatever a TMD's share of the mass.
//!
//! The design is `(f₀, ζ₀[, w₀], f₁, ζ₁[, w₁], …, [node₀, node₁, …,] [n])`.

use serde::{Deserialize, Serialize};
use tmdopt_algorithms::{Bounds, VariableType};

use super::model::beam::Beam;
use super::model::classical::{antinode_design, Method};
use super::model::system::Tmd;
use super::placement::{whole_value, NodeChoice, Placement};
use super::spread::bounds_within;
use super::tmd_spec::TmdSpec;
use crate::error::ConfigError;
use crate::range::IndexRange;

/// The most TMDs a budget may share (a bound on the design's length, not a physical one).
pub const MAX_COUNT: usize = 50;

/// `count` of a `[problem.mass_budget]`: a number of TMDs, or a range to choose from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged, expecting = "a number of TMDs, or { from, to }")]
pub enum CountChoice {
    /// Exactly this many TMDs.
    Count(usize),
    /// Any number of `from..=to`: a design variable.
    Range(IndexRange),
}

/// `[problem.mass_budget]`: up to `count` TMDs sharing `total_mass`, each designed by its
/// frequency ratio, damping ratio and mass share (and node).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassBudgetConfig {
    /// Total mass of the TMDs in use (kg).
    pub total_mass: f64,
    /// The number of TMDs, or `{ from, to }` (a design variable).
    pub count: CountChoice,
    /// The 1-based node every TMD hangs at, or `{ from, to }`: each TMD's node is a
    /// design variable over the moving nodes of the range; or
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<NodeChoice>,
    /// the candidate nodes of every TMD (a design variable).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nodes: Option<Vec<usize>>,
    /// `[min, max]` frequency ratio of every TMD to the bridge's first frequency.
    /// Defaults to [0.7, 1.3].
    #[serde(default = "default_ratio")]
    pub frequency_ratio_bounds: [f64; 2],
    /// `[min, max]` damping ratio of every TMD. Defaults to [0, 0.3].
    #[serde(default = "default_damping")]
    pub damping_ratio_bounds: [f64; 2],
    /// `[min, max]` mass share weight of every TMD (its mass is `M·w_i/Σw`), with
    /// `min > 0`: `max/min` bounds the ratio of two TMDs' masses. Defaults to [0.1, 1].
    #[serde(default = "default_share")]
    pub mass_share_bounds: [f64; 2],
}

fn default_ratio() -> [f64; 2] {
    [0.7, 1.3]
}
fn default_damping() -> [f64; 2] {
    [0.0, 0.3]
}
fn default_share() -> [f64; 2] {
    [0.1, 1.0]
}

/// A checked mass budget: the TMDs of a design of its variables.
#[derive(Debug, Clone, PartialEq)]
pub struct Budget {
    /// Total mass (kg).
    pub total_mass: f64,
    /// The fewest and the most TMDs.
    pub count: [usize; 2],
    /// The node of every TMD when it is fixed.
    pub node: usize,
    /// The candidate nodes of every TMD when its node is a design variable.
    pub candidates: Option<Placement>,
    /// The bridge's first circular frequency ω₁ (rad/s).
    pub omega1: f64,
    /// Bounds of every variable, in the design's order.
    pub bounds: Vec<Bounds>,
}

impl MassBudgetConfig {
    /// Validates the budget against `beam`; errors name the field (`mass_budget.count`,
    /// `mass_budget.node`, …).
    pub fn check(&self, beam: &Beam) -> Result<Budget, ConfigError> {
        let field = |k: &str| format!("mass_budget.{k}");
        if !(self.total_mass.is_finite() && self.total_mass > 0.0) {
            return Err(ConfigError::param(
                field("total_mass"),
                format!("must be a positive mass (kg), got {}", self.total_mass),
            ));
        }
        let count = match self.count {
            CountChoice::Count(n) => [n, n],
            CountChoice::Range(r) => [r.from, r.to],
        };
        if count[0] < 1 || count[0] > count[1] || count[1] > MAX_COUNT {
            let given = match self.count {
                CountChoice::Count(n) => n.to_string(),
                CountChoice::Range(r) => format!("{{ from = {}, to = {} }}", r.from, r.to),
            };
            return Err(ConfigError::param(
                field("count"),
                format!(
                    "must be a number of TMDs, or a range of them, in 1..={MAX_COUNT}, got {given}"
                ),
            ));
        }
        let (node, candidates) = match (self.node, self.nodes.as_deref()) {
            (Some(NodeChoice::Node(n)), None) => (n, None),
            (choice, list) => match Placement::resolve_in("mass_budget", 0, choice, list, beam)? {
                Some(p) => (p.nodes[0], Some(p)),
                None => (self.node_or(beam), None),
            },
        };
        if candidates.is_none() && !(1..=beam.nodes()).contains(&node) {
            return Err(ConfigError::param(
                field("node"),
                format!("node {node} does not exist; nodes are 1..={}", beam.nodes()),
            ));
        }
        if candidates.is_none() && beam.is_support(node) {
            return Err(ConfigError::param(
                field("node"),
                format!("node {node} is a support and does not move"),
            ));
        }
        let ratio = bounds_within(
            &field("frequency_ratio_bounds"),
            self.frequency_ratio_bounds,
            0.0,
            10.0,
            true,
        )?;
        let damping = bounds_within(
            &field("damping_ratio_bounds"),
            self.damping_ratio_bounds,
            0.0,
            10.0,
            false,
        )?;
        let share = bounds_within(
            &field("mass_share_bounds"),
            self.mass_share_bounds,
            0.0,
            1e6,
            true,
        )?;
        let shares = count[1] > 1;
        let mut bounds = Vec::new();
        for _ in 0..count[1] {
            bounds.extend([ratio, damping]);
            if shares {
                bounds.push(share);
            }
        }
        if let Some(p) = &candidates {
            bounds.extend(std::iter::repeat(p.bounds()).take(count[1]));
        }
        if count[0] < count[1] {
            bounds.push(Bounds {
                lower: count[0] as f64,
                upper: count[1] as f64,
            });
        }
        Ok(Budget {
            total_mass: self.total_mass,
            count,
            node,
            candidates,
            omega1: beam.omega1(),
            bounds,
        })
    }
}

impl MassBudgetConfig {
    /// A fixed `node` (the arm [`Placement::resolve_in`] leaves to the caller), else the
    /// first interior node.
    fn node_or(&self, beam: &Beam) -> usize {
        match self.node {
            Some(NodeChoice::Node(n)) => n,
            _ => 2.min(beam.nodes()),
        }
    }
}

impl Budget {
    /// The most TMDs.
    pub fn max_count(&self) -> usize {
        self.count[1]
    }

    /// Whether the TMDs have mass shares (more than one TMD possible).
    fn shares(&self) -> bool {
        self.count[1] > 1
    }

    /// Variables per TMD: f, ζ and (with shares) w.
    fn per_tmd(&self) -> usize {
        2 + usize::from(self.shares())
    }

    /// The number of TMDs of design `x`.
    pub fn count_at(&self, x: &[f64]) -> usize {
        if self.count[0] == self.count[1] {
            return self.count[0];
        }
        let b = self.bounds[self.bounds.len() - 1];
        let v = x.get(self.bounds.len() - 1).copied().unwrap_or(b.lower);
        whole_value(v, &b) as usize
    }

    /// The node of TMD `i` of design `x`.
    fn node_at(&self, x: &[f64], i: usize) -> usize {
        match &self.candidates {
            Some(p) => p.node_at(x[self.per_tmd() * self.count[1] + i]),
            None => self.node,
        }
    }

    /// The TMDs of design `x` (the first [`Budget::count_at`] of them).
    pub fn tmds(&self, x: &[f64]) -> Vec<Tmd> {
        let n = self.count_at(x);
        let per = self.per_tmd();
        let share = |i: usize| if self.shares() { x[per * i + 2] } else { 1.0 };
        let total: f64 = (0..n).map(share).sum();
        (0..n)
            .map(|i| {
                let mass = self.total_mass * share(i) / total;
                let omega = x[per * i] * self.omega1;
                Tmd {
                    at: self.node_at(x, i),
                    mass,
                    k: mass * omega * omega,
                    c: 2.0 * x[per * i + 1] * mass * omega,
                }
            })
            .collect()
    }

    /// The layout for [`super::objective::BridgeTmd::new`]: every possible TMD at its
    /// first node with an equal share of the mass (the bounds of k and c are unused).
    pub fn specs(&self) -> Vec<TmdSpec> {
        let share = self.total_mass / self.count[1] as f64;
        (0..self.count[1])
            .map(|_| TmdSpec {
                node: self.node,
                mass: share,
                k_bounds: [0.0, 0.0],
                c_bounds: [0.0, 0.0],
            })
            .collect()
    }

    /// Whether every design has the same TMD nodes (a fixed node and count).
    pub fn fixed_nodes(&self) -> bool {
        self.candidates.is_none() && self.count[0] == self.count[1]
    }

    /// The classical seed: the fewest TMDs, all with the design of `method` for one TMD of
    /// the total mass at the candidate where the first mode moves most, in equal shares
    /// (so they act as that one TMD), clamped into the bounds.
    pub fn classical(&self, beam: &Beam, method: Method) -> Result<Vec<f64>, ConfigError> {
        let nodes = self
            .candidates
            .as_ref()
            .map_or_else(|| vec![self.node], |p| p.nodes.clone());
        let d = antinode_design(beam, method, self.total_mass, &nodes).ok_or_else(|| {
            ConfigError::param(
                "mass_budget.node",
                "no candidate node moves in the first mode",
            )
        })?;
        let mut x = Vec::with_capacity(self.bounds.len());
        for _ in 0..self.count[1] {
            x.extend([d.f, d.zeta]);
            if self.shares() {
                x.push(1.0);
            }
        }
        if let Some(p) = &self.candidates {
            x.extend(std::iter::repeat(p.value_of(d.node)).take(self.count[1]));
        }
        if self.count[0] < self.count[1] {
            x.push(self.count[0] as f64);
        }
        for (v, b) in x.iter_mut().zip(&self.bounds) {
            *v = b.clamp(*v);
        }
        Ok(x)
    }

    /// Names of the variables, in the design's order.
    pub fn variable_names(&self) -> Vec<String> {
        let mut names = Vec::with_capacity(self.bounds.len());
        for i in 0..self.count[1] {
            names.push(format!("tmd[{i}].frequency_ratio"));
            names.push(format!("tmd[{i}].damping_ratio"));
            if self.shares() {
                names.push(format!("tmd[{i}].mass_share"));
            }
        }
        if self.candidates.is_some() {
            names.extend((0..self.count[1]).map(|i| format!("tmd[{i}].node")));
        }
        if self.count[0] < self.count[1] {
            names.push("mass_budget.count".into());
        }
        names
    }

    /// Types of the variables: the nodes as a placement's, the count an integer.
    pub fn variable_types(&self) -> Vec<VariableType> {
        let mut types = vec![VariableType::Continuous; self.per_tmd() * self.count[1]];
        if let Some(p) = &self.candidates {
            types.extend(std::iter::repeat(p.variable_type()).take(self.count[1]));
        }
        if self.count[0] < self.count[1] {
            types.push(VariableType::Integer);
        }
        types
    }
}

#[cfg(test)]
mod tests;
