//! Where a TMD hangs as a design variable: `node = { from, to }` or `nodes = [...]` in a
//! `[[problem.tmd]]` (docs/MODEL.md §6, placement).
//!
//! Each placed TMD adds one variable after all the `(k, c)` pairs, named
//! `tmd[i].node`, so a design is `(k₀, c₀, …, k_{n−1}, c_{n−1}, node variables…)` and the
//! pairs keep their places whether or not a TMD is placed. The candidates are the nodes
//! of the range or list that move (supports are left out of a range; a support named in
//! a list is an error). When the candidates are consecutive nodes the variable is the
//! node itself (`integer`); otherwise it is the index of the candidate in their list
//! (`categorical`; the details report the node as `tmd_nodes`).

use serde::{Deserialize, Serialize};
use tmdopt_algorithms::{Bounds, VariableType};

use super::model::beam::Beam;
use crate::error::ConfigError;
use crate::range::IndexRange;

/// The error of a TMD given neither `node` nor `nodes`.
pub const MISSING_NODE: &str = "missing: a node, `{ from, to }` or a `nodes` list";

/// `node` of a `[[problem.tmd]]`: one node, or a range to choose from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged, expecting = "a 1-based node, or { from, to }")]
pub enum NodeChoice {
    /// A fixed 1-based node.
    Node(usize),
    /// Any node of `from..=to` (1-based): a design variable.
    Range(IndexRange),
}

/// The nodes one TMD may take.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Placement {
    /// Index of the TMD in the layout.
    pub tmd: usize,
    /// Its candidate nodes (1-based, ascending, none a support), at least one.
    pub nodes: Vec<usize>,
}

impl Placement {
    /// The candidates of TMD `tmd` from its `node` (a range) or `nodes` (a list) against
    /// `beam`; errors name `tmd[i].node` or `tmd[i].nodes[j]`.
    pub fn resolve(
        tmd: usize,
        choice: Option<NodeChoice>,
        list: Option<&[usize]>,
        beam: &Beam,
    ) -> Result<Option<Self>, ConfigError> {
        Self::resolve_in(&format!("tmd[{tmd}]"), tmd, choice, list, beam)
    }

    /// [`Placement::resolve`] with errors under `field` (`field.node`, `field.nodes[j]`).
    pub fn resolve_in(
        field: &str,
        tmd: usize,
        choice: Option<NodeChoice>,
        list: Option<&[usize]>,
        beam: &Beam,
    ) -> Result<Option<Self>, ConfigError> {
        let exists = |n: usize| n >= 1 && n <= beam.nodes();
        let nodes = match (choice, list) {
            (Some(_), Some(_)) => {
                return Err(ConfigError::param(
                    format!("{field}.nodes"),
                    "give either `node` or `nodes`, not both",
                ))
            }
            (None, None) => return Err(ConfigError::param(format!("{field}.node"), MISSING_NODE)),
            (Some(NodeChoice::Node(_)), None) => return Ok(None),
            (Some(NodeChoice::Range(IndexRange { from, to })), None) => {
                if from > to || !exists(from) || !exists(to) {
                    return Err(ConfigError::param(
                        format!("{field}.node"),
                        format!(
                            "{{ from = {from}, to = {to} }} must be a range of nodes in 1..={}",
                            beam.nodes()
                        ),
                    ));
                }
                let nodes: Vec<usize> = (from..=to).filter(|&n| !beam.is_support(n)).collect();
                if nodes.is_empty() {
                    return Err(ConfigError::param(
                        format!("{field}.node"),
                        format!("every node of {from}..={to} is a support"),
                    ));
                }
                nodes
            }
            (None, Some(list)) => {
                if list.is_empty() {
                    return Err(ConfigError::param(
                        format!("{field}.nodes"),
                        "must list at least one node",
                    ));
                }
                for (j, &n) in list.iter().enumerate() {
                    if !exists(n) {
                        return Err(ConfigError::param(
                            format!("{field}.nodes[{j}]"),
                            format!("node {n} does not exist; nodes are 1..={}", beam.nodes()),
                        ));
                    }
                    if beam.is_support(n) {
                        return Err(ConfigError::param(
                            format!("{field}.nodes[{j}]"),
                            format!("node {n} is a support and does not move"),
                        ));
                    }
                    if list[..j].contains(&n) {
                        return Err(ConfigError::param(
                            format!("{field}.nodes[{j}]"),
                            format!("node {n} is listed twice"),
                        ));
                    }
                }
                let mut nodes = list.to_vec();
                nodes.sort_unstable();
                nodes
            }
        };
        Ok(Some(Self { tmd, nodes }))
    }

    /// Whether the candidates are consecutive nodes (the variable is then the node).
    pub fn consecutive(&self) -> bool {
        self.nodes.windows(2).all(|w| w[1] == w[0] + 1)
    }

    /// The variable's type: `integer` (the node) or `categorical` (the candidate's index).
    pub fn variable_type(&self) -> VariableType {
        if self.consecutive() {
            VariableType::Integer
        } else {
            VariableType::Categorical
        }
    }

    /// The variable's bounds: the first and last node, or `[0, candidates − 1]`.
    pub fn bounds(&self) -> Bounds {
        let (lo, hi) = if self.consecutive() {
            (self.nodes[0], self.nodes[self.nodes.len() - 1])
        } else {
            (0, self.nodes.len() - 1)
        };
        Bounds {
            lower: lo as f64,
            upper: hi as f64,
        }
    }

    /// The node of variable value `v` (rounded to the nearest candidate's value).
    pub fn node_at(&self, v: f64) -> usize {
        let v = whole_value(v, &self.bounds());
        if self.consecutive() {
            v as usize
        } else {
            self.nodes[v as usize]
        }
    }

    /// The variable value of `node` (one of the candidates).
    pub fn value_of(&self, node: usize) -> f64 {
        if self.consecutive() {
            node as f64
        } else {
            self.nodes.iter().position(|&n| n == node).unwrap_or(0) as f64
        }
    }
}

/// `v` as a whole value of `bounds`: rounded and clamped into them, the lower bound for
/// a value that is not finite (the value a discrete variable's design means).
pub fn whole_value(v: f64, bounds: &Bounds) -> f64 {
    if v.is_finite() {
        bounds.clamp(v.round())
    } else {
        bounds.lower
    }
}

/// The node of every TMD of design `x` for a layout of `fixed` nodes (one per TMD) and
/// `placements` (their variables after the `2 n` values of k and c).
pub fn nodes_of(fixed: &[usize], placements: &[Placement], x: &[f64]) -> Vec<usize> {
    let mut nodes = fixed.to_vec();
    let first = 2 * fixed.len();
    for (j, p) in placements.iter().enumerate() {
        if let Some(&v) = x.get(first + j) {
            nodes[p.tmd] = p.node_at(v);
        }
    }
    nodes
}

/// The names of the node variables, `tmd[i].node`, in their order.
pub fn variable_names(placements: &[Placement]) -> Vec<String> {
    placements
        .iter()
        .map(|p| format!("tmd[{}].node", p.tmd))
        .collect()
}

#[cfg(test)]
mod tests;
