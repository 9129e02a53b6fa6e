//! The `building-tmd` optimisation problem: the stiffness and damping (and optionally the
//! mass) of every TMD that minimise a response of the building to the ground motion.
//!
//! Design vector `x = (k₁, c₁[, m₁], k₂, c₂[, m₂], …)` (N/m, N·s/m, kg), the mass only for
//! TMDs with `mass_bounds`. Stationary excitation is solved exactly in the frequency
//! domain ([`super::stationary`]), records in the time domain ([`super::history`]);
//! over several (synthetic) records the objective is a statistic of the per-record value.
//! Objectives (displacements in mm):
//! - `rms-top-displacement`, `rms-drift` (the largest storey's): RMS over the stationary
//!   process, or over the samples of a record;
//! - `peak-top-displacement`, `peak-drift`, `peak-acceleration` (absolute, m/s²): records
//!   only;
//! - `stroke-limited`: the roof displacement (RMS or peak) times `1 + w·v²`,
//!   `v = max(0, s/limit − 1)`, `s` the largest TMD stroke of the same kind, as for the
//!   bridge.

use tmdopt_algorithms::stats::{mean_std, quantile};
use tmdopt_algorithms::{Bounds, EvalError, Problem, VariableType};

use super::classical::{tune, Rule};
use super::config::{
    Excitation, ExcitationType, FloorChoice, ObjectiveName, StatisticName, TmdDesignConfig,
};
use super::history::Propagator;
use super::limits::BuildingLimit;
pub use super::measures::{Measures, Summary};
use super::model::{rows_of, Building, Quantity, Tmd};
use super::stationary::rms;
use super::tmd_config::BuildingTmdConfig;
use crate::build::BuildContext;
use crate::error::ConfigError;
use tmdopt_structures::building::model::check_floor;
use tmdopt_structures::validate::{non_negative, positive};

/// The statistic over records.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Statistic {
    /// Mean.
    Mean,
    /// Mean + κ·(sample) standard deviation.
    MeanPlusStd(f64),
    /// Quantile q.
    Quantile(f64),
}

impl Statistic {
    fn of(self, v: &[f64]) -> f64 {
        match self {
            Statistic::Mean => v.iter().sum::<f64>() / v.len() as f64,
            Statistic::MeanPlusStd(k) => {
                let (m, s) = mean_std(v);
                m + k * if s.is_finite() { s } else { 0.0 }
            }
            Statistic::Quantile(q) => quantile(v, q),
        }
    }
}

/// The responses of `tmds` on `building` under `excitation`, one [`Summary`] per record
/// (one for stationary excitation).
pub fn respond(building: &Building, tmds: &[Tmd], excitation: &Excitation) -> Vec<Summary> {
    respond_to(building, tmds, excitation, None)
}

/// As [`respond`]; for records, only the response rows `active` are computed (the others
/// read 0 in the summary).
fn respond_to(
    building: &Building,
    tmds: &[Tmd],
    excitation: &Excitation,
    active: Option<&[usize]>,
) -> Vec<Summary> {
    let system = building.with_tmds(tmds);
    let nt = tmds.len();
    match excitation {
        Excitation::Stationary(s) => vec![Summary {
            rms: Measures::of(&rms(&system, s), building, nt),
            peak: Measures::NAN,
        }],
        Excitation::Records { dt, records } => {
            let p = Propagator::new(&system, *dt);
            let all: Vec<usize>;
            let active = match active {
                Some(a) => a,
                None => {
                    all = (0..p.responses()).collect();
                    &all
                }
            };
            records
                .iter()
                .map(|a| {
                    let h = p.run_rows(a, &[], active);
                    Summary {
                        rms: Measures::of(&h.rms, building, nt),
                        peak: Measures::of(&h.peak, building, nt),
                    }
                })
                .collect()
        }
    }
}

/// A checked objective.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Objective {
    RmsTop,
    RmsDrift,
    PeakTop,
    PeakDrift,
    PeakAcceleration,
    StrokeLimited { limit: f64, weight: f64 },
}

impl Objective {
    /// The response rows [`BuildingTmd::value`] reads: the only ones a record evaluation
    /// computes. Keep the two together.
    fn rows(self, n: usize, tmds: usize) -> Vec<usize> {
        match self {
            Objective::RmsTop | Objective::PeakTop => vec![n - 1],
            Objective::RmsDrift | Objective::PeakDrift => {
                rows_of(Quantity::Drift, n, tmds).collect()
            }
            Objective::PeakAcceleration => rows_of(Quantity::Acceleration, n, tmds).collect(),
            Objective::StrokeLimited { .. } => std::iter::once(n - 1)
                .chain(rows_of(Quantity::Stroke, n, tmds))
                .collect(),
        }
    }
}

/// One TMD of the problem: floor, fixed mass or mass bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TmdVar {
    /// Its floor, or the highest of its range when placed.
    floor: usize,
    mass: f64,
    mass_is_variable: bool,
    /// A placed TMD's range of floors and the index of its floor variable in `x`.
    placed: Option<(usize, usize, usize)>,
}

/// The `building-tmd` problem.
#[derive(Debug, Clone)]
pub struct BuildingTmd {
    building: Building,
    tmds: Vec<TmdVar>,
    bounds: Vec<Bounds>,
    names: Vec<String>,
    units: Vec<&'static str>,
    types: Vec<VariableType>,
    excitation: Excitation,
    objective: Objective,
    statistic: Statistic,
    initial: Vec<Vec<f64>>,
    /// The response rows the objective and the limits read.
    active: Vec<usize>,
    /// Limits as constraints ([`super::limits`]).
    limits: Vec<BuildingLimit>,
}

fn check_bounds(field: &str, b: [f64; 2], unit: &str) -> Result<Bounds, ConfigError> {
    non_negative(&format!("{field}[0]"), b[0], unit)?;
    non_negative(&format!("{field}[1]"), b[1], unit)?;
    if b[0] > b[1] {
        return Err(ConfigError::param(
            field,
            format!("min {} > max {} ({unit})", b[0], b[1]),
        ));
    }
    Bounds::new(b[0], b[1]).map_err(|e| ConfigError::param(field, e.to_string()))
}

/// The TMD of a config without `[[problem.tmd]]`: on the roof, 3% of the building's
/// mass, k up to a frequency ratio of 2 (`4 m_d ω₁²`), c up to `2 m_d ω₁` (a damping
/// ratio of about 1 at that ratio).
pub fn default_tmd_of(building: &Building) -> TmdDesignConfig {
    let mass = 0.03 * building.total_mass();
    let w1 = building.modes().omega[0];
    TmdDesignConfig {
        floor: FloorChoice::Floor(building.floors()),
        mass: Some(mass),
        k_bounds: [0.0, 4.0 * mass * w1 * w1],
        c_bounds: [0.0, 2.0 * mass * w1],
        mass_bounds: None,
    }
}

impl BuildingTmd {
    /// Validates the config (fields relative to `[problem]`) and builds the problem;
    /// reads a record or draws the synthetic records.
    pub fn new(cfg: &BuildingTmdConfig, ctx: &BuildContext<'_>) -> Result<Self, ConfigError> {
        let building = cfg.building.check()?;
        let n = building.floors();
        let default_tmd;
        let tmd_list = if cfg.tmd.is_empty() {
            default_tmd = [default_tmd_of(&building)];
            &default_tmd[..]
        } else {
            &cfg.tmd[..]
        };
        let mut tmds = Vec::new();
        let (mut bounds, mut names, mut units) = (Vec::new(), Vec::new(), Vec::new());
        for (i, t) in tmd_list.iter().enumerate() {
            let f = |k: &str| format!("tmd[{i}].{k}");
            let (floor, range) = match t.floor {
                FloorChoice::Floor(floor) => (check_floor(&f("floor"), floor, n)?, None),
                FloorChoice::Range(crate::range::IndexRange { from, to }) => {
                    if from == 0 || from > to || to > n {
                        return Err(ConfigError::param(
                            f("floor"),
                            format!(
                                "{{ from = {from}, to = {to} }} must be a range of floors in 1..={n}"
                            ),
                        ));
                    }
                    (to, Some((from, to)))
                }
            };
            bounds.push(check_bounds(&f("k_bounds"), t.k_bounds, "N/m")?);
            bounds.push(check_bounds(&f("c_bounds"), t.c_bounds, "N·s/m")?);
            names.extend([f("k"), f("c")]);
            units.extend(["N/m", "N·s/m"]);
            let (mass, variable) = match (t.mass, t.mass_bounds) {
                (_, Some(mb)) => {
                    let b = check_bounds(&f("mass_bounds"), mb, "kg")?;
                    positive(&format!("{}[0]", f("mass_bounds")), mb[0], "kg")?;
                    if let Some(m) = t.mass {
                        if !b.contains(m) {
                            return Err(ConfigError::param(
                                f("mass"),
                                format!("{m} kg is outside mass_bounds [{}, {}]", mb[0], mb[1]),
                            ));
                        }
                    }
                    bounds.push(b);
                    names.push(f("mass"));
                    units.push("kg");
                    (mb[0], true)
                }
                (Some(m), None) => (positive(&f("mass"), m, "kg")?, false),
                (None, None) => {
                    return Err(ConfigError::param(
                        f("mass"),
                        "required (kg), or give mass_bounds to design it",
                    ))
                }
            };
            tmds.push(TmdVar {
                floor,
                mass,
                mass_is_variable: variable,
                placed: range.map(|(from, to)| (from, to, 0)),
            });
        }
        // The floor variables of placed TMDs, after all the others.
        let mut types = vec![VariableType::Continuous; bounds.len()];
        for (i, t) in tmds.iter_mut().enumerate() {
            if let Some((from, to, at)) = t.placed.as_mut() {
                *at = bounds.len();
                bounds.push(Bounds {
                    lower: *from as f64,
                    upper: *to as f64,
                });
                names.push(format!("tmd[{i}].floor"));
                units.push("");
                types.push(VariableType::Integer);
            }
        }
        let time_domain = matches!(
            cfg.excitation.kind,
            ExcitationType::Record | ExcitationType::Synthetic
        );
        let objective = match cfg.objective {
            ObjectiveName::RmsTopDisplacement => Objective::RmsTop,
            ObjectiveName::RmsDrift => Objective::RmsDrift,
            o @ (ObjectiveName::PeakTopDisplacement
            | ObjectiveName::PeakDrift
            | ObjectiveName::PeakAcceleration) => {
                if !time_domain {
                    return Err(ConfigError::param(
                        "objective",
                        format!(
                            "{} needs a time-domain excitation (type \"record\" or \"synthetic\"); a stationary one gives RMS values (rms-top-displacement, rms-drift)",
                            serde_json::to_value(o).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default()
                        ),
                    ));
                }
                match o {
                    ObjectiveName::PeakTopDisplacement => Objective::PeakTop,
                    ObjectiveName::PeakDrift => Objective::PeakDrift,
                    _ => Objective::PeakAcceleration,
                }
            }
            ObjectiveName::StrokeLimited => {
                let Some(limit) = cfg.stroke_limit else {
                    return Err(ConfigError::param(
                        "stroke_limit",
                        "required by objective \"stroke-limited\" (m)",
                    ));
                };
                Objective::StrokeLimited {
                    limit: positive("stroke_limit", limit, "m")?,
                    weight: non_negative("stroke_penalty", cfg.stroke_penalty, "")?,
                }
            }
        };
        let statistic = match cfg.statistic {
            StatisticName::Mean => Statistic::Mean,
            StatisticName::MeanPlusStd => {
                Statistic::MeanPlusStd(non_negative("kappa", cfg.kappa, "")?)
            }
            StatisticName::Quantile => {
                let q = cfg.quantile;
                if !(0.0..=1.0).contains(&q) {
                    return Err(ConfigError::param(
                        "quantile",
                        format!("must be in [0, 1], got {q}"),
                    ));
                }
                Statistic::Quantile(q)
            }
        };
        let excitation = cfg.excitation.check(ctx.files, ctx.seed)?;
        let limits = cfg.constraints.check(building.heights().is_some())?;
        let mass_limited = limits.iter().any(|l| matches!(l, BuildingLimit::Mass(_)));
        if mass_limited && !tmds.iter().any(|t| t.mass_is_variable) {
            return Err(ConfigError::param(
                "constraints.max_mass",
                "limits a mass no design changes: give a TMD mass_bounds",
            ));
        }
        let mut active = objective.rows(n, tmds.len());
        for l in &limits {
            if let BuildingLimit::Response(m, _) = l {
                active.extend(m.rows(n, tmds.len()));
            }
        }
        active.sort_unstable();
        active.dedup();
        let mut p = Self {
            active,
            building,
            tmds,
            bounds,
            names,
            units,
            types,
            excitation,
            objective,
            statistic,
            initial: Vec::new(),
            limits,
        };
        if cfg.seed_classical {
            p.initial = Rule::ALL
                .iter()
                .filter_map(|&r| p.classical(r).ok())
                .collect();
        }
        Ok(p)
    }

    /// The building.
    pub fn building(&self) -> &Building {
        &self.building
    }

    /// The checked excitation.
    pub fn excitation(&self) -> &Excitation {
        &self.excitation
    }

    /// The design vector of `rule` (each TMD tuned to the first mode with its own mass),
    /// clamped to the bounds.
    pub fn classical(&self, rule: Rule) -> Result<Vec<f64>, ConfigError> {
        let mut x = Vec::new();
        let mut floors = Vec::new();
        for t in &self.tmds {
            // A placed TMD goes where the first mode moves most in its range.
            let floor = match t.placed {
                None => t.floor,
                Some((from, to, _)) => {
                    let phi = self.building.modes().shapes.column(0);
                    let floor = (from..=to)
                        .max_by(|&a, &b| phi[a - 1].abs().total_cmp(&phi[b - 1].abs()))
                        .unwrap_or(to);
                    floors.push(floor as f64);
                    floor
                }
            };
            let d = tune(&self.building, rule, t.mass, floor)?;
            let i = x.len();
            x.push(self.bounds[i].clamp(d.tmd.k));
            x.push(self.bounds[i + 1].clamp(d.tmd.c));
            if t.mass_is_variable {
                x.push(t.mass);
            }
        }
        x.extend(floors);
        Ok(x)
    }

    /// The TMDs of design `x`.
    pub fn tmds(&self, x: &[f64]) -> Vec<Tmd> {
        let mut i = 0;
        self.tmds
            .iter()
            .map(|t| {
                let (k, c) = (x[i], x[i + 1]);
                i += 2;
                let mass = if t.mass_is_variable {
                    i += 1;
                    x[i - 1]
                } else {
                    t.mass
                };
                let at = match t.placed {
                    // The evaluator hands whole numbers within the range; round anyway.
                    Some((from, to, j)) => (x[j].round() as usize).clamp(from, to),
                    None => t.floor,
                };
                Tmd { at, mass, k, c }
            })
            .collect()
    }

    /// The configured statistic of per-record values (the value itself for one).
    pub fn statistic_of(&self, values: &[f64]) -> f64 {
        self.statistic.of(values)
    }

    /// The responses of design `x`, one per record.
    pub fn summaries(&self, x: &[f64]) -> Vec<Summary> {
        respond(&self.building, &self.tmds(x), &self.excitation)
    }

    /// The objective's value for one record's (or the stationary) responses.
    pub fn value_of(&self, s: &Summary) -> f64 {
        let time = self.excitation.is_time_domain();
        match self.objective {
            Objective::RmsTop => s.rms.top * 1e3,
            Objective::RmsDrift => s.rms.drift * 1e3,
            Objective::PeakTop => s.peak.top * 1e3,
            Objective::PeakDrift => s.peak.drift * 1e3,
            Objective::PeakAcceleration => s.peak.acceleration,
            Objective::StrokeLimited { limit, weight } => {
                let (top, stroke) = if time {
                    (s.peak.top, s.peak.stroke)
                } else {
                    (s.rms.top, s.rms.stroke)
                };
                let v = (stroke / limit - 1.0).max(0.0);
                // No penalty inside the limit or without weight (not 0·∞ = NaN for the
                // infinite stroke of a TMD without a spring).
                let penalty = if v == 0.0 || weight == 0.0 {
                    0.0
                } else {
                    weight * v * v
                };
                top * 1e3 * (1.0 + penalty)
            }
        }
    }
}

impl Problem for BuildingTmd {
    fn name(&self) -> String {
        "building-tmd".into()
    }

    fn bounds(&self) -> &[Bounds] {
        &self.bounds
    }

    fn variable_names(&self) -> Vec<String> {
        self.names.clone()
    }

    fn variable_units(&self) -> Vec<&'static str> {
        self.units.clone()
    }

    fn variable_types(&self) -> Vec<VariableType> {
        self.types.clone()
    }

    fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        if let Excitation::Records { dt, .. } = self.excitation {
            // The integration is exact, but peaks are read at the samples: a step above a
            // tenth of the shortest period can miss up to ~5% of a peak.
            let f_max = self
                .building
                .frequencies_hz()
                .last()
                .copied()
                .unwrap_or(0.0);
            if dt * f_max > 0.1 {
                w.push(format!(
                    "excitation dt = {dt} s is more than a tenth of the building's shortest period ({:.3} s): peaks between samples may be missed by up to {:.1}% (1 − cos(π·dt·f)); excitation.output_substeps = N reads them N times per sample exactly",
                    1.0 / f_max,
                    (1.0 - (std::f64::consts::PI * dt * f_max).cos()) * 100.0
                ));
            }
        }
        w
    }

    fn initial_points(&self) -> Vec<Vec<f64>> {
        self.initial.clone()
    }

    fn objective(&self) -> tmdopt_algorithms::Objective<'_> {
        tmdopt_algorithms::Objective::Single(self)
    }

    fn as_report(&self) -> Option<&dyn tmdopt_algorithms::Report> {
        Some(self)
    }
}

impl BuildingTmd {
    /// The statistic of the objective over `summaries`; an error if it is not a number.
    fn cost_of(&self, summaries: &[Summary], x: &[f64]) -> Result<f64, EvalError> {
        let values: Vec<f64> = summaries.iter().map(|s| self.value_of(s)).collect();
        let v = self.statistic.of(&values);
        if v.is_nan() {
            return Err(EvalError::new(format!(
                "building-tmd: the objective is not a number at {x:?}"
            )));
        }
        Ok(v)
    }

    /// `g = q/L − 1` of `limit` for the TMDs `tmds` and their `summaries`: the measure
    /// the objective reads (peak for records, RMS for stationary motion), by the
    /// problem's statistic over the records.
    fn constraint(&self, limit: &BuildingLimit, tmds: &[Tmd], summaries: &[Summary]) -> f64 {
        match *limit {
            BuildingLimit::Mass(l) => tmds.iter().map(|t| t.mass).sum::<f64>() / l - 1.0,
            BuildingLimit::Response(m, l) => {
                let time = self.excitation.is_time_domain();
                let values: Vec<f64> = summaries
                    .iter()
                    .map(|s| m.of(if time { &s.peak } else { &s.rms }))
                    .collect();
                self.statistic.of(&values) / l - 1.0
            }
        }
    }

    /// The limits that are constraints.
    pub fn limits(&self) -> &[BuildingLimit] {
        &self.limits
    }
}

impl tmdopt_algorithms::SingleObjective for BuildingTmd {
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        let summaries = respond_to(
            &self.building,
            &self.tmds(x),
            &self.excitation,
            Some(&self.active),
        );
        self.cost_of(&summaries, x)
    }

    fn constraints(&self) -> usize {
        self.limits.len()
    }

    fn constraint_names(&self) -> Vec<String> {
        self.limits.iter().map(|l| l.name().to_string()).collect()
    }

    /// The cost and every limit's `g = q/L − 1`, from one response of the design.
    fn evaluate_constrained(&self, x: &[f64]) -> Result<tmdopt_algorithms::MultiValue, EvalError> {
        let tmds = self.tmds(x);
        let summaries = respond_to(&self.building, &tmds, &self.excitation, Some(&self.active));
        Ok(tmdopt_algorithms::MultiValue {
            objectives: vec![self.cost_of(&summaries, x)?],
            constraints: self
                .limits
                .iter()
                .map(|l| self.constraint(l, &tmds, &summaries))
                .collect(),
        })
    }
}

impl tmdopt_algorithms::Report for BuildingTmd {
    fn metrics(&self, x: &[f64]) -> Vec<(String, f64)> {
        let s = self.summaries(x);
        let mut m = Vec::new();
        let mut kinds = vec![("rms", s.iter().map(|s| s.rms).collect::<Vec<_>>())];
        if self.excitation.is_time_domain() {
            kinds.push(("peak", s.iter().map(|s| s.peak).collect()));
        }
        for (kind, measures) in kinds {
            // Means over the records of each measure, in report units.
            let mean = |f: fn(&Measures) -> f64| {
                measures.iter().map(f).sum::<f64>() / measures.len() as f64
            };
            m.extend([
                (format!("{kind}_top_displacement_mm"), mean(|v| v.top) * 1e3),
                (format!("{kind}_max_drift_mm"), mean(|v| v.drift) * 1e3),
                (
                    format!("{kind}_max_acceleration_m_s2"),
                    mean(|v| v.acceleration),
                ),
                (format!("{kind}_max_stroke_mm"), mean(|v| v.stroke) * 1e3),
                (
                    format!("{kind}_base_shear_kn"),
                    mean(|v| v.base_shear) * 1e-3,
                ),
            ]);
            if self.building.heights().is_some() {
                m.push((format!("{kind}_max_drift_ratio"), mean(|v| v.drift_ratio)));
            }
        }
        let bare = respond(&self.building, &[], &self.excitation);
        let bare_values: Vec<f64> = bare.iter().map(|s| self.value_of(s)).collect();
        m.push((
            "uncontrolled_objective".into(),
            self.statistic.of(&bare_values),
        ));
        for (i, t) in self.tmds(x).iter().enumerate() {
            if self.tmds[i].placed.is_some() {
                m.push((format!("tmd[{i}].floor"), t.at as f64));
            }
            let w1 = self.building.modes().omega[0];
            m.push((
                format!("tmd[{i}].frequency_ratio"),
                (t.k / t.mass).sqrt() / w1,
            ));
            m.push((
                format!("tmd[{i}].damping_ratio"),
                t.c / (2.0 * (t.k * t.mass).sqrt()),
            ));
        }
        m
    }
}

#[cfg(test)]
mod placement_tests;
