//! The TMD layout of `bridge-tmd`: its TMDs from a scenario, a `[[problem.tmd]]` list
//! (placed or not), a `[problem.spread]` or a `[problem.mass_budget]`, and the crossing
//! that scores a design.

use super::*;

/// The TMDs of a layout, the placed ones' candidates, and the spread or budget they come
/// from.
pub(super) type Layout = (Vec<TmdSpec>, Vec<Placement>, Option<Parameters>);

impl BridgeTmdConfig {
    /// The TMD layout of a problem whose nodes are fixed (the robust and multi-objective
    /// problems): a placed TMD is refused, naming its `node` or `nodes`.
    pub(super) fn specs(&self) -> Result<Vec<TmdSpec>, ConfigError> {
        let (specs, placements) = self.layout()?;
        if let Some(p) = placements.first() {
            let t = &self.tmd[p.tmd];
            let key = if t.nodes.is_some() { "nodes" } else { "node" };
            return Err(ConfigError::param(
                format!("tmd[{}].{key}", p.tmd),
                "a TMD placed by the optimiser works with the single-objective, \
                 deterministic bridge-tmd only (not with [problem.uncertainty] or `objectives`): \
                 give one node",
            ));
        }
        Ok(specs)
    }

    /// The TMD layout: every TMD (a placed one at its first candidate) and the placed
    /// ones' candidates, checked against the bridge.
    pub fn layout(&self) -> Result<(Vec<TmdSpec>, Vec<Placement>), ConfigError> {
        let (specs, placements, _) = self.layout_with_parameters()?;
        Ok((specs, placements))
    }

    /// [`BridgeTmdConfig::layout`] and the checked spread or mass budget behind it, from
    /// one check of the bridge.
    pub(super) fn layout_with_parameters(&self) -> Result<Layout, ConfigError> {
        if let Some(p) = self.parameters()? {
            return Ok((p.specs(), Vec::new(), Some(p)));
        }
        let (specs, placements) = match (self.scenario, self.tmd.is_empty()) {
            (Some(_), false) => {
                return Err(ConfigError::param(
                    "scenario",
                    "give either a scenario or a [[problem.tmd]] list, not both",
                ))
            }
            (s, true) => (scenario(s.unwrap_or(1))?, Vec::new()),
            (None, false) => {
                let placed = self
                    .tmd
                    .iter()
                    .any(|t| t.nodes.is_some() || matches!(t.node, Some(NodeChoice::Range(_))));
                let beam = if placed {
                    Some(self.bridge.check()?)
                } else {
                    None
                };
                let mut specs = Vec::with_capacity(self.tmd.len());
                let mut placements = Vec::new();
                for (i, t) in self.tmd.iter().enumerate() {
                    let node = match (&beam, t.node) {
                        (Some(beam), _) => {
                            match Placement::resolve(i, t.node, t.nodes.as_deref(), beam)? {
                                Some(p) => {
                                    let first = p.nodes[0];
                                    placements.push(p);
                                    first
                                }
                                None => fixed_node(i, t.node)?,
                            }
                        }
                        (None, node) => fixed_node(i, node)?,
                    };
                    specs.push(TmdSpec {
                        node,
                        mass: t.mass,
                        k_bounds: t.k_bounds,
                        c_bounds: t.c_bounds,
                    });
                }
                (specs, placements)
            }
        };
        Ok((specs, placements, None))
    }

    /// The checked `[problem.spread]` or `[problem.mass_budget]`, if given (alone:
    /// without a scenario, a TMD list or the other).
    pub fn parameters(&self) -> Result<Option<Parameters>, ConfigError> {
        let (key, given) = match (&self.spread, &self.mass_budget) {
            (None, None) => return Ok(None),
            (Some(_), Some(_)) => ("mass_budget", true),
            (Some(_), None) => ("spread", self.scenario.is_some() || !self.tmd.is_empty()),
            (None, Some(_)) => (
                "mass_budget",
                self.scenario.is_some() || !self.tmd.is_empty(),
            ),
        };
        if given {
            return Err(ConfigError::param(
                key,
                "give one of `scenario`, [[problem.tmd]], [problem.spread] or [problem.mass_budget]",
            ));
        }
        let beam = self.bridge.check()?;
        Ok(Some(match (&self.spread, &self.mass_budget) {
            (Some(s), _) => Parameters::Spread(s.check(&beam)?),
            (_, Some(b)) => Parameters::Budget(b.check(&beam)?),
            (None, None) => return Ok(None),
        }))
    }

    /// The crossing that scores design `x` (k (N/m), c (N·s/m) per TMD, as in `best_x`)
    /// as a [`SimulateConfig`]: the problem's speed, time step, bridge, vehicle and road
    /// with the designed TMDs. For a robust problem this is the nominal crossing (one
    /// road, the nominal bridge and speed), not its sample; for an envelope its first
    /// speed and first train. Errors name `x` when its
    /// length does not match the TMD layout (as `best_x`).
    pub fn design(&self, x: &[f64]) -> Result<SimulateConfig, ConfigError> {
        let (specs, placements, parameters) = self.layout_with_parameters()?;
        let values = parameters
            .as_ref()
            .map_or(2 * specs.len() + placements.len(), |p| p.bounds().len());
        if let Some(p) = parameters.as_ref().filter(|p| p.bounds().len() != x.len()) {
            let what = match p {
                Parameters::Spread(_) => "a spread's",
                Parameters::Budget(_) => "a mass budget's",
            };
            return Err(ConfigError::param(
                "best_x",
                format!(
                    "{what} design has {values} values ({}), got {}",
                    p.variable_names().join(", "),
                    x.len()
                ),
            ));
        }
        if x.len() != values {
            let placed = if placements.is_empty() {
                String::new()
            } else {
                format!(" and a node for each of the {} placed", placements.len())
            };
            return Err(ConfigError::param(
                "best_x",
                format!(
                    "the layout has {} TMDs, so a design has {values} values (k, c per TMD{placed}), got {}",
                    specs.len(),
                    x.len()
                ),
            ));
        }
        let fixed: Vec<usize> = specs.iter().map(|s| s.node).collect();
        let nodes = crate::bridge::placement::nodes_of(&fixed, &placements, x);
        // An envelope's nominal crossing: its first speed and first train.
        let speed = match &self.speeds {
            Some(s) => s.speeds("speeds")?[0],
            None => self.speed,
        };
        let vehicle = match self.trains.first() {
            Some(t) => self.train_vehicle(*t, 0)?,
            None => self.vehicle.clone(),
        };
        Ok(SimulateConfig {
            speed,
            dt: self.dt,
            contact: self.contact,
            bridge: self.bridge.clone(),
            vehicle,
            vehicles: self.vehicles.clone(),
            approach_m: self.approach_m,
            tail_s: self.tail_s,
            road: self.road.clone(),
            track: self.track.clone(),
            superposition: self.superposition,
            tmd: match parameters {
                Some(p) => p.tmds(x),
                None => specs
                    .iter()
                    .zip(x.chunks_exact(2))
                    .zip(nodes)
                    .map(|((s, kc), at)| Tmd {
                        at,
                        mass: s.mass,
                        k: kc[0],
                        c: kc[1],
                    })
                    .collect(),
            }
            .into_iter()
            .map(TmdConfig::from)
            .collect(),
        })
    }
}

/// The fixed node of `[[problem.tmd]]` `i` (`node` given as one node).
fn fixed_node(i: usize, node: Option<NodeChoice>) -> Result<usize, ConfigError> {
    match node {
        Some(NodeChoice::Node(n)) => Ok(n),
        _ => Err(ConfigError::param(
            format!("tmd[{i}].node"),
            crate::bridge::placement::MISSING_NODE,
        )),
    }
}
