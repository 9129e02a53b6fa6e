//! `bridge-tmd` with several objectives: the trade-off between TMD mass, the bridge's
//! response and the TMDs' stroke (`objectives = ["tmd-mass", "dynamic-max", "stroke"]`).
//!
//! **Design variables.** With `mass_bounds = [μ_min, μ_max]` the first variable is the
//! total TMD mass `m` (kg), bounded by `μ · M` with M the bridge's mass; the layout's TMDs
//! share it in the proportions of their configured masses (scenario 3: thirds). Without
//! `mass_bounds` the masses are the layout's. Then every TMD has its frequency ratio
//! `f_i = ω_i / ω_1` and damping ratio `ζ_i` (bounds `frequency_ratio_bounds`, default
//! [0.5, 1.5], and `damping_ratio_bounds`, default [0, 0.5]): `k_i = m_i (f_i ω_1)²`,
//! `c_i = 2 ζ_i m_i f_i ω_1`. A stiffness box would have to move with the mass; ratios
//! keep one box meaningful over the whole mass range (Den Hartog's optimum for μ = 3%
//! is f = 0.971, ζ = 0.104).
//!
//! **Objectives** (all minimised): `tmd-mass` (kg), `dynamic-max` (d_max, mm), `daf`,
//! `deck-acceleration` (m/s²) and `stroke` (the largest |stroke| of any TMD, mm).
//! - Deterministic: each response is the largest over the crossings of an envelope
//!   (speeds × trains) — each objective its own worst case.
//! - Robust (`[problem.uncertainty]`): `dynamic-max` and `daf` are the configured
//!   statistic of the sample (`exceedance`: the share of members with DAF above the
//!   limit, for `daf` only), `stroke` the largest over the sample (the space under the
//!   deck must hold the worst); `deck-acceleration` is not available.

use crate::front::{refuse_repeats, FrontObjective, FrontSource};
use serde::{Deserialize, Serialize};
use tmdopt_algorithms::stats::{mean_std, quantile};
use tmdopt_algorithms::{Bounds, EvalError, Problem};

use super::model::system::Tmd;
use super::objective::{BridgeTmd, Performance, TmdSpec};
use super::robust::{RobustBridgeTmd, Statistic};
use crate::error::ConfigError;

/// One objective of a multi-objective `bridge-tmd`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ParetoObjective {
    /// Total TMD mass (kg).
    #[serde(rename = "tmd-mass", alias = "tmd_mass", alias = "mass")]
    TmdMass,
    /// d_max (mm).
    #[serde(
        rename = "dynamic-max",
        alias = "dynamic_max",
        alias = "d_max",
        alias = "d-max"
    )]
    DynamicMax,
    /// d_max / d_static.
    #[serde(rename = "daf")]
    Daf,
    /// Largest |vertical acceleration| of any deck node (m/s²).
    #[serde(rename = "deck-acceleration", alias = "deck_acceleration")]
    DeckAcceleration,
    /// Largest |stroke| of any TMD (mm).
    #[serde(rename = "stroke", alias = "max-stroke", alias = "max_stroke")]
    Stroke,
}

impl FrontObjective for ParetoObjective {
    /// The name in outputs (`front.csv` columns, `objective_names`), with its unit.
    fn output_name(self) -> &'static str {
        match self {
            Self::TmdMass => "tmd_mass_kg",
            Self::DynamicMax => "dynamic_max_mm",
            Self::Daf => "daf",
            Self::DeckAcceleration => "deck_acceleration_m_s2",
            Self::Stroke => "max_stroke_mm",
        }
    }
}

/// The single-objective problem whose crossings a front is evaluated on.
#[derive(Debug)]
pub enum Inner {
    /// One crossing or an envelope.
    Deterministic(Box<BridgeTmd>),
    /// A sample of bridges, vehicles and roads.
    Robust(Box<RobustBridgeTmd>),
}

/// `bridge-tmd` with several objectives.
#[derive(Debug)]
pub struct BridgeTmdFront {
    inner: Inner,
    objectives: Vec<ParetoObjective>,
    layout: Vec<TmdSpec>,
    /// Share of the total mass of every TMD.
    shares: Vec<f64>,
    /// Whether the total mass is a design variable (the first).
    variable_mass: bool,
    omega1: f64,
    bounds: Vec<Bounds>,
}

/// Checks `[min, max]` bounds of `field`: finite, `0 <= min <= max` (`positive`: `min > 0`).
fn check_pair(field: &str, [lo, hi]: [f64; 2], positive: bool) -> Result<Bounds, ConfigError> {
    if !(lo.is_finite() && hi.is_finite()) {
        return Err(ConfigError::param(
            field,
            format!("must be finite, got [{lo}, {hi}]"),
        ));
    }
    if lo > hi {
        return Err(ConfigError::param(field, format!("min {lo} > max {hi}")));
    }
    if positive && lo <= 0.0 {
        return Err(ConfigError::param(
            field,
            format!("min must be > 0, got {lo}"),
        ));
    }
    if lo < 0.0 {
        return Err(ConfigError::param(
            field,
            format!("min must be >= 0, got {lo}"),
        ));
    }
    Ok(Bounds {
        lower: lo,
        upper: hi,
    })
}

/// The raw settings of a multi-objective `bridge-tmd` (`[problem]` keys).
#[derive(Debug, Clone, Copy)]
pub struct FrontSettings<'a> {
    /// `objectives`.
    pub objectives: &'a [ParetoObjective],
    /// `mass_bounds` (fractions of the bridge's mass).
    pub mass_bounds: Option<[f64; 2]>,
    /// `frequency_ratio_bounds`.
    pub frequency_ratio_bounds: [f64; 2],
    /// `damping_ratio_bounds`.
    pub damping_ratio_bounds: [f64; 2],
    /// The bridge's first circular frequency ω₁ (rad/s).
    pub omega1: f64,
    /// The bridge's mass (kg).
    pub bridge_mass: f64,
}

impl BridgeTmdFront {
    /// Validates the settings (errors name `objectives`, `mass_bounds`,
    /// `frequency_ratio_bounds`, `damping_ratio_bounds`) and builds the problem.
    pub fn new(
        inner: Inner,
        layout: Vec<TmdSpec>,
        s: FrontSettings<'_>,
    ) -> Result<Self, ConfigError> {
        if s.objectives.len() < 2 {
            return Err(ConfigError::param(
                "objectives",
                format!(
                    "needs at least 2 objectives, got {} (one goes in `objective`)",
                    s.objectives.len()
                ),
            ));
        }
        if s.objectives.len() > 3 {
            return Err(ConfigError::param(
                "objectives",
                format!(
                    "at most 3 (the exact hypervolume's range), got {}",
                    s.objectives.len()
                ),
            ));
        }
        refuse_repeats(s.objectives)?;
        let has = |o| s.objectives.contains(&o);
        if has(ParetoObjective::TmdMass) && s.mass_bounds.is_none() {
            return Err(ConfigError::param(
                "mass_bounds",
                "required by objective \"tmd-mass\": [min, max] total TMD mass as fractions of the bridge's mass (e.g. [0.005, 0.10])",
            ));
        }
        if let Inner::Robust(p) = &inner {
            let stat = p.statistic();
            if has(ParetoObjective::DeckAcceleration) {
                return Err(ConfigError::param(
                    "objectives",
                    "\"deck-acceleration\" is not available with [problem.uncertainty]",
                ));
            }
            if matches!(stat, Statistic::Exceedance(_)) && has(ParetoObjective::DynamicMax) {
                return Err(ConfigError::param(
                    "objectives",
                    "the exceedance statistic is a share of DAFs: use \"daf\", not \"dynamic-max\"",
                ));
            }
        }
        let mut bounds = Vec::new();
        if let Some(mb) = s.mass_bounds {
            let b = check_pair("mass_bounds", mb, true)?;
            bounds.push(Bounds {
                lower: b.lower * s.bridge_mass,
                upper: b.upper * s.bridge_mass,
            });
        }
        let f = check_pair("frequency_ratio_bounds", s.frequency_ratio_bounds, true)?;
        let z = check_pair("damping_ratio_bounds", s.damping_ratio_bounds, false)?;
        for _ in &layout {
            bounds.push(f);
            bounds.push(z);
        }
        let total: f64 = layout.iter().map(|t| t.mass).sum();
        Ok(Self {
            inner,
            objectives: s.objectives.to_vec(),
            shares: layout.iter().map(|t| t.mass / total).collect(),
            layout,
            variable_mass: s.mass_bounds.is_some(),
            omega1: s.omega1,
            bounds,
        })
    }

    /// The TMDs of design `x`.
    pub fn tmds_at(&self, x: &[f64]) -> Vec<Tmd> {
        let (total, ratios) = if self.variable_mass {
            (x[0], &x[1..])
        } else {
            (self.layout.iter().map(|t| t.mass).sum(), x)
        };
        self.layout
            .iter()
            .zip(&self.shares)
            .zip(ratios.chunks(2))
            .map(|((t, share), fz)| {
                let m = total * share;
                let w = fz[0] * self.omega1;
                Tmd {
                    at: t.node,
                    mass: m,
                    k: m * w * w,
                    c: 2.0 * fz[1] * m * w,
                }
            })
            .collect()
    }

    fn values_of(&self, x: &[f64]) -> Result<Vec<f64>, ConfigError> {
        let tmds = self.tmds_at(x);
        let mass: f64 = tmds.iter().map(|t| t.mass).sum();
        let deck = self.objectives.contains(&ParetoObjective::DeckAcceleration);
        let perf: Vec<Performance> = match &self.inner {
            Inner::Deterministic(p) => p.performances(&tmds, deck)?,
            Inner::Robust(p) => p.member_performances(&tmds)?,
        };
        let worst =
            |f: &dyn Fn(&Performance) -> f64| perf.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
        let stat = |v: Vec<f64>, scale: f64| -> f64 {
            match &self.inner {
                Inner::Deterministic(_) => {
                    v.iter().copied().fold(f64::NEG_INFINITY, f64::max) * scale
                }
                Inner::Robust(p) => {
                    let (mean, std) = mean_std(&v);
                    match p.statistic() {
                        Statistic::Mean => mean * scale,
                        Statistic::MeanPlusStd(k) => (mean + k * std) * scale,
                        Statistic::Quantile(q) => quantile(&v, q) * scale,
                        Statistic::Exceedance(limit) => {
                            v.iter().filter(|d| **d > limit).count() as f64 / v.len() as f64
                        }
                    }
                }
            }
        };
        Ok(self
            .objectives
            .iter()
            .map(|o| match o {
                ParetoObjective::TmdMass => mass,
                ParetoObjective::DynamicMax => stat(perf.iter().map(|p| p.d_max).collect(), 1e3),
                ParetoObjective::Daf => stat(perf.iter().map(|p| p.daf).collect(), 1.0),
                ParetoObjective::DeckAcceleration => {
                    worst(&|p| p.max_deck_acceleration.map_or(f64::NAN, |a| a.0))
                }
                ParetoObjective::Stroke => worst(&|p| p.max_stroke) * 1e3,
            })
            .collect())
    }
}

impl FrontSource for BridgeTmdFront {
    type Objective = ParetoObjective;

    fn name(&self) -> String {
        "bridge-tmd".into()
    }

    fn bounds(&self) -> &[Bounds] {
        &self.bounds
    }

    fn variable_names(&self) -> Vec<String> {
        let mut v = Vec::new();
        if self.variable_mass {
            v.push("tmd_mass".to_string());
        }
        for i in 0..self.layout.len() {
            v.push(format!("tmd[{i}].f"));
            v.push(format!("tmd[{i}].zeta"));
        }
        v
    }

    fn variable_units(&self) -> Vec<&'static str> {
        let mut v = Vec::new();
        if self.variable_mass {
            v.push("kg");
        }
        v.resize(v.len() + 2 * self.layout.len(), "");
        v
    }

    fn warnings(&self) -> Vec<String> {
        match &self.inner {
            Inner::Deterministic(p) => p.warnings(),
            Inner::Robust(p) => p.warnings(),
        }
    }

    fn objectives(&self) -> &[ParetoObjective] {
        &self.objectives
    }

    fn values(&self, x: &[f64]) -> Result<Vec<f64>, EvalError> {
        self.values_of(x).map_err(EvalError::from)
    }

    /// Each TMD's mass (kg), stiffness (N/m) and damping (N·s/m) of design `x`: what a
    /// designer builds (no simulation).
    fn details(&self, x: &[f64]) -> serde_json::Map<String, serde_json::Value> {
        let mut m = serde_json::Map::new();
        for (i, t) in self.tmds_at(x).iter().enumerate() {
            m.insert(format!("tmd[{i}].mass_kg"), t.mass.into());
            m.insert(format!("tmd[{i}].k_n_m"), t.k.into());
            m.insert(format!("tmd[{i}].c_ns_m"), t.c.into());
        }
        m
    }
}

#[cfg(test)]
mod tests;
