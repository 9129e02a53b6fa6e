//! The `bridge-tmd` optimisation problem: find the stiffness and damping of every TMD that
//! minimise the bridge's response to one crossing (docs/MODEL.md §6).
//!
//! Design vector `x = (k₁, c₁, k₂, c₂, …)` (N/m, N·s/m), bounded per TMD. Objectives:
//! - `d_max` (default): largest downward midspan deflection (mm);
//! - `daf`: d_max / d_static;
//! - `acceleration`: largest |midspan acceleration| (m/s²);
//! - `deck-acceleration`: largest |vertical acceleration| of any deck node (m/s²), with
//!   the modes up to the crossing's acceleration cut-off (EN 1991-2 §6.4.6.5(3) for
//!   trains);
//! - `car-body-acceleration`: largest |vertical acceleration| of any car body of a train
//!   of interacting coaches (m/s²; passenger comfort, EN 1990 A2.4.4.3);
//! - `stroke-limited`: d_max (mm) with a quadratic exterior penalty on the TMD stroke,
//!   `d_max·(1 + w·v²)`, `v = max(0, s_max/limit − 1)`, s_max the largest |stroke| of any
//!   TMD; zero inside the limit, smooth at it, and `w` (default 100) makes a 10% excess
//!   cost 100%.
//!
//! The static deflection is computed once (it does not depend on the TMDs). Each
//! evaluation is one fast crossing without the per-node envelope.
//!
//! **Envelopes.** With several crossings (`speeds` and `trains`: every train at every
//! speed), the cost is the largest objective over all of them, a minimax design; the
//! crossings are evaluated in parallel and the worst one (the first of equal ones) is
//! reported with its speed and train.

use rayon::prelude::*;
use tmdopt_algorithms::{Bounds, EvalError};

use super::budget::Budget;
use super::limits::{Limit, Quantity};
use super::model::classical::{antinode_design, design, Method};
use super::model::system::{check_tmd, Crossing, Response, Tmd, TrainLoads};
use super::model::timestep::check_time_step;
use super::parameters::Parameters;
pub use super::performance::{
    code_limit_daf, contact_warning, summarise, tuning, Performance, Tuning,
};
use super::placement::{self, Placement};
use super::spread::Spread;
pub use super::tmd_spec::{scenario, TmdSpec};
use crate::error::{eval_error, ConfigError};
use tmdopt_structures::ModelError;

/// What to minimise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Objective {
    /// d_max (mm).
    MaxDeflection,
    /// d_max / d_static.
    Daf,
    /// max |midspan acceleration| (m/s²).
    MaxAcceleration,
    /// max |acceleration| of any deck node (m/s²).
    DeckAcceleration,
    /// max |vertical acceleration| of any car body (m/s²): trains of interacting coaches.
    CarBodyAcceleration,
    /// d_max (mm) with a stroke penalty.
    StrokeLimited {
        /// Stroke limit (m).
        limit: f64,
        /// Penalty weight w.
        weight: f64,
    },
}

/// One crossing of an envelope: its static deflection and what it is called.
#[derive(Debug, Clone)]
pub struct Case {
    /// The crossing.
    pub crossing: Crossing,
    /// Its static midspan deflection d_static (m).
    pub d_static: f64,
    /// The train's name for a case of `trains`, else `None`.
    pub train: Option<String>,
}

/// The bridge–TMD design problem.
#[derive(Debug, Clone)]
pub struct BridgeTmd {
    crossing: Crossing,
    tmds: Vec<TmdSpec>,
    objective: Objective,
    bounds: Vec<Bounds>,
    d_static: f64,
    /// The other crossings of an envelope (empty: one crossing).
    others: Vec<Case>,
    /// The train of the nominal crossing in an envelope of `trains`.
    first_train: Option<String>,
    seed_classical: bool,
    /// Time-step caveats of the crossing ([`check_time_step`]).
    warnings: Vec<String>,
    /// The train loads of every case (nominal first) when the crossings are evaluated by
    /// superposition ([`BridgeTmd::with_superposition`]); `None`: step by step.
    superposed: Option<Vec<TrainLoads>>,
    /// The TMDs whose node is a design variable ([`BridgeTmd::with_placements`]).
    placements: Vec<Placement>,
    /// Limits on the response as constraints ([`BridgeTmd::with_limits`]).
    limits: Vec<Limit>,
    /// The TMDs as a frequency spread ([`BridgeTmd::with_spread`]) or a mass budget
    /// ([`BridgeTmd::with_budget`]): the design is their variables, not `(k, c)` per TMD.
    parameters: Option<Parameters>,
}

impl BridgeTmd {
    /// Validates the TMDs (node, mass, bounds with `0 <= min <= max`, finite) and the time
    /// step against the bridge's first mode and the vehicle's modes
    /// ([`check_time_step`]; an error names `dt`), and computes the static crossing once.
    pub fn new(
        crossing: Crossing,
        tmds: Vec<TmdSpec>,
        objective: Objective,
        seed_classical: bool,
    ) -> Result<Self, ConfigError> {
        if tmds.is_empty() {
            return Err(ConfigError::param("tmd", "at least one TMD is needed"));
        }
        let mut bounds = Vec::new();
        for (i, t) in tmds.iter().enumerate() {
            let field = format!("tmd[{i}]");
            let tmd = Tmd {
                at: t.node,
                mass: t.mass,
                k: 0.0,
                c: 0.0,
            };
            check_tmd(crossing.beam(), &tmd).map_err(|e| e.under(&field))?;
            for (key, [lo, hi]) in [("k_bounds", t.k_bounds), ("c_bounds", t.c_bounds)] {
                let field = format!("{field}.{key}");
                if !(lo.is_finite() && hi.is_finite()) {
                    return Err(ConfigError::param(
                        field,
                        format!("must be finite, got [{lo}, {hi}]"),
                    ));
                }
                if lo > hi {
                    return Err(ConfigError::param(
                        field,
                        format!("min {lo:e} > max {hi:e}"),
                    ));
                }
                if lo < 0.0 {
                    return Err(ConfigError::param(
                        field,
                        format!("min must be >= 0, got {lo:e}"),
                    ));
                }
                bounds.push(Bounds {
                    lower: lo,
                    upper: hi,
                });
            }
        }
        let warnings = check_time_step(&crossing, &[])?;
        let d_static = crossing.d_static()?;
        if d_static.is_nan() || d_static <= 0.0 {
            // Too fast for the step: the vehicle is on the bridge for less than a step or
            // two, so no step sees it there.
            let on_bridge = crossing.beam().length() / crossing.speed() / crossing.dt();
            if on_bridge < 10.0 {
                return Err(ConfigError::param(
                    "speed",
                    format!(
                        "{} m/s crosses the {} m bridge in {on_bridge:.2} steps of dt = {} s, \
                         so the static crossing does not deflect it; lower speed or dt",
                        crossing.speed(),
                        crossing.beam().length(),
                        crossing.dt()
                    ),
                ));
            }
            return Err(ConfigError::param(
                "vehicle",
                "the static crossing does not deflect the bridge",
            ));
        }
        Ok(Self {
            crossing,
            tmds,
            objective,
            bounds,
            d_static,
            others: Vec::new(),
            first_train: None,
            seed_classical,
            warnings,
            superposed: None,
            placements: Vec::new(),
            limits: Vec::new(),
            parameters: None,
        })
    }

    /// Makes the TMDs a frequency spread ([`super::spread`]): the design variables become
    /// the spread's `(r, β, ζ[, s])`. The layout given to [`BridgeTmd::new`] must be the
    /// spread's TMDs ([`Parameters::specs`]); a spread is not placed.
    pub fn with_spread(self, spread: Spread) -> Result<Self, ConfigError> {
        self.with_parameters(Parameters::Spread(spread), "spread")
    }

    /// Makes the TMDs a mass budget ([`super::budget`]): the design variables become the
    /// budget's. The layout given to [`BridgeTmd::new`] must be the budget's TMDs
    /// ([`Parameters::specs`]); its nodes are placed by the budget, not by
    /// [`BridgeTmd::with_placements`].
    pub fn with_budget(self, budget: Budget) -> Result<Self, ConfigError> {
        self.with_parameters(Parameters::Budget(budget), "mass_budget")
    }

    fn with_parameters(mut self, p: Parameters, key: &str) -> Result<Self, ConfigError> {
        if !self.placements.is_empty() {
            return Err(ConfigError::param(
                key,
                "the TMDs' nodes are the section's; a [[problem.tmd]] placement does not apply",
            ));
        }
        let count = p.specs().len();
        if count != self.tmds.len() {
            return Err(ConfigError::param(
                key,
                format!("the layout has {} TMDs, the {key} {count}", self.tmds.len()),
            ));
        }
        self.bounds = p.bounds().to_vec();
        self.parameters = Some(p);
        Ok(self)
    }

    /// The spread of the TMDs, if they are one.
    pub fn spread(&self) -> Option<&Spread> {
        match &self.parameters {
            Some(Parameters::Spread(s)) => Some(s),
            _ => None,
        }
    }

    /// Makes the node of some TMDs a design variable: one variable per placement after
    /// the `(k, c)` pairs ([`placement`]). Call before
    /// [`BridgeTmd::with_superposition`] (the axles' loads depend on the nodes, so a
    /// placed layout runs step by step).
    pub fn with_placements(mut self, placements: Vec<Placement>) -> Result<Self, ConfigError> {
        for p in &placements {
            if p.tmd >= self.tmds.len() {
                return Err(ConfigError::param(
                    "tmd",
                    format!("a placement names TMD {} of {}", p.tmd, self.tmds.len()),
                ));
            }
            for &node in &p.nodes {
                let tmd = Tmd {
                    at: node,
                    mass: self.tmds[p.tmd].mass,
                    k: 0.0,
                    c: 0.0,
                };
                check_tmd(self.crossing.beam(), &tmd)
                    .map_err(|e| e.under(&format!("tmd[{}]", p.tmd)))?;
            }
            self.bounds.push(p.bounds());
        }
        self.placements = placements;
        Ok(self)
    }

    /// The TMDs whose node is a design variable.
    pub fn placements(&self) -> &[Placement] {
        &self.placements
    }

    /// Makes limits on the response constraints of the design ([`super::limits`]): one
    /// `g = q/L − 1 <= 0` per limit, in order.
    pub fn with_limits(mut self, limits: Vec<Limit>) -> Self {
        self.limits = limits;
        self
    }

    /// The limits that are constraints.
    pub fn limits(&self) -> &[Limit] {
        &self.limits
    }

    /// Whether an evaluation needs the deck acceleration (the objective's or a limit's).
    fn needs_deck(&self) -> bool {
        self.objective == Objective::DeckAcceleration
            || self
                .limits
                .iter()
                .any(|l| l.quantity == Quantity::DeckAcceleration)
    }

    /// The envelope problem over `crossings` (the first is the nominal one; each with
    /// its train's name, if any): the cost is the largest over all of them. Validates as
    /// [`BridgeTmd::new`] and computes every static crossing once.
    pub fn envelope(
        crossings: Vec<(Crossing, Option<String>)>,
        tmds: Vec<TmdSpec>,
        objective: Objective,
        seed_classical: bool,
    ) -> Result<Self, ConfigError> {
        let mut it = crossings.into_iter();
        let (first, first_train) = it
            .next()
            .ok_or_else(|| ConfigError::param("speeds", "an envelope needs a crossing"))?;
        let mut p = Self::new(first, tmds, objective, seed_classical)?;
        let rest: Vec<(Crossing, Option<String>)> = it.collect();
        let others: Vec<Case> = rest
            .into_par_iter()
            .map(|(crossing, train)| {
                let d_static = crossing.d_static()?;
                Ok(Case {
                    crossing,
                    d_static,
                    train,
                })
            })
            .collect::<Result<_, ConfigError>>()?;
        p.others = others;
        p.first_train = first_train;
        Ok(p)
    }

    /// Every crossing of the problem: one, or all of an envelope (nominal first).
    pub fn cases(&self) -> Vec<Case> {
        let first = Case {
            crossing: self.crossing.clone(),
            d_static: self.d_static,
            train: self.first_train.clone(),
        };
        std::iter::once(first)
            .chain(self.others.iter().cloned())
            .collect()
    }

    /// The number of crossings (1 without an envelope).
    pub fn case_count(&self) -> usize {
        1 + self.others.len()
    }

    /// The crossing.
    pub fn crossing(&self) -> &Crossing {
        &self.crossing
    }

    /// The TMDs being designed.
    pub fn tmd_specs(&self) -> &[TmdSpec] {
        &self.tmds
    }

    /// Static midspan deflection d_static (m).
    pub fn d_static(&self) -> f64 {
        self.d_static
    }

    /// The node of every TMD of design `x`: its fixed node, or its node variable's.
    pub fn nodes_at(&self, x: &[f64]) -> Vec<usize> {
        let fixed: Vec<usize> = self.tmds.iter().map(|t| t.node).collect();
        placement::nodes_of(&fixed, &self.placements, x)
    }

    /// The TMDs of design `x`.
    pub fn tmds_at(&self, x: &[f64]) -> Vec<Tmd> {
        if let Some(p) = &self.parameters {
            return p.tmds(x);
        }
        let nodes = self.nodes_at(x);
        self.tmds
            .iter()
            .enumerate()
            .map(|(i, t)| Tmd {
                at: nodes[i],
                mass: t.mass,
                k: x[2 * i],
                c: x[2 * i + 1],
            })
            .collect()
    }

    /// The full response of design `x` (with the per-node envelope).
    pub fn response(&self, x: &[f64]) -> Result<Response, ModelError> {
        self.crossing.simulate(&self.tmds_at(x))
    }

    /// Performance of design `x` on this problem's crossing; the deck acceleration only
    /// when the objective needs it.
    pub fn performance(&self, x: &[f64]) -> Result<Performance, ModelError> {
        self.performance_with(x, self.objective == Objective::DeckAcceleration)
    }

    /// Performance of design `x`, with the deck acceleration if `deck`: of the crossing,
    /// or of an envelope's worst crossing (the largest cost).
    pub fn performance_with(&self, x: &[f64], deck: bool) -> Result<Performance, ModelError> {
        Ok(self.worst(x, deck)?.1)
    }

    /// The performance of design `x` on one crossing.
    fn case_performance(
        &self,
        crossing: &Crossing,
        d_static: f64,
        x: &[f64],
        deck: bool,
    ) -> Result<Performance, ModelError> {
        tmds_performance(crossing, d_static, &self.tmds_at(x), deck)
    }

    /// The performance of the TMDs `tmds` (any masses) on every crossing, nominal first:
    /// for the multi-objective problem, where each objective has its own worst case.
    pub fn performances(&self, tmds: &[Tmd], deck: bool) -> Result<Vec<Performance>, ModelError> {
        if let Some(loads) = &self.superposed {
            return self.superposed_performances(loads, tmds, deck);
        }
        let first = tmds_performance(&self.crossing, self.d_static, tmds, deck)?;
        let mut all = vec![first];
        let rest: Vec<Performance> = self
            .others
            .par_iter()
            .map(|c| tmds_performance(&c.crossing, c.d_static, tmds, deck))
            .collect::<Result<_, _>>()?;
        all.extend(rest);
        Ok(all)
    }

    /// The index (0: the nominal crossing) and performance of the crossing with the
    /// largest cost (the first of equal ones; a NaN cost counts as the largest).
    pub fn worst(&self, x: &[f64], deck: bool) -> Result<(usize, Performance), ModelError> {
        if let Some(loads) = &self.superposed {
            let all = self.superposed_performances(loads, &self.tmds_at(x), deck)?;
            let mut it = all.into_iter().enumerate();
            let mut best = it.next().expect("the nominal case");
            for (i, p) in it {
                if replaces_worst(self.cost(&p), self.cost(&best.1)) {
                    best = (i, p);
                }
            }
            return Ok(best);
        }
        let first = self.case_performance(&self.crossing, self.d_static, x, deck)?;
        if self.others.is_empty() {
            return Ok((0, first));
        }
        let rest: Vec<Performance> = self
            .others
            .par_iter()
            .map(|c| self.case_performance(&c.crossing, c.d_static, x, deck))
            .collect::<Result<_, _>>()?;
        let mut best = (0, first);
        for (i, p) in rest.into_iter().enumerate() {
            if replaces_worst(self.cost(&p), self.cost(&best.1)) {
                best = (i + 1, p);
            }
        }
        Ok(best)
    }

    /// The cost of a crossing from its d_max and d_static (m) when the objective needs
    /// only d_max ([`Objective::MaxDeflection`], [`Objective::Daf`]); `None` for the
    /// other objectives.
    fn d_max_cost(&self) -> Option<fn(f64, f64) -> f64> {
        match self.objective {
            Objective::MaxDeflection => Some(|d, _d_static| d * 1e3),
            Objective::Daf => Some(|d, d_static| d / d_static),
            _ => None,
        }
    }

    /// The costs of `xs` by `per_d_max` ([`BridgeTmd::d_max_cost`]): each crossing runs
    /// the designs [`LANES`](super::model::system::LANES) at a time
    /// ([`Crossing::d_max_batch`]), bit for bit [`tmdopt_algorithms::SingleObjective::evaluate`].
    fn d_max_costs(
        &self,
        xs: &[Vec<f64>],
        per_d_max: fn(f64, f64) -> f64,
    ) -> Vec<Result<f64, EvalError>> {
        let designs: Vec<Vec<Tmd>> = xs.iter().map(|x| self.tmds_at(x)).collect();
        let costs = |crossing: &Crossing, d_static: f64| {
            crossing
                .d_max_batch(&designs)
                .into_iter()
                .map(move |r| r.map(|d| per_d_max(d, d_static)).map_err(eval_error))
        };
        let mut worst: Vec<Result<f64, EvalError>> = costs(&self.crossing, self.d_static).collect();
        for case in &self.others {
            for (w, c) in worst.iter_mut().zip(costs(&case.crossing, case.d_static)) {
                match (&*w, c) {
                    (Err(_), _) => {}
                    (Ok(b), Ok(c)) if !replaces_worst(c, *b) => {}
                    (Ok(_), c) => *w = c,
                }
            }
        }
        worst
    }

    /// d_static (m) of case `i` of [`BridgeTmd::worst`].
    fn case_d_static(&self, i: usize) -> f64 {
        match i {
            0 => self.d_static,
            i => self.others[i - 1].d_static,
        }
    }

    /// Case `i` of [`BridgeTmd::worst`]: (speed m/s, train).
    fn case_label(&self, i: usize) -> (f64, Option<&str>) {
        match i {
            0 => (self.crossing.speed(), self.first_train.as_deref()),
            i => {
                let c = &self.others[i - 1];
                (c.crossing.speed(), c.train.as_deref())
            }
        }
    }

    /// Each TMD designed by a classical method with its own mass at its own node (the
    /// method is for a single TMD; for several it is the usual heuristic), clamped into
    /// the bounds. A placed TMD goes to the candidate where the first mode moves most
    /// (the smallest modal mass: the classical choice, the antinode).
    pub fn classical(&self, method: Method) -> Result<Vec<f64>, ConfigError> {
        let beam = self.crossing.beam();
        if let Some(p) = &self.parameters {
            return p.classical(beam, method);
        }
        let mut nodes: Vec<usize> = self.tmds.iter().map(|t| t.node).collect();
        let mut node_values = Vec::with_capacity(self.placements.len());
        for p in &self.placements {
            let mass = self.tmds[p.tmd].mass;
            let node = antinode_design(beam, method, mass, &p.nodes).map_or(p.nodes[0], |d| d.node);
            nodes[p.tmd] = node;
            node_values.push(p.value_of(node));
        }
        let mut x = Vec::with_capacity(self.bounds.len());
        for (i, t) in self.tmds.iter().enumerate() {
            let d = design(beam, method, t.mass, nodes[i])?;
            x.push(self.bounds[2 * i].clamp(d.k));
            x.push(self.bounds[2 * i + 1].clamp(d.c));
        }
        x.extend(node_values);
        Ok(x)
    }

    fn cost(&self, p: &Performance) -> f64 {
        match self.objective {
            Objective::MaxDeflection => p.d_max * 1e3,
            Objective::Daf => p.daf,
            Objective::MaxAcceleration => p.max_acceleration,
            Objective::DeckAcceleration => p.max_deck_acceleration.map_or(f64::NAN, |a| a.0),
            Objective::CarBodyAcceleration => p.max_car_body_acceleration.unwrap_or(f64::NAN),
            Objective::StrokeLimited { limit, weight } => {
                let v = (p.max_stroke / limit - 1.0).max(0.0);
                p.d_max * 1e3 * (1.0 + weight * v * v)
            }
        }
    }
}

/// Whether a case of cost `c` replaces the worst so far, of cost `b`, in an envelope: a
/// larger cost, or a NaN (the first NaN stays).
fn replaces_worst(c: f64, b: f64) -> bool {
    (c > b || c.is_nan()) && !b.is_nan()
}

/// Names of the design variables of `n` TMDs: `tmd[0].k`, `tmd[0].c`, `tmd[1].k`, ….
pub fn tmd_variable_names(n: usize) -> Vec<String> {
    (0..n)
        .flat_map(|i| [format!("tmd[{i}].k"), format!("tmd[{i}].c")])
        .collect()
}

/// Their units: N/m for k, N·s/m for c.
pub fn tmd_variable_units(n: usize) -> Vec<&'static str> {
    ["N/m", "N·s/m"].repeat(n)
}

/// The performance of `tmds` on one crossing of static deflection `d_static` (m), with
/// the deck acceleration if `deck`.
fn tmds_performance(
    crossing: &Crossing,
    d_static: f64,
    tmds: &[Tmd],
    deck: bool,
) -> Result<Performance, ModelError> {
    let r = if deck {
        crossing.simulate_deck(tmds)?
    } else {
        crossing.simulate_with(tmds, false)?
    };
    Ok(summarise(&r, d_static, tmds))
}

mod interface;
mod report;
mod superposed;

#[cfg(test)]
mod tests;
