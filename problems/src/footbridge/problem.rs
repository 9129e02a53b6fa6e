//! `footbridge-tmd`: TMDs on a footbridge (vertical or lateral, on any node) designed
//! against the crowd check. Per TMD the design variables are its frequency ratio to a
//! mode of the empty deck (`tmd[i].mode`, default 1, of its direction) and its damping
//! ratio, and its mass when `mass_bounds` is given; the cost is the largest peak
//! acceleration (m/s²) over the required traffic classes, directions, modes and
//! harmonics; with `objectives = ["tmd-mass", "acceleration"]` the mass–acceleration
//! front for NSGA-II. Microseconds per design (one modal frequency sweep per case).

use serde::{Deserialize, Serialize};
use tmdopt_algorithms::{
    Bounds, EvalError, MultiValue, Objective, Problem, Report, SingleObjective, VariableType,
};
use tmdopt_structures::footbridge::crowd::{CrowdResult, DeckTmd, PreparedCheck};
use tmdopt_structures::footbridge::guidelines::{ComfortClass, Direction};
use tmdopt_structures::tmd::{den_hartog, Tmd};

use super::config::{FootbridgeConfig, PedestriansConfig, SimulateFootbridgeConfig};
use super::limits::{FootLimit, FootLimitsConfig};
use crate::bridge::placement::{NodeChoice, Placement, MISSING_NODE};
use crate::build::{BuildContext, ProblemConfig};
use crate::error::ConfigError;
use crate::front::{refuse_repeats, Front, FrontObjective, FrontSource};

/// `[[problem.tmd]]`: a TMD to design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignTmdConfig {
    /// 1-based node, or `{ from, to }`: any node of the range that moves in the TMD's
    /// mode (a design variable `tmd[i].node`, after all the others).
    pub node: NodeChoice,
    /// `vertical` (default) or `lateral`.
    #[serde(default = "vertical")]
    pub direction: Direction,
    /// The mode of its direction (1 = lowest, empty deck) its frequency ratio refers to.
    #[serde(default = "one")]
    pub mode: usize,
    /// Mass (kg). Unset: `mass_ratio` of the mode's modal mass at the node.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// Mass over the mode's modal mass at the node. Defaults to 0.02.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_ratio: Option<f64>,
    /// Bounds of the mass (kg): the mass is then a design variable.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_bounds: Option<[f64; 2]>,
    /// Bounds of the frequency ratio f_TMD / f_mode. Defaults to [0.8, 1.2].
    #[serde(default = "frequency_bounds")]
    pub frequency_ratio_bounds: [f64; 2],
    /// Bounds of the damping ratio. Defaults to [0.0, 0.3].
    #[serde(default = "damping_bounds")]
    pub damping_ratio_bounds: [f64; 2],
}

fn vertical() -> Direction {
    Direction::Vertical
}
fn one() -> usize {
    1
}
fn frequency_bounds() -> [f64; 2] {
    [0.8, 1.2]
}
fn damping_bounds() -> [f64; 2] {
    [0.0, 0.3]
}

/// The single cost of `footbridge-tmd`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CostKind {
    /// The largest acceleration of the cases (m/s²).
    #[default]
    Acceleration,
    /// The largest acceleration over its direction's CL1 limit (–): vertical and lateral
    /// cases weighed by their comfort limits (1 is the edge of CL1).
    Utilisation,
    /// The TMDs' total mass (kg): the lightest design that meets `[problem.constraints]`
    /// (which must then limit the response, and a TMD's mass must be a variable).
    TmdMass,
}

/// An objective of the footbridge's front.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FootbridgeObjective {
    /// The largest crowd acceleration (m/s²).
    Acceleration,
    /// The TMDs' total mass (kg).
    TmdMass,
}

impl FrontObjective for FootbridgeObjective {
    fn output_name(self) -> &'static str {
        match self {
            FootbridgeObjective::Acceleration => "acceleration_m_s2",
            FootbridgeObjective::TmdMass => "tmd_mass_kg",
        }
    }
}

/// `[problem]` of `footbridge-tmd`. A missing table is empty (a footbridge needs its
/// `width` and damping, and one `[[problem.tmd]]`, given: nothing of the example below
/// fills a partial config); [`Default`] is the example of `configs/footbridge-tmd.toml`
/// with TC3 and a TMD of 2 % of the first mode's modal mass, which an entirely empty
/// `[problem]` (`name = "footbridge-tmd"` alone, Python's `Problem("footbridge-tmd")`)
/// builds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FootbridgeTmdConfig {
    /// `[problem.bridge]`: the beam, as a simulate config's `[bridge]`.
    #[serde(default)]
    pub bridge: serde_json::Map<String, serde_json::Value>,
    /// `[problem.footbridge]`.
    #[serde(default)]
    pub footbridge: FootbridgeConfig,
    /// `[problem.pedestrians]`: the classes and directions the cost covers.
    #[serde(default)]
    pub pedestrians: PedestriansConfig,
    /// `[[problem.tmd]]`: the TMDs to design (at least one).
    #[serde(default)]
    pub tmd: Vec<DesignTmdConfig>,
    /// Unset: one objective (`cost`); `["tmd-mass", "acceleration"]` for the front
    /// (needs `mass_bounds` on a TMD).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub objectives: Vec<FootbridgeObjective>,
    /// `acceleration` (m/s², default), `utilisation` (each case over its direction's
    /// CL1 limit: for vertical and lateral TMDs together) or `tmd-mass` (kg, with
    /// constraints).
    #[serde(default)]
    pub cost: CostKind,
    /// `[problem.constraints]`: limits on the mass and the response as constraints
    /// ([`super::limits`]). Defaults to none.
    #[serde(default, skip_serializing_if = "FootLimitsConfig::is_empty")]
    pub constraints: FootLimitsConfig,
}

impl Default for FootbridgeTmdConfig {
    fn default() -> Self {
        let bridge = serde_json::json!({
            "span": 50.0, "elements": 40, "youngs_modulus": 210e9, "inertia": 0.0965,
            "area": 0.25478, "density": 7850.0, "damping": "modal",
        });
        Self {
            bridge: bridge.as_object().cloned().unwrap_or_default(),
            footbridge: FootbridgeConfig {
                width: Some(3.0),
                material: Some(tmdopt_structures::footbridge::guidelines::Material::Steel),
                lateral_inertia: None,
            },
            pedestrians: PedestriansConfig::default(),
            tmd: vec![DesignTmdConfig {
                node: NodeChoice::Node(21),
                direction: Direction::Vertical,
                mode: 1,
                mass: None,
                mass_ratio: Some(0.02),
                mass_bounds: None,
                frequency_ratio_bounds: frequency_bounds(),
                damping_ratio_bounds: damping_bounds(),
            }],
            objectives: Vec::new(),
            cost: CostKind::Acceleration,
            constraints: FootLimitsConfig::default(),
        }
    }
}

/// One TMD's place, its reference frequency and which variables are its.
#[derive(Debug, Clone)]
struct Slot {
    direction: Direction,
    /// Its node; a placed TMD's start (the antinode of its candidates).
    node: usize,
    /// A placed TMD's candidates and the index of its node variable.
    placed: Option<(Placement, usize)>,
    omega: f64,
    mass: f64,
    /// Index of its first variable; the mass is the third when `free_mass`.
    at: usize,
    free_mass: bool,
}

/// `footbridge-tmd`.
#[derive(Debug, Clone)]
pub struct FootbridgeTmd {
    /// The crowd check without the TMDs, computed once.
    prepared: PreparedCheck,
    cost: CostKind,
    method: tmdopt_structures::footbridge::guidelines::Method,
    slots: Vec<Slot>,
    bounds: Vec<Bounds>,
    start: Vec<f64>,
    /// Limits as constraints ([`super::limits`]).
    limits: Vec<FootLimit>,
    /// The type of every variable (the nodes of placed TMDs are discrete).
    types: Vec<VariableType>,
}

fn bounds(field: String, b: [f64; 2]) -> Result<Bounds, ConfigError> {
    if b[0].is_nan() || b[0] < 0.0 {
        return Err(ConfigError::param(
            field,
            format!("must be non-negative, got {b:?}"),
        ));
    }
    Bounds::new(b[0], b[1]).map_err(|e| ConfigError::param(field, e.to_string()))
}

impl FootbridgeTmdConfig {
    /// The config with nothing given: every table empty.
    fn is_empty(&self) -> bool {
        self.bridge.is_empty()
            && self.footbridge == FootbridgeConfig::default()
            && self.pedestrians == PedestriansConfig::default()
            && self.tmd.is_empty()
            && self.objectives.is_empty()
            && self.cost == CostKind::Acceleration
            && self.constraints.is_empty()
    }

    /// The single-objective problem (the example when nothing is given).
    pub fn problem(&self) -> Result<FootbridgeTmd, ConfigError> {
        if self.is_empty() {
            return Self::default().problem();
        }
        let sim = SimulateFootbridgeConfig {
            bridge: self.bridge.clone(),
            footbridge: self.footbridge.clone(),
            pedestrians: self.pedestrians.clone(),
            ..Default::default()
        };
        let model = sim.check()?;
        if self.tmd.is_empty() {
            return Err(ConfigError::param(
                "tmd",
                "footbridge-tmd needs at least one [[problem.tmd]]",
            ));
        }
        let (mut slots, mut bs, mut start) = (Vec::new(), Vec::new(), Vec::new());
        for (i, t) in self.tmd.iter().enumerate() {
            let at = |f: &str| format!("tmd[{i}].{f}");
            let modes = model.deck.modes(t.direction, f64::INFINITY);
            let beam = model.deck.beam(t.direction).ok_or_else(|| {
                ConfigError::param(
                    at("direction"),
                    "a lateral TMD needs footbridge.lateral_inertia (m^4)",
                )
            })?;
            if !model.check.directions.contains(&t.direction) {
                return Err(ConfigError::param(
                    at("direction"),
                    format!(
                        "{} is not among pedestrians.directions: the cost would not see this TMD",
                        t.direction.name()
                    ),
                ));
            }
            let mode = modes.get(t.mode.wrapping_sub(1)).ok_or_else(|| {
                ConfigError::param(
                    at("mode"),
                    format!("must be 1 to {}, got {}", modes.len(), t.mode),
                )
            })?;
            let moves = |n: usize| mode.at_nodes[n - 1].abs() >= 1e-3;
            let (node, placed) = match t.node {
                NodeChoice::Node(node) => {
                    if node == 0 || node > beam.nodes() || beam.is_support(node) {
                        return Err(ConfigError::param(
                            at("node"),
                            format!(
                                "node {node} is not a moving node (nodes 1..={}, supports excluded)",
                                beam.nodes()
                            ),
                        ));
                    }
                    if !moves(node) {
                        return Err(ConfigError::param(
                            at("node"),
                            format!(
                                "node {node} is on a node line of mode {} (φ = {:.1e}); put the TMD near its antinode, node {}",
                                t.mode,
                                mode.at_nodes[node - 1],
                                mode.antinode()
                            ),
                        ));
                    }
                    (node, None)
                }
                choice => {
                    let field = format!("tmd[{i}]");
                    let mut p = Placement::resolve_in(&field, i, Some(choice), None, beam)?
                        .ok_or_else(|| ConfigError::param(at("node"), MISSING_NODE))?;
                    p.nodes.retain(|&n| moves(n));
                    // The antinode of the candidates: the classical place, and the
                    // node the mass ratio and the start refer to.
                    let phi = |n: &usize| mode.at_nodes[n - 1].abs();
                    let node = *p
                        .nodes
                        .iter()
                        .max_by(|a, b| phi(a).total_cmp(&phi(b)))
                        .ok_or_else(|| {
                            ConfigError::param(
                                at("node"),
                                format!("no node of the range moves in mode {}", t.mode),
                            )
                        })?;
                    (node, Some((p, 0)))
                }
            };
            let phi = mode.at_nodes[node - 1];
            // The mode's mass seen at the node (the shape has a unit maximum).
            let seen = mode.modal_mass / (phi * phi);
            let mass = match (t.mass, t.mass_ratio) {
                (Some(_), Some(_)) => {
                    return Err(ConfigError::param(
                        at("mass_ratio"),
                        "give mass or mass_ratio, not both",
                    ))
                }
                (Some(m), None) => m,
                (None, r) => {
                    let r = r.unwrap_or(0.02);
                    if !(r.is_finite() && r > 0.0) {
                        return Err(ConfigError::param(
                            at("mass_ratio"),
                            format!("must be a positive finite number, got {r}"),
                        ));
                    }
                    r * seen
                }
            };
            tmdopt_structures::validate::positive(&at("mass"), mass, "kg")?;
            let (f, z) = den_hartog(mass / seen);
            let bf = bounds(at("frequency_ratio_bounds"), t.frequency_ratio_bounds)?;
            let bz = bounds(at("damping_ratio_bounds"), t.damping_ratio_bounds)?;
            start.extend([bf.clamp(f), bz.clamp(z)]);
            bs.extend([bf, bz]);
            if let Some(mb) = t.mass_bounds {
                let b = bounds(at("mass_bounds"), mb)?;
                if b.lower <= 0.0 {
                    return Err(ConfigError::param(
                        at("mass_bounds"),
                        format!("must be positive, got {mb:?}"),
                    ));
                }
                start.push(b.clamp(mass));
                bs.push(b);
            }
            slots.push(Slot {
                direction: t.direction,
                node,
                placed,
                omega: mode.omega(),
                mass,
                at: slots.iter().map(|s: &Slot| 2 + s.free_mass as usize).sum(),
                free_mass: t.mass_bounds.is_some(),
            });
        }
        // The node variables of placed TMDs, after all the others.
        let mut types = vec![VariableType::Continuous; bs.len()];
        for s in &mut slots {
            if let Some((p, at)) = s.placed.as_mut() {
                *at = bs.len();
                bs.push(p.bounds());
                start.push(p.value_of(s.node));
                types.push(p.variable_type());
            }
        }
        let prepared = model.prepared;
        if prepared.is_empty() {
            return Err(ConfigError::param(
                "pedestrians",
                "no mode of the deck is within the pedestrians' pacing ranges (every ψ is 0): there is nothing for a TMD to reduce",
            ));
        }
        let limits = self.constraints.check()?;
        if self.cost == CostKind::TmdMass {
            if !slots.iter().any(|s| s.free_mass) {
                return Err(ConfigError::param(
                    "cost",
                    "\"tmd-mass\" needs a TMD whose mass is a variable: give tmd[i].mass_bounds",
                ));
            }
            if !limits.iter().any(FootLimit::on_response) {
                return Err(ConfigError::param(
                    "cost",
                    "\"tmd-mass\" needs a limit on the response in [problem.constraints] \
                     (comfort_class, an acceleration or max_stroke_mm): else the lightest \
                     TMD is the smallest mass",
                ));
            }
        }
        Ok(FootbridgeTmd {
            cost: self.cost,
            method: model.check.method,
            prepared,
            slots,
            bounds: bs,
            start,
            limits,
            types,
        })
    }
}

impl ProblemConfig for FootbridgeTmdConfig {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn Problem>, ConfigError> {
        let p = self.problem()?;
        if self.objectives.is_empty() {
            return Ok(Box::new(p));
        }
        if !self.constraints.is_empty() || self.cost == CostKind::TmdMass {
            return Err(ConfigError::param(
                if self.cost == CostKind::TmdMass {
                    "cost"
                } else {
                    "constraints"
                },
                "constraints and cost = \"tmd-mass\" are for the single-objective problem; a \
                 front (`objectives`) does not take them",
            ));
        }
        if let Some(i) = p.slots.iter().position(|s| s.placed.is_some()) {
            return Err(ConfigError::param(
                format!("tmd[{i}].node"),
                "a TMD placed by the optimiser works with one objective (not with `objectives`): \
                 give one node",
            ));
        }
        refuse_repeats(&self.objectives)?;
        if self.objectives.len() < 2 {
            return Err(ConfigError::param(
                "objectives",
                "a front needs two objectives (\"tmd-mass\", \"acceleration\"); leave it out for one",
            ));
        }
        if self.objectives.contains(&FootbridgeObjective::TmdMass)
            && !p.slots.iter().any(|s| s.free_mass)
        {
            return Err(ConfigError::param(
                "objectives",
                "\"tmd-mass\" needs a TMD whose mass is a variable: give tmd[i].mass_bounds",
            ));
        }
        Ok(Box::new(Front(FootbridgeTmdFront {
            inner: p,
            objectives: self.objectives.clone(),
        })))
    }
}

impl FootbridgeTmd {
    /// The TMDs of design `x`.
    pub fn tmds(&self, x: &[f64]) -> Vec<DeckTmd> {
        self.slots
            .iter()
            .map(|s| {
                let mass = if s.free_mass { x[s.at + 2] } else { s.mass };
                let w = x[s.at] * s.omega;
                DeckTmd {
                    direction: s.direction,
                    tmd: Tmd {
                        at: s.placed.as_ref().map_or(s.node, |(p, j)| p.node_at(x[*j])),
                        mass,
                        k: mass * w * w,
                        c: 2.0 * x[s.at + 1] * mass * w,
                    },
                }
            })
            .collect()
    }

    /// The crowd check of design `x`.
    pub fn crowd_check(&self, x: &[f64]) -> Result<CrowdResult, EvalError> {
        self.check_tmds(&self.tmds(x))
    }

    /// The crowd check of the TMDs `tmds`.
    fn check_tmds(&self, tmds: &[DeckTmd]) -> Result<CrowdResult, EvalError> {
        self.prepared
            .evaluate(tmds)
            .map_err(crate::error::eval_error)
    }
}

impl Problem for FootbridgeTmd {
    fn name(&self) -> String {
        "footbridge-tmd".into()
    }
    fn bounds(&self) -> &[Bounds] {
        &self.bounds
    }
    fn objective(&self) -> Objective<'_> {
        Objective::Single(self)
    }
    fn variable_names(&self) -> Vec<String> {
        let mut v = Vec::new();
        for (i, s) in self.slots.iter().enumerate() {
            v.push(format!("tmd[{i}].f"));
            v.push(format!("tmd[{i}].zeta"));
            if s.free_mass {
                v.push(format!("tmd[{i}].mass"));
            }
        }
        for (i, s) in self.slots.iter().enumerate() {
            if s.placed.is_some() {
                v.push(format!("tmd[{i}].node"));
            }
        }
        v
    }
    fn variable_types(&self) -> Vec<VariableType> {
        self.types.clone()
    }
    fn variable_units(&self) -> Vec<&'static str> {
        self.slots
            .iter()
            .flat_map(|s| {
                if s.free_mass {
                    vec!["–", "–", "kg"]
                } else {
                    vec!["–", "–"]
                }
            })
            .chain(self.slots.iter().filter(|s| s.placed.is_some()).map(|_| ""))
            .collect()
    }
    /// Den Hartog's tuning on each TMD's mode, the classical answer to start from.
    fn initial_points(&self) -> Vec<Vec<f64>> {
        vec![self.start.clone()]
    }
    fn as_report(&self) -> Option<&dyn Report> {
        Some(self)
    }
}

impl FootbridgeTmd {
    /// The cost of the TMDs `tmds` of crowd check `r`.
    fn cost_of(&self, r: &CrowdResult, tmds: &[DeckTmd]) -> f64 {
        let utilisation = |c: &tmdopt_structures::footbridge::crowd::CrowdCase| {
            c.acceleration / ComfortClass::limits(self.method, c.direction)[0]
        };
        match self.cost {
            CostKind::Acceleration => r.cases.iter().map(|c| c.acceleration).fold(0.0, f64::max),
            CostKind::Utilisation => r.cases.iter().map(utilisation).fold(0.0, f64::max),
            CostKind::TmdMass => tmds.iter().map(|t| t.tmd.mass).sum(),
        }
    }

    /// The limits that are constraints.
    pub fn limits(&self) -> &[FootLimit] {
        &self.limits
    }
}

impl SingleObjective for FootbridgeTmd {
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        let tmds = self.tmds(x);
        Ok(self.cost_of(&self.check_tmds(&tmds)?, &tmds))
    }

    fn constraints(&self) -> usize {
        self.limits.len()
    }

    fn constraint_names(&self) -> Vec<String> {
        self.limits.iter().map(|l| l.name().to_string()).collect()
    }

    /// The cost and every limit's `g = q/L − 1`, from one crowd check.
    fn evaluate_constrained(&self, x: &[f64]) -> Result<MultiValue, EvalError> {
        let tmds = self.tmds(x);
        let r = self.check_tmds(&tmds)?;
        Ok(MultiValue {
            objectives: vec![self.cost_of(&r, &tmds)],
            constraints: self
                .limits
                .iter()
                .map(|l| l.constraint(&r, &tmds, self.method))
                .collect(),
        })
    }
}

impl Report for FootbridgeTmd {
    fn metrics(&self, x: &[f64]) -> Vec<(String, f64)> {
        let Ok(r) = self.crowd_check(x) else {
            return Vec::new();
        };
        let mut m = vec![
            (
                "max_vertical_acceleration_m_s2".into(),
                r.max_acceleration(Direction::Vertical),
            ),
            (
                "max_lateral_acceleration_m_s2".into(),
                r.max_acceleration(Direction::Lateral),
            ),
            ("comfort_class".into(), 1.0 + r.comfort_class() as u8 as f64),
        ];
        let tmds = self.tmds(x);
        for (i, t) in tmds.iter().enumerate() {
            // The case's strokes list the TMDs of its direction, in order.
            let k = tmds[..i]
                .iter()
                .filter(|u| u.direction == t.direction)
                .count();
            let stroke = r
                .cases
                .iter()
                .filter(|c| c.direction == t.direction)
                .filter_map(|c| c.strokes.get(k).copied())
                .fold(0.0f64, f64::max);
            m.push((format!("tmd[{i}].mass"), t.tmd.mass));
            m.push((format!("tmd[{i}].k"), t.tmd.k));
            m.push((format!("tmd[{i}].c"), t.tmd.c));
            m.push((format!("tmd[{i}].stroke_mm"), 1e3 * stroke));
        }
        m
    }
}

/// `footbridge-tmd` with several objectives.
#[derive(Debug)]
pub struct FootbridgeTmdFront {
    inner: FootbridgeTmd,
    objectives: Vec<FootbridgeObjective>,
}

impl FrontSource for FootbridgeTmdFront {
    type Objective = FootbridgeObjective;
    fn name(&self) -> String {
        "footbridge-tmd".into()
    }
    fn bounds(&self) -> &[Bounds] {
        &self.inner.bounds
    }
    fn variable_names(&self) -> Vec<String> {
        self.inner.variable_names()
    }
    fn variable_units(&self) -> Vec<&'static str> {
        self.inner.variable_units()
    }
    fn warnings(&self) -> Vec<String> {
        Vec::new()
    }
    fn objectives(&self) -> &[FootbridgeObjective] {
        &self.objectives
    }
    fn values(&self, x: &[f64]) -> Result<Vec<f64>, EvalError> {
        let a = self.inner.evaluate(x)?;
        let mass: f64 = self.inner.tmds(x).iter().map(|t| t.tmd.mass).sum();
        Ok(self
            .objectives
            .iter()
            .map(|o| match o {
                FootbridgeObjective::Acceleration => a,
                FootbridgeObjective::TmdMass => mass,
            })
            .collect())
    }
    fn details(&self, x: &[f64]) -> serde_json::Map<String, serde_json::Value> {
        Report::details(&self.inner, x)
    }
}

#[cfg(test)]
mod placement_tests;
