//! Robust TMD design under uncertainty (docs/MODEL.md §6): the objective is a statistic of d_max
//! over a sample of random bridges, vehicles, speeds and roads.
//!
//! **Common random numbers.** The sample (S bridges, vehicles, speeds and road profiles)
//! is drawn once from the problem's seed when the problem is built, and every candidate
//! design is evaluated on the same S crossings, so designs are compared on equal terms
//! and a run is reproducible. Building a crossing is the expensive part (modes, road
//! inputs, static crossing), so it is done once per sample, in parallel; an evaluation is
//! then S fast crossings.
//!
//! With `refresh`, a new sample is drawn before every iteration instead (still one sample
//! for all candidates of an iteration), for less over-fitting to one sample. Costs from
//! different samples are not comparable (with S = 50 the sample mean's standard error is
//! a few per cent, more than the gaps between good designs), so the problem says its
//! objective varies and the executor re-evaluates the best design, and the optimiser its
//! leader or population, on every new sample before the iteration's candidates: designs
//! are only ever compared on the same sample, and the reported best cost is the best
//! design's statistic on the last sample. The final design is also reported on a fixed
//! validation sample (`validation_*` metrics), drawn from its own seed.
//!
//! **Distributions.** `normal` (mean = nominal unless given, standard deviation
//! `cov · mean`), truncated to physical values by redrawing any sample ≤ 0 (at most 1000
//! draws, then an error; the truncation raises the mean noticeably only for cov ≳ 0.3);
//! `lognormal` with median = nominal and coefficient of variation `cov` of the variable
//! itself: ln X ~ N(ln nominal, σ²) with σ = √ln(1 + cov²), so its mean is
//! nominal·√(1 + cov²); `uniform(min, max)`. For the truck's multi-valued
//! parameters (unsprung masses, suspension and tyre stiffnesses) one factor scales all
//! axles together. `tmd_detuning` is a factor on every TMD's stiffness (nominal 1).
//! Fresh road phases are drawn for every sample.
//!
//! ## References
//! - R. Y. Rubinstein, D. P. Kroese (2016). *Simulation and the Monte Carlo Method*,
//!   3rd ed., §5.2 (common random numbers). Wiley.

mod sample;
mod variable;

use std::sync::{Arc, OnceLock, RwLock};

use rayon::prelude::*;
use tmdopt_algorithms::stats::mean_std;
use tmdopt_algorithms::{Bounds, EvalError, Problem};

use super::model::system::{Contact, Crossing, Tmd};
use super::objective::{summarise, tmd_variable_names, tmd_variable_units, Performance, TmdSpec};
use crate::error::{eval_error, ConfigError};
use tmdopt_structures::ModelError;

use sample::{build_members, Member};
pub use sample::{draw_sample, Nominal};
pub use variable::{Distribution, Parameter, Statistic, Variable};

/// Summary of a design over a sample.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleStats {
    /// d_max of every member (m).
    pub d_max: Vec<f64>,
    /// DAF of every member.
    pub daf: Vec<f64>,
}

/// How to redraw the sample every iteration (`refresh = true`).
#[derive(Debug, Clone)]
struct Refresh {
    nominal: Nominal,
    variables: Vec<Variable>,
    samples: usize,
    seed: u64,
}

/// The robust bridge–TMD problem.
#[derive(Debug)]
pub struct RobustBridgeTmd {
    tmds: Vec<TmdSpec>,
    bounds: Vec<Bounds>,
    members: RwLock<Arc<Vec<Member>>>,
    statistic: Statistic,
    refresh: Option<Refresh>,
    /// The fixed validation sample of a refreshed run, built on first use.
    validation: OnceLock<Result<Vec<Member>, ConfigError>>,
    /// Time-step caveats of the nominal crossing.
    warnings: Vec<String>,
    /// Tyre contact model of every member.
    contact: Contact,
}

/// Mixed into the seed of the validation sample, so that it differs from every
/// iteration's sample.
const VALIDATION_SALT: u64 = 0x7A11_DA7E_5EED_0001;

impl RobustBridgeTmd {
    /// Builds the problem: validates the TMDs and variables, draws the sample, builds its
    /// crossings and static crossings.
    pub fn new(
        nominal: &Nominal,
        tmds: Vec<TmdSpec>,
        variables: &[Variable],
        samples: usize,
        statistic: Statistic,
        seed: u64,
    ) -> Result<Self, ConfigError> {
        if samples == 0 {
            return Err(ConfigError::param(
                "uncertainty.samples",
                "must be at least 1, got 0",
            ));
        }
        match statistic {
            Statistic::Quantile(q) if !(0.0..=1.0).contains(&q) => {
                return Err(ConfigError::param(
                    "uncertainty.quantile",
                    format!("must be in [0, 1], got {q}"),
                ))
            }
            Statistic::MeanPlusStd(k) if !k.is_finite() => {
                return Err(ConfigError::param(
                    "uncertainty.kappa",
                    format!("must be finite, got {k}"),
                ))
            }
            _ => {}
        }
        for (i, v) in variables.iter().enumerate() {
            v.check()
                .map_err(|e| e.under(&format!("uncertainty.variable[{i}]")))?;
        }
        // The nominal problem validates the TMDs and bounds once.
        let nominal_crossing = Crossing::with_extent(
            nominal.bridge.check()?,
            nominal.vehicle.check()?,
            nominal.road.generate().map_err(|e| e.under("road"))?,
            nominal.speed,
            nominal.dt,
            nominal.extent,
        )?
        .with_contact(nominal.contact);
        let nominal_problem = super::objective::BridgeTmd::new(
            nominal_crossing,
            tmds.clone(),
            super::objective::Objective::MaxDeflection,
            false,
        )?;
        let bounds = nominal_problem.bounds().to_vec();
        let warnings = nominal_problem.warnings();
        let members = build_members(nominal, variables, samples, seed)?;
        Ok(Self {
            tmds,
            bounds,
            members: RwLock::new(Arc::new(members)),
            statistic,
            refresh: None,
            validation: OnceLock::new(),
            warnings,
            contact: nominal.contact,
        })
    }

    /// Draws a fresh sample before every iteration after the first (seed derived from the
    /// problem's seed and the iteration), instead of keeping one sample for the run. Every
    /// candidate of an iteration still sees the same sample.
    pub fn with_refresh(mut self, nominal: &Nominal, variables: &[Variable], seed: u64) -> Self {
        let samples = self.samples();
        self.refresh = Some(Refresh {
            nominal: nominal.clone(),
            variables: variables.to_vec(),
            samples,
            seed,
        });
        self
    }

    fn current(&self) -> Arc<Vec<Member>> {
        self.members
            .read()
            .map(|m| Arc::clone(&m))
            .unwrap_or_else(|e| Arc::clone(&e.into_inner()))
    }

    /// Sample size S.
    pub fn samples(&self) -> usize {
        self.current().len()
    }

    /// The TMDs being designed.
    pub fn tmd_specs(&self) -> &[TmdSpec] {
        &self.tmds
    }

    /// Whether a new sample is drawn every iteration.
    pub fn refreshes(&self) -> bool {
        self.refresh.is_some()
    }

    /// d_max and DAF of design `x` (`None`: no TMD at all) on every member of the current
    /// sample.
    pub fn sample_stats(&self, x: Option<&[f64]>) -> Result<SampleStats, ConfigError> {
        self.stats_on(&self.current(), x)
    }

    /// d_max and DAF of design `x` on the fixed validation sample of a refreshed run (the
    /// same size as the iterations' samples, from its own seed); `None` without refresh,
    /// where the one sample is the run's.
    pub fn validation_stats(&self, x: Option<&[f64]>) -> Option<Result<SampleStats, ConfigError>> {
        Some(match self.validation_members()? {
            Ok(m) => self.stats_on(m, x),
            Err(e) => Err(e.clone()),
        })
    }

    /// The validation sample of a refreshed run (built on first use).
    fn validation_members(&self) -> Option<&Result<Vec<Member>, ConfigError>> {
        let r = self.refresh.as_ref()?;
        Some(self.validation.get_or_init(|| {
            build_members(
                &r.nominal,
                &r.variables,
                r.samples,
                r.seed ^ VALIDATION_SALT,
            )
        }))
    }

    fn stats_on(&self, members: &[Member], x: Option<&[f64]>) -> Result<SampleStats, ConfigError> {
        let mut out = SampleStats {
            d_max: Vec::with_capacity(members.len()),
            daf: Vec::with_capacity(members.len()),
        };
        for m in members {
            let d = self.d_max_on(m, x)?;
            out.d_max.push(d);
            out.daf.push(d / m.d_static);
        }
        Ok(out)
    }

    /// The full [`Performance`] (d_max, DAF, acceleration, strokes, tyre forces) of design
    /// `x` (`None`: no TMD) on every member of the current sample, in sample order: full
    /// crossings, for reports (the objective needs only d_max).
    pub fn sample_performance(&self, x: Option<&[f64]>) -> Result<Vec<Performance>, ConfigError> {
        self.performance_on(&self.current(), x)
    }

    /// [`Performance`] of design `x` on every one of `members`, in order.
    fn performance_on(
        &self,
        members: &[Member],
        x: Option<&[f64]>,
    ) -> Result<Vec<Performance>, ConfigError> {
        members
            .par_iter()
            .map(|m| {
                let tmds = self.tmds_on(m, x);
                let r = m.crossing.simulate_with(&tmds, false)?;
                Ok(summarise(&r, m.d_static, &tmds))
            })
            .collect()
    }

    /// How many members of the current sample (and of the validation sample of a
    /// refreshed run) see a tyre lose contact with design `x` ([`Performance::contact_lost`]:
    /// a bilateral tyre pulls, a unilateral one leaves the road): full crossings, so this
    /// costs a sample's worth of simulations with contact forces.
    pub fn contact_lost_counts(&self, x: &[f64]) -> Result<(usize, Option<usize>), ConfigError> {
        let count = |members: &[Member]| -> Result<usize, ConfigError> {
            let perf = self.performance_on(members, Some(x))?;
            Ok(perf.iter().filter(|p| p.contact_lost()).count())
        };
        let current = count(&self.current())?;
        let validation = match self.validation_members() {
            Some(Ok(m)) => Some(count(m)?),
            Some(Err(e)) => return Err(e.clone()),
            None => None,
        };
        Ok((current, validation))
    }

    /// The statistic the problem minimises.
    pub fn statistic(&self) -> Statistic {
        self.statistic
    }

    /// The [`Performance`] of the TMDs `tmds` (any masses; each member's detuning
    /// applied to their stiffness) on every member of the current sample, in order: for
    /// the multi-objective problem.
    pub fn member_performances(&self, tmds: &[Tmd]) -> Result<Vec<Performance>, ConfigError> {
        self.current()
            .par_iter()
            .map(|m| {
                let detuned: Vec<Tmd> = tmds
                    .iter()
                    .map(|t| Tmd {
                        k: t.k * m.detuning,
                        ..*t
                    })
                    .collect();
                let r = m.crossing.simulate_with(&detuned, false)?;
                Ok(summarise(&r, m.d_static, &detuned))
            })
            .collect()
    }

    /// The cost from each member's d_max (m), in member order: the statistic of the
    /// sample's d_max and DAF. [`tmdopt_algorithms::SingleObjective::evaluate_batch`] and
    /// [`tmdopt_algorithms::Parts::combine_parts`] both end here, so they agree bit for bit.
    fn cost_of(&self, members: &[Member], d_max: Vec<f64>) -> f64 {
        let daf = d_max
            .iter()
            .zip(members)
            .map(|(d, m)| d / m.d_static)
            .collect();
        self.statistic.of(&SampleStats { d_max, daf })
    }

    /// d_max (m) of design `x` (`None`: no TMD) on one member.
    fn d_max_on(&self, m: &Member, x: Option<&[f64]>) -> Result<f64, ModelError> {
        m.crossing.d_max(&self.tmds_on(m, x))
    }

    /// d_max (m) of every design of `xs` on one member,
    /// [`LANES`](crate::bridge::model::system::LANES) at a time through its crossing
    /// ([`Crossing::d_max_batch`]: bit for bit `d_max_on` of each).
    fn d_max_batch_on(&self, m: &Member, xs: &[Vec<f64>]) -> Vec<Result<f64, ModelError>> {
        let designs: Vec<Vec<Tmd>> = xs.iter().map(|x| self.tmds_on(m, Some(x))).collect();
        m.crossing.d_max_batch(&designs)
    }

    /// The TMDs of design `x` (`None`: none) on one member, its detuning applied.
    fn tmds_on(&self, m: &Member, x: Option<&[f64]>) -> Vec<Tmd> {
        match x {
            Some(x) => self
                .tmds
                .iter()
                .enumerate()
                .map(|(i, t)| Tmd {
                    at: t.node,
                    mass: t.mass,
                    k: x[2 * i] * m.detuning,
                    c: x[2 * i + 1],
                })
                .collect(),
            None => Vec::new(),
        }
    }
}

/// The error of a part beyond the current sample's members.
fn no_member(part: usize) -> EvalError {
    EvalError::new(format!("no member {part} in the sample"))
}

impl Problem for RobustBridgeTmd {
    /// The name the user wrote: a robust problem is a `bridge-tmd` with uncertainty.
    fn name(&self) -> String {
        "bridge-tmd".into()
    }

    fn bounds(&self) -> &[Bounds] {
        &self.bounds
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

    fn objective(&self) -> tmdopt_algorithms::Objective<'_> {
        tmdopt_algorithms::Objective::Single(self)
    }

    fn as_parts(&self) -> Option<&dyn tmdopt_algorithms::Parts> {
        Some(self)
    }

    fn as_report(&self) -> Option<&dyn tmdopt_algorithms::Report> {
        Some(self)
    }

    /// Varies only when the sample is redrawn during the run (`refresh`).
    fn as_varying(&self) -> Option<&dyn tmdopt_algorithms::Varying> {
        self.refresh
            .is_some()
            .then_some(self as &dyn tmdopt_algorithms::Varying)
    }
}

impl tmdopt_algorithms::SingleObjective for RobustBridgeTmd {
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        let s = self.sample_stats(Some(x))?;
        Ok(self.statistic.of(&s))
    }

    /// Samples in the outer, parallel loop and candidates in the inner one: a member's
    /// precomputed crossing data stays in cache while every candidate of the population
    /// runs over it, [`LANES`](crate::bridge::model::system::LANES) candidates at a time
    /// ([`Crossing::d_max_batch`]), instead of streaming all S members from memory for
    /// each candidate. Each (candidate, member) result is bit for bit the one of
    /// [`tmdopt_algorithms::SingleObjective::evaluate`], and the statistics are gathered in member order, so the
    /// costs are identical.
    fn evaluate_batch(&self, xs: &[Vec<f64>], out: &mut [Result<f64, EvalError>]) {
        let members = self.current();
        let per_member: Vec<Vec<Result<f64, ModelError>>> = members
            .par_iter()
            .map(|m| self.d_max_batch_on(m, xs))
            .collect();
        for (i, o) in out.iter_mut().enumerate() {
            let mut d_max = Vec::with_capacity(members.len());
            let mut failed = None;
            for results in &per_member {
                match &results[i] {
                    Ok(d) => d_max.push(*d),
                    Err(e) => {
                        failed = Some(eval_error(e.clone()));
                        break;
                    }
                }
            }
            *o = match failed {
                Some(e) => Err(e),
                None => Ok(self.cost_of(&members, d_max)),
            };
        }
    }
}

impl tmdopt_algorithms::Parts for RobustBridgeTmd {
    /// One part per member of the current sample: a design's d_max on it.
    fn parts(&self) -> usize {
        self.current().len()
    }

    fn evaluate_part(&self, x: &[f64], part: usize) -> Result<Vec<f64>, EvalError> {
        let members = self.current();
        let m = members.get(part).ok_or_else(|| no_member(part))?;
        self.d_max_on(m, Some(x))
            .map(|d| vec![d])
            .map_err(eval_error)
    }

    /// The designs through the member's crossing [`LANES`](crate::bridge::model::system::LANES)
    /// at a time ([`Crossing::d_max_batch`]): bit for bit [`tmdopt_algorithms::Parts::evaluate_part`].
    fn evaluate_part_batch(
        &self,

        xs: &[Vec<f64>],
        part: usize,
        out: &mut [Result<Vec<f64>, EvalError>],
    ) {
        let members = self.current();
        let Some(m) = members.get(part) else {
            out.iter_mut().for_each(|o| *o = Err(no_member(part)));
            return;
        };
        let chunk = crate::bridge::model::system::LANES;
        xs.par_chunks(chunk)
            .zip(out.par_chunks_mut(chunk))
            .for_each(|(xs, out)| {
                for (o, d) in out.iter_mut().zip(self.d_max_batch_on(m, xs)) {
                    *o = d.map(|d| vec![d]).map_err(eval_error);
                }
            });
    }

    fn combine_parts(&self, _x: &[f64], parts: &[Vec<f64>]) -> Result<f64, EvalError> {
        let members = self.current();
        if parts.len() != members.len() || parts.iter().any(|p| p.len() != 1) {
            return Err(EvalError::new(format!(
                "combine_parts: expected one d_max for each of {} members, got {} parts",
                members.len(),
                parts.len()
            )));
        }
        Ok(self.cost_of(&members, parts.iter().map(|p| p[0]).collect()))
    }
}

impl tmdopt_algorithms::Report for RobustBridgeTmd {
    /// The metrics, and how many members lost tyre contact with the design
    /// (`samples_contact_lost`, `validation_samples_contact_lost`), with a warning then.
    fn details(&self, x: &[f64]) -> serde_json::Map<String, serde_json::Value> {
        use serde_json::{json, Value};
        let mut out: serde_json::Map<String, Value> = self
            .metrics(x)
            .into_iter()
            .map(|(k, v)| (k, Value::from(v)))
            .collect();
        // The resolved basis (the most any member integrates: members differ only with
        // `mode_cutoff_hz`), so that a later change of the default cannot silently change
        // what a recorded result meant.
        let modes = self.current().iter().map(|m| m.crossing.modes()).max();
        out.insert("bridge_modes".into(), json!(modes));
        let mut warnings = self.warnings.clone();
        if let Ok((lost, validation)) = self.contact_lost_counts(x) {
            out.insert("samples_contact_lost".into(), json!(lost));
            if let Some(v) = validation {
                out.insert("validation_samples_contact_lost".into(), json!(v));
            }
            // Unilateral tyres that leave the road are the model at work, not a caveat.
            if lost > 0 && self.contact == Contact::Bilateral {
                warnings.push(format!(
                    "a tyre lost contact in {lost} of {} samples: those d_max values come \
                     from tyres glued to the road (bilateral contact)",
                    self.samples()
                ));
            }
        }
        if !warnings.is_empty() {
            out.insert("warnings".into(), json!(warnings));
        }
        out
    }

    /// The design on the current sample (the one its reported cost was computed on) and,
    /// for a refreshed run, on the fixed validation sample (`validation_*`).
    fn metrics(&self, x: &[f64]) -> Vec<(String, f64)> {
        let Ok(s) = self.sample_stats(Some(x)) else {
            return Vec::new();
        };
        let limit = super::performance::code_limit_daf(self.current()[0].crossing.beam().span());
        let mut out = summary("", &s, limit);
        if let Some(Ok(v)) = self.validation_stats(Some(x)) {
            out.extend(summary("validation_", &v, limit));
        }
        out
    }
}

impl tmdopt_algorithms::Varying for RobustBridgeTmd {
    fn start_iteration(&self, iteration: u64) -> Result<(), EvalError> {
        let Some(r) = &self.refresh else {
            return Ok(());
        };
        if iteration == 0 {
            return Ok(());
        }
        let seed = r.seed ^ iteration.wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let fresh = build_members(&r.nominal, &r.variables, r.samples, seed)?;
        match self.members.write() {
            Ok(mut m) => *m = Arc::new(fresh),
            Err(e) => *e.into_inner() = Arc::new(fresh),
        }
        Ok(())
    }
}
/// Sample size, mean and standard deviation of d_max (mm), mean DAF and the share of
/// members above the code's DAF limit, each name prefixed with `prefix`.
fn summary(prefix: &str, s: &SampleStats, limit: f64) -> Vec<(String, f64)> {
    let n = s.d_max.len() as f64;
    let (mean, std) = mean_std(&s.d_max);
    [
        ("samples", n),
        ("mean_dynamic_max_mm", mean * 1e3),
        ("std_dynamic_max_mm", std * 1e3),
        ("mean_daf", s.daf.iter().sum::<f64>() / n),
        (
            "share_daf_above_limit",
            s.daf.iter().filter(|d| **d > limit).count() as f64 / n,
        ),
    ]
    .into_iter()
    .map(|(k, v)| (format!("{prefix}{k}"), v))
    .collect()
}

#[cfg(test)]
mod tests;
