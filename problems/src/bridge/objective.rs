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
use tmdopt_algorithms::{Bounds, EvalError, Problem};

use super::model::classical::{design, Method};
use super::model::system::{check_tmd, Contact, Crossing, Response, Tmd};
use super::model::timestep::check_time_step;
use crate::error::{eval_error, ConfigError};
use tmdopt_structures::ModelError;

/// The NBR 7187 dynamic amplification limit of a road bridge of span `span` (m):
/// `1.4 − 0.007·L` (docs/MODEL.md §5); 1.281 for the paper's 17 m.
///
/// ```
/// assert!((tmdopt_problems::bridge::objective::code_limit_daf(17.0) - 1.281).abs() < 1e-12);
/// ```
pub fn code_limit_daf(span: f64) -> f64 {
    1.4 - 0.007 * span
}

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
    /// d_max (mm) with a stroke penalty.
    StrokeLimited {
        /// Stroke limit (m).
        limit: f64,
        /// Penalty weight w.
        weight: f64,
    },
}

/// Summary of one crossing with a design.
#[derive(Debug, Clone, PartialEq)]
pub struct Performance {
    /// d_max (m).
    pub d_max: f64,
    /// DAF.
    pub daf: f64,
    /// Largest |midspan acceleration| (m/s²).
    pub max_acceleration: f64,
    /// Largest |vertical acceleration| of any deck node (m/s²) and its 1-based node, with
    /// the modes up to the acceleration cut-off; `None` where not computed.
    pub max_deck_acceleration: Option<(f64, usize)>,
    /// Largest |stroke| of any TMD (m); 0 without TMDs.
    pub max_stroke: f64,
    /// Largest |stroke| of every TMD (m).
    pub tmd_max_stroke: Vec<f64>,
    /// Smallest contact force of every axle during the crossing (N, compression
    /// positive; [`Response::min_contact_force`]): below zero a bilateral tyre pulled the
    /// road, exactly zero a unilateral one left it.
    pub min_contact_force: Vec<f64>,
}

impl Performance {
    /// Whether any tyre lost contact: its force fell to zero or below (a bilateral tyre
    /// that pulls the road, a unilateral one in the air; [`Response::contact_lost`]).
    pub fn contact_lost(&self) -> bool {
        self.min_contact_force.iter().any(|f| *f <= 0.0)
    }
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
                node: t.node,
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
        let d_static = crossing.static_crossing()?.d_static();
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
        })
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
                let d_static = crossing.static_crossing()?.d_static();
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

    /// The TMDs of design `x`.
    pub fn tmds_at(&self, x: &[f64]) -> Vec<Tmd> {
        self.tmds
            .iter()
            .enumerate()
            .map(|(i, t)| Tmd {
                node: t.node,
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
    pub fn performance(&self, x: &[f64]) -> Result<Performance, ConfigError> {
        self.performance_with(x, self.objective == Objective::DeckAcceleration)
    }

    /// Performance of design `x`, with the deck acceleration if `deck`: of the crossing,
    /// or of an envelope's worst crossing (the largest cost).
    pub fn performance_with(&self, x: &[f64], deck: bool) -> Result<Performance, ConfigError> {
        Ok(self.worst(x, deck)?.1)
    }

    /// The performance of design `x` on one crossing.
    fn case_performance(
        &self,
        crossing: &Crossing,
        d_static: f64,
        x: &[f64],
        deck: bool,
    ) -> Result<Performance, ConfigError> {
        tmds_performance(crossing, d_static, &self.tmds_at(x), deck)
    }

    /// The performance of the TMDs `tmds` (any masses) on every crossing, nominal first:
    /// for the multi-objective problem, where each objective has its own worst case.
    pub fn performances(&self, tmds: &[Tmd], deck: bool) -> Result<Vec<Performance>, ConfigError> {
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
    pub fn worst(&self, x: &[f64], deck: bool) -> Result<(usize, Performance), ConfigError> {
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
    /// ([`Crossing::d_max_batch`]), bit for bit [`Problem::evaluate`].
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
    /// the bounds.
    pub fn classical(&self, method: Method) -> Result<Vec<f64>, ConfigError> {
        let mut x = Vec::with_capacity(2 * self.tmds.len());
        for (i, t) in self.tmds.iter().enumerate() {
            let d = design(self.crossing.beam(), method, t.mass, t.node)?;
            x.push(self.bounds[2 * i].clamp(d.k));
            x.push(self.bounds[2 * i + 1].clamp(d.c));
        }
        Ok(x)
    }

    fn cost(&self, p: &Performance) -> f64 {
        match self.objective {
            Objective::MaxDeflection => p.d_max * 1e3,
            Objective::Daf => p.daf,
            Objective::MaxAcceleration => p.max_acceleration,
            Objective::DeckAcceleration => p.max_deck_acceleration.map_or(f64::NAN, |a| a.0),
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

/// How a TMD is tuned, in the dimensionless terms of the classical designs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuning {
    /// f = ω_TMD/ω₁, with ω_TMD = √(k/m) and ω₁ the bridge's first circular frequency.
    pub frequency_ratio: f64,
    /// ζ = c/(2√(k·m)); +∞ for a TMD without spring (k = 0) but with damping, 0 for
    /// neither.
    pub damping_ratio: f64,
}

/// The tuning of every TMD against the bridge's first mode (`omega1`: rad/s).
pub fn tuning(tmds: &[Tmd], omega1: f64) -> Vec<Tuning> {
    tmds.iter()
        .map(|t| Tuning {
            frequency_ratio: (t.k / t.mass).sqrt() / omega1,
            damping_ratio: match (t.k > 0.0, t.c > 0.0) {
                (true, _) => t.c / (2.0 * (t.k * t.mass).sqrt()),
                (false, true) => f64::INFINITY,
                (false, false) => 0.0,
            },
        })
        .collect()
}

/// The warning for a crossing whose tyres went tensile (`min_force`: N per axle) under
/// bilateral contact; `None` if none did, or with [`Contact::Unilateral`], where a tyre
/// that leaves the road is the model at work, not a caveat.
pub fn contact_warning(contact: Contact, min_force: &[f64]) -> Option<String> {
    if contact == Contact::Unilateral || min_force.iter().all(|f| *f > 0.0) {
        return None;
    }
    let kn: Vec<String> = min_force
        .iter()
        .map(|f| format!("{:.1}", f / 1e3))
        .collect();
    Some(format!(
        "a tyre lost contact: the smallest contact force per axle is [{}] kN; the \
         bilateral model glues the tyres to the road, so this result is not physical \
         (contact = \"unilateral\" lets tyres leave the road)",
        kn.join(", ")
    ))
}

/// The performance of `tmds` on one crossing of static deflection `d_static` (m), with
/// the deck acceleration if `deck`.
fn tmds_performance(
    crossing: &Crossing,
    d_static: f64,
    tmds: &[Tmd],
    deck: bool,
) -> Result<Performance, ConfigError> {
    let r = if deck {
        crossing.simulate_deck(tmds)?
    } else {
        crossing.simulate_with(tmds, false)?
    };
    Ok(summarise(&r, d_static))
}

/// Performance from a response and the static deflection (m).
pub fn summarise(r: &Response, d_static: f64) -> Performance {
    let d_max = r.d_max();
    Performance {
        d_max,
        daf: d_max / d_static,
        max_acceleration: r
            .midspan_acceleration
            .iter()
            .fold(0.0, |m, a| f64::max(m, a.abs())),
        max_deck_acceleration: r.max_deck_acceleration(),
        max_stroke: r
            .stroke
            .iter()
            .flatten()
            .fold(0.0, |m, s| f64::max(m, s.abs())),
        tmd_max_stroke: r
            .stroke
            .iter()
            .map(|s| s.iter().fold(0.0, |m, v| f64::max(m, v.abs())))
            .collect(),
        min_contact_force: r.min_contact_force(),
    }
}

impl Problem for BridgeTmd {
    fn name(&self) -> String {
        "bridge-tmd".into()
    }

    fn bounds(&self) -> &[Bounds] {
        &self.bounds
    }

    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        let p = self.performance(x)?;
        Ok(self.cost(&p))
    }

    /// With an objective of d_max alone, [`LANES`](super::model::system::LANES) designs
    /// at a time through each crossing (chunks of the population in parallel); the same
    /// costs as [`Problem::evaluate`], bit for bit.
    fn evaluate_batch(&self, xs: &[Vec<f64>], out: &mut [Result<f64, EvalError>]) {
        let Some(per_d_max) = self.d_max_cost() else {
            xs.par_iter()
                .zip(out.par_iter_mut())
                .for_each(|(x, o)| *o = self.evaluate(x));
            return;
        };
        let chunk = super::model::system::LANES;
        xs.par_chunks(chunk)
            .zip(out.par_chunks_mut(chunk))
            .for_each(|(xs, out)| {
                for (o, c) in out.iter_mut().zip(self.d_max_costs(xs, per_d_max)) {
                    *o = c;
                }
            });
    }

    fn metrics(&self, x: &[f64]) -> Vec<(String, f64)> {
        match self.worst(x, true) {
            Ok((i, p)) => self.metrics_of(i, &p),
            Err(_) => Vec::new(),
        }
    }

    /// The metrics, and per TMD its tuning (frequency ratio f = ω_TMD/ω₁ to the bridge's
    /// first mode, damping ratio ζ = c/(2√(k·m))) and largest stroke (mm); per axle the
    /// smallest contact force (N) and whether contact was lost, with a warning then (under
    /// bilateral contact only: [`contact_warning`]) and when a TMD's frequency is too
    /// coarsely resolved by the time step.
    fn details(&self, x: &[f64]) -> serde_json::Map<String, serde_json::Value> {
        self.details_of(x)
    }

    fn variable_names(&self) -> Vec<String> {
        tmd_variable_names(self.tmds.len())
    }

    fn variable_units(&self) -> Vec<&'static str> {
        tmd_variable_units(self.tmds.len())
    }

    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    fn initial_points(&self) -> Vec<Vec<f64>> {
        if !self.seed_classical {
            return Vec::new();
        }
        [Method::DenHartog, Method::Warburton]
            .into_iter()
            .filter_map(|m| self.classical(m).ok())
            .collect()
    }
}

impl BridgeTmd {
    /// Whether the vehicle stands on tyres (a road vehicle): only then do the road-bridge
    /// quantities (NBR 7187's DAF limit, tyre contact forces) apply; a train of moving
    /// forces has neither.
    fn on_tyres(&self) -> bool {
        self.crossing
            .vehicle()
            .axles
            .iter()
            .any(|a| a.tyre.is_some())
    }

    /// The metrics of the worst crossing `i` with performance `p`.
    fn metrics_of(&self, i: usize, p: &Performance) -> Vec<(String, f64)> {
        vec![
            ("dynamic_max_mm".into(), p.d_max * 1e3),
            ("static_max_mm".into(), self.case_d_static(i) * 1e3),
            ("daf".into(), p.daf),
            (
                // A road-bridge code (NBR 7187): NaN (null in JSON) for moving forces.
                "code_limit_daf".into(),
                if self.on_tyres() {
                    code_limit_daf(self.crossing.beam().span())
                } else {
                    f64::NAN
                },
            ),
            ("max_acceleration".into(), p.max_acceleration),
            (
                "max_deck_acceleration".into(),
                p.max_deck_acceleration.map_or(f64::NAN, |a| a.0),
            ),
            ("max_stroke_mm".into(), p.max_stroke * 1e3),
        ]
        .into_iter()
        .chain((!self.others.is_empty()).then(|| ("worst_speed".into(), self.case_label(i).0)))
        .collect()
    }

    /// [`Problem::details`]: the worst crossing is found once and serves the metrics and
    /// the rest.
    fn details_of(&self, x: &[f64]) -> serde_json::Map<String, serde_json::Value> {
        use serde_json::{json, Value};
        let Ok((worst, p)) = self.worst(x, true) else {
            return serde_json::Map::new();
        };
        let mut out: serde_json::Map<String, Value> = self
            .metrics_of(worst, &p)
            .into_iter()
            .map(|(k, v)| (k, Value::from(v)))
            .collect();
        if !self.others.is_empty() {
            let (speed, train) = self.case_label(worst);
            out.insert("crossings".into(), json!(self.case_count()));
            out.insert("worst_speed".into(), json!(speed));
            if let Some(t) = train {
                out.insert("worst_train".into(), json!(t));
            }
        }
        if let Some((_, node)) = p.max_deck_acceleration {
            out.insert("max_deck_acceleration_node".into(), json!(node));
        }
        let tmds = self.tmds_at(x);
        let (f, zeta): (Vec<f64>, Vec<f64>) = tuning(&tmds, self.crossing.beam().omega1())
            .into_iter()
            .map(|t| (t.frequency_ratio, t.damping_ratio))
            .unzip();
        let mm: Vec<f64> = p.tmd_max_stroke.iter().map(|s| s * 1e3).collect();
        out.insert("max_acceleration_m_s2".into(), json!(p.max_acceleration));
        out.insert("tmd_frequency_ratio".into(), json!(f));
        out.insert("tmd_damping_ratio".into(), json!(zeta));
        out.insert("tmd_max_stroke_mm".into(), json!(mm));
        if self.on_tyres() {
            out.insert("min_contact_force_n".into(), json!(p.min_contact_force));
            out.insert("contact_lost".into(), json!(p.contact_lost()));
        } else {
            // Moving forces have no tyres: no contact force to report.
            out.insert("min_contact_force_n".into(), Value::Null);
            out.insert("contact_lost".into(), Value::Null);
        }
        // The resolved basis: a later change of the default cannot silently change what
        // a recorded result meant.
        out.insert("bridge_modes".into(), json!(self.crossing.modes()));
        // The step used: the resolved one when the config says `dt = "auto"`.
        out.insert("dt_s".into(), json!(self.crossing.dt()));
        let mut warnings = self.warnings.clone();
        warnings.extend(contact_warning(
            self.crossing.contact(),
            &p.min_contact_force,
        ));
        if let Err(e) = check_time_step(&self.crossing, &tmds) {
            warnings.push(e.to_string());
        }
        if !warnings.is_empty() {
            out.insert("warnings".into(), json!(warnings));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bridge::model::road::IsoProfile;
    use approx::assert_relative_eq;
    use tmdopt_algorithms::solver::woa::{Woa, WoaConfig};
    use tmdopt_algorithms::OptimizerConfig;
    use tmdopt_algorithms::{Budget, Executor, Optimizer};

    fn paper(scen: u32, objective: Objective, seed_classical: bool) -> BridgeTmd {
        let road = IsoProfile::class('C', 0).unwrap().generate().unwrap();
        BridgeTmd::new(
            Crossing::paper(road, 25.0).unwrap(),
            scenario(scen).unwrap(),
            objective,
            seed_classical,
        )
        .unwrap()
    }

    /// The batch (lanes of designs through each crossing) is bit for bit the one-design
    /// evaluation, for the d_max objectives, on one crossing and on an envelope of three
    /// speeds where different designs have their worst case on different crossings; the
    /// other objectives keep the default batch.
    #[test]
    fn batch_costs_are_the_evaluations_bit_for_bit() {
        let road = IsoProfile::class('C', 0).unwrap().generate().unwrap();
        let envelope = |objective| {
            let crossings = [25.0, 13.89, 19.0]
                .iter()
                .map(|&v| (Crossing::paper(road.clone(), v).unwrap(), None))
                .collect();
            BridgeTmd::envelope(crossings, scenario(3).unwrap(), objective, false).unwrap()
        };
        let xs: Vec<Vec<f64>> = (0..11)
            .map(|i| {
                let f = 0.6 + 0.08 * i as f64;
                vec![1.8e7 * f, 3e4 / f, 1.6e7 * f * f, 2e4, 1.5e7 / f, 4e4 * f]
            })
            .collect();
        let stroke = Objective::StrokeLimited {
            limit: 0.01,
            weight: 1.0,
        };
        for p in [
            paper(3, Objective::MaxDeflection, false),
            paper(3, Objective::Daf, false),
            envelope(Objective::MaxDeflection),
            envelope(Objective::Daf),
            paper(3, stroke, false),
        ] {
            let mut out = vec![Ok(0.0); xs.len()];
            p.evaluate_batch(&xs, &mut out);
            let mut worst_cases = std::collections::BTreeSet::new();
            for (x, got) in xs.iter().zip(&out) {
                let want = p.evaluate(x).unwrap();
                assert_eq!(got.as_ref().unwrap().to_bits(), want.to_bits(), "{x:?}");
                worst_cases.insert(p.worst(x, false).unwrap().0);
            }
            if !p.others.is_empty() {
                assert!(
                    worst_cases.len() > 1,
                    "every design's worst case is the same"
                );
            }
        }
    }

    /// `run` records the basis the crossing resolved (the default: the lowest 8 modes).
    #[test]
    fn details_record_the_resolved_basis() {
        let p = paper(1, Objective::MaxDeflection, false);
        let d = p.details(&[1.7e7, 8e4]);
        assert_eq!(d["bridge_modes"], serde_json::json!(8));
        assert_eq!(p.crossing.modes(), 8);
    }

    #[test]
    fn scenarios_follow_the_spec() {
        for (n, count, mass, kmax) in [
            (1, 1, 4498.2, 3e8),
            (2, 2, 2249.1, 1.5e8),
            (3, 3, 1499.4, 1e8),
        ] {
            let s = scenario(n).unwrap();
            assert_eq!(s.len(), count);
            assert_relative_eq!(
                s.iter().map(|t| t.mass).sum::<f64>(),
                4498.2,
                max_relative = 1e-12
            );
            assert!(s.iter().all(|t| t.mass == mass
                && t.k_bounds == [0.0, kmax]
                && t.c_bounds == [0.0, kmax / 1e3]));
        }
        assert_eq!(
            scenario(4).unwrap_err().to_string(),
            "scenario: must be 1, 2 or 3, got 4"
        );
    }

    /// The objectives are the documented functions of one crossing's performance.
    #[test]
    fn objectives() {
        let x = [1.7e7, 8e4];
        let d = paper(1, Objective::MaxDeflection, false);
        let p = d.performance(&x).unwrap();
        assert_relative_eq!(d.evaluate(&x).unwrap(), p.d_max * 1e3, max_relative = 1e-15);
        assert_relative_eq!(
            paper(1, Objective::Daf, false).evaluate(&x).unwrap(),
            p.d_max / d.d_static(),
            max_relative = 1e-15
        );
        let loose = paper(
            1,
            Objective::StrokeLimited {
                limit: 1.0,
                weight: 100.0,
            },
            false,
        );
        assert_relative_eq!(
            loose.evaluate(&x).unwrap(),
            p.d_max * 1e3,
            max_relative = 1e-15
        );
        let tight = paper(
            1,
            Objective::StrokeLimited {
                limit: p.max_stroke / 1.1,
                weight: 100.0,
            },
            false,
        );
        assert_relative_eq!(
            tight.evaluate(&x).unwrap(),
            p.d_max * 1e3 * (1.0 + 100.0 * 0.01),
            max_relative = 1e-9
        );
        let names: Vec<String> = d.metrics(&x).into_iter().map(|(n, _)| n).collect();
        for n in ["dynamic_max_mm", "static_max_mm", "daf"] {
            assert!(names.iter().any(|m| m == n));
        }
    }

    /// Seeded with the classical designs, a short WOA run ends strictly below both on the
    /// optimisation profile (the classical designs are not optimal for one crossing).
    #[test]
    fn optimised_tmd_beats_the_classical_designs() {
        let p = paper(1, Objective::MaxDeflection, true);
        let dh = p
            .evaluate(&p.classical(Method::DenHartog).unwrap())
            .unwrap();
        let wb = p
            .evaluate(&p.classical(Method::Warburton).unwrap())
            .unwrap();
        assert_eq!(p.initial_points().len(), 2);
        let mut woa = Woa::new(
            WoaConfig {
                population: 16,
                ..Default::default()
            }
            .check()
            .unwrap(),
        );
        woa.set_initial_points(p.initial_points());
        let budget = Budget {
            max_iterations: Some(25),
            ..Default::default()
        }
        .check()
        .unwrap();
        let r = Executor::new(&p, budget, 1).run(&mut woa).unwrap();
        assert!(
            r.best_cost < dh.min(wb) - 1e-4,
            "woa {} vs den hartog {dh}, warburton {wb}",
            r.best_cost
        );
    }

    /// On class D every bilateral tyre pulls the road and every unilateral one leaves it:
    /// both report `contact_lost` and the per-axle minimum (negative, exactly 0), and only
    /// the bilateral result, which is not physical, carries the warning.
    #[test]
    fn lost_contact_is_reported_and_warned_only_when_bilateral() {
        let road = IsoProfile::class('D', 0).unwrap().generate().unwrap();
        for contact in [Contact::Bilateral, Contact::Unilateral] {
            let c = Crossing::paper(road.clone(), 25.0)
                .unwrap()
                .with_contact(contact);
            let p =
                BridgeTmd::new(c, scenario(1).unwrap(), Objective::MaxDeflection, false).unwrap();
            let d = p.details(&[1.7e7, 8e4]);
            assert_eq!(d["contact_lost"], true, "{contact:?}");
            let min: Vec<f64> = d["min_contact_force_n"]
                .as_array()
                .unwrap()
                .iter()
                .map(|f| f.as_f64().unwrap())
                .collect();
            let warned = d
                .get("warnings")
                .is_some_and(|w| w.to_string().contains("lost contact"));
            match contact {
                Contact::Bilateral => assert!(min.iter().all(|f| *f < 0.0) && warned),
                Contact::Unilateral => assert!(min.iter().all(|f| *f == 0.0) && !warned),
            }
        }
        assert_eq!(contact_warning(Contact::Bilateral, &[1.0, 2.0]), None);
    }

    #[test]
    fn bad_tmds_name_the_field() {
        let road = IsoProfile::class('C', 0).unwrap().generate().unwrap();
        let c = Crossing::paper(road, 25.0).unwrap();
        let mk = |t: TmdSpec| {
            BridgeTmd::new(c.clone(), vec![t], Objective::MaxDeflection, false)
                .unwrap_err()
                .to_string()
        };
        let t = TmdSpec {
            node: 18,
            mass: 100.0,
            k_bounds: [0.0, 1e7],
            c_bounds: [0.0, 1e4],
        };
        assert_eq!(
            mk(TmdSpec {
                k_bounds: [5e7, 1e7],
                ..t
            }),
            "tmd[0].k_bounds: min 5e7 > max 1e7"
        );
        assert!(mk(TmdSpec { node: 40, ..t }).starts_with("tmd[0].node: node 40 does not exist"));
        assert!(mk(TmdSpec { node: 35, ..t }).contains("support"));
        assert!(mk(TmdSpec { mass: -1.0, ..t }).starts_with("tmd[0].mass"));
        assert!(mk(TmdSpec {
            c_bounds: [-1.0, 1.0],
            ..t
        })
        .starts_with("tmd[0].c_bounds: min must be >= 0"));
        assert!(mk(TmdSpec {
            c_bounds: [0.0, f64::INFINITY],
            ..t
        })
        .contains("finite"));
    }
}
