//! The TOML schema of the bridge problems (`[problem]` with `name = "bridge-tmd"`) and of
//! a single crossing (`tmdopt simulate`), with their validation.
//!
//! Closed sets (road class, objective, statistic, distribution, random parameter) are
//! serde enums. Paths to data files stay paths here: the library never reads files, it
//! asks the application through [`Files`] (see [`crate::build::BuildContext`]).
//! Errors name fields relative to the problem's section (`tmd[1].mass`,
//! `uncertainty.variable[0].cov`).

pub mod beam;
mod damping;
mod layout;
pub mod road;
pub mod simulate;
pub mod track;
pub mod uncertainty;
pub mod vehicle;

use serde::{Deserialize, Serialize};
use tmdopt_algorithms::Problem;

pub use beam::{BeamConfig, DampingRatio};
pub use road::{RoadClass, RoadConfig};
use simulate::extent;
pub use simulate::{Parts, SimulateConfig, TmdConfig, VehicleEntry};
pub use track::TrackConfig;
pub use uncertainty::{DistributionName, StatisticName, UncertaintyConfig, VariableConfig};
pub use vehicle::{TruckConfig, VehicleConfig};

pub use super::budget::{CountChoice, MassBudgetConfig};
use super::limits::LimitsConfig;
use super::model::system::{Contact, Tmd};
use super::model::train::Train;
use super::model::trains::Trains;
use super::objective::{scenario, BridgeTmd, Objective, TmdSpec};
use super::parameters::Parameters;
use super::pareto::{BridgeTmdFront, FrontSettings, Inner, ParetoObjective};
pub use super::placement::NodeChoice;
use super::placement::Placement;
use super::robust::{Nominal, RobustBridgeTmd, Statistic, Variable};
use super::speeds::Speeds;
pub use super::spread::{MassDistribution, SpreadConfig};
use super::time_step::TimeStep;
use crate::build::{BuildContext, Files, ProblemConfig};
use crate::error::ConfigError;

pub use super::performance::code_limit_daf;

/// One `[[problem.tmd]]`: a TMD of fixed mass whose stiffness and damping are designed,
/// at a fixed node or at one chosen by the optimiser ([`crate::bridge::placement`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TmdDesignConfig {
    /// 1-based node, or `{ from, to }`: any moving node of the range (a design variable).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<NodeChoice>,
    /// The candidate nodes (a design variable), instead of `node`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nodes: Option<Vec<usize>>,
    /// Mass (kg).
    pub mass: f64,
    /// `[min, max]` stiffness (N/m).
    pub k_bounds: [f64; 2],
    /// `[min, max]` damping (N·s/m).
    pub c_bounds: [f64; 2],
}

/// What a `bridge-tmd` problem minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum ObjectiveName {
    /// d_max (mm).
    #[default]
    #[serde(
        rename = "d_max",
        alias = "d-max",
        alias = "dynamic-max",
        alias = "dynamic_max"
    )]
    DMax,
    /// d_max / d_static.
    #[serde(rename = "daf")]
    Daf,
    /// max |midspan acceleration| (m/s²).
    #[serde(rename = "acceleration")]
    Acceleration,
    /// The largest |vertical acceleration| of any deck node (m/s²), with the modes up to
    /// the acceleration cut-off (EN 1991-2 §6.4.6.5(3) for trains).
    #[serde(rename = "deck-acceleration", alias = "deck_acceleration")]
    DeckAcceleration,
    /// The largest |vertical acceleration| of any car body (m/s²; EN 1990 A2.4.4.3's
    /// passenger comfort): trains of interacting coaches (`model = "interaction"`).
    #[serde(rename = "car-body-acceleration", alias = "car_body_acceleration")]
    CarBodyAcceleration,
    /// d_max (mm) plus a penalty on TMD strokes above `stroke_limit`.
    #[serde(rename = "stroke-limited", alias = "stroke_limited")]
    StrokeLimited,
}

/// `[problem]` of `name = "bridge-tmd"`. Defaults: the paper case, scenario 1, class C,
/// road seed 0, 25 m/s, objective `d_max`, bilateral tyre contact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BridgeTmdConfig {
    /// docs/MODEL.md §4 layout 1, 2 or 3; unset with `[[problem.tmd]]`, else 1.
    pub scenario: Option<u32>,
    /// An explicit TMD list instead of a scenario.
    pub tmd: Vec<TmdDesignConfig>,
    /// `[problem.spread]`: `count` TMDs with a frequency spread instead of a scenario or
    /// a TMD list, designed by their centre frequency ratio, bandwidth and damping ratio
    /// ([`super::spread`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spread: Option<SpreadConfig>,
    /// `[problem.mass_budget]`: up to `count` TMDs sharing `total_mass`, their tuning,
    /// mass shares, nodes and number designed ([`super::budget`]), instead of a
    /// scenario, a TMD list or a spread.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_budget: Option<MassBudgetConfig>,
    /// Vehicle speed (m/s). Defaults to 25.
    pub speed: f64,
    /// An envelope over speeds (m/s): `{ from, to, step }` or a list, replacing `speed`;
    /// the cost is the largest over all speeds (and `trains`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speeds: Option<Speeds>,
    /// An envelope over trains (`["HSLM-A1", …]`, or the real trains `AVE`, `ICE2`,
    /// `Talgo350`), or `"HSLM"` (EN 1991-2's HSLM-A1 … A10), each replacing the vehicle;
    /// the cost is the largest over all trains (and `speeds`). Moving forces, or the
    /// `model`, `coach` and track support of a `[problem.vehicle] type = "train"` that
    /// names no train.
    #[serde(skip_serializing_if = "Trains::is_empty")]
    pub trains: Trains,
    /// Time step (s), or `"auto"`: the largest step that resolves every mode that
    /// matters ([`crate::bridge::model::timestep::auto_dt`]). Defaults to 0.002.
    pub dt: TimeStep,
    /// Tyre contact: `bilateral` (default, the paper's model: a tyre may pull on the
    /// surface) or `unilateral` (a tyre carries no tension and leaves the surface while
    /// its force (N) would be negative). Also used by the robust problem's sample.
    pub contact: Contact,
    /// `d_max` (mm, default), `daf`, `acceleration` (midspan, m/s²), `deck-acceleration`
    /// (any deck node, m/s²), `car-body-acceleration` (any car body of an interaction
    /// train, m/s²) or `stroke-limited`.
    pub objective: ObjectiveName,
    /// Stroke limit for `stroke-limited` (m).
    pub stroke_limit: Option<f64>,
    /// Penalty weight for `stroke-limited`. Defaults to 100.
    pub stroke_penalty: f64,
    /// `[problem.constraints]`: limits on the response (`max_stroke_mm`,
    /// `max_deflection_mm`, `max_acceleration_m_s2`, `max_deck_acceleration_m_s2`,
    /// `max_car_body_acceleration_m_s2`) as constraints of the design, not penalties
    /// ([`crate::bridge::limits`]). Defaults to none.
    #[serde(skip_serializing_if = "LimitsConfig::is_empty")]
    pub constraints: LimitsConfig,
    /// Put the Den Hartog and Warburton designs in the initial population. Defaults to false.
    pub seed_classical: bool,
    /// Evaluate trains by superposition of their axles (the step-by-step numbers to
    /// rounding, about 20× faster): `true`, `false` (step by step) or unset, superposition
    /// wherever it applies (trains of moving forces).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub superposition: Option<bool>,
    /// `[problem.road]`.
    pub road: RoadConfig,
    /// `[problem.track]`: the rail under a train of interacting coaches.
    #[serde(skip_serializing_if = "is_default_track")]
    pub track: TrackConfig,
    /// `[problem.bridge]`.
    pub bridge: BeamConfig,
    /// `[problem.vehicle]`.
    pub vehicle: VehicleConfig,
    /// `[[problem.vehicles]]`: several vehicles one behind the other, instead of
    /// `[problem.vehicle]`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub vehicles: Vec<VehicleEntry>,
    /// Road before the bridge on which the first axle starts (m). Defaults to 0.
    #[serde(skip_serializing_if = "is_zero")]
    pub approach_m: f64,
    /// Free vibration after the last axle leaves the bridge (s). Defaults to 0, and to two
    /// periods of the bridge's first mode with a train.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tail_s: Option<f64>,
    /// `[problem.uncertainty]`: makes the problem robust (a statistic over a random
    /// sample). Defaults to none (deterministic).
    pub uncertainty: Option<UncertaintyConfig>,
    /// Several objectives instead of `objective` (2 or 3 of `tmd-mass`, `dynamic-max`,
    /// `daf`, `deck-acceleration`, `stroke`): a multi-objective problem whose variables
    /// are the TMDs' frequency and damping ratios (and their total mass with
    /// `mass_bounds`); see [`super::pareto`]. Defaults to none (one objective).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub objectives: Option<Vec<ParetoObjective>>,
    /// `[min, max]` total TMD mass as fractions of the bridge's mass (e.g. [0.005, 0.10])
    /// for `objectives`: makes the mass a design variable. Defaults to the layout's masses.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_bounds: Option<[f64; 2]>,
    /// `[min, max]` TMD frequency / bridge's first frequency for `objectives`. Defaults
    /// to [0.5, 1.5].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frequency_ratio_bounds: Option<[f64; 2]>,
    /// `[min, max]` TMD damping ratio for `objectives`. Defaults to [0, 0.5].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_ratio_bounds: Option<[f64; 2]>,
}

impl Default for BridgeTmdConfig {
    fn default() -> Self {
        Self {
            scenario: None,
            tmd: Vec::new(),
            spread: None,
            mass_budget: None,
            speed: 25.0,
            speeds: None,
            trains: Trains::default(),
            dt: TimeStep::Seconds(2e-3),
            contact: Contact::Bilateral,
            objective: ObjectiveName::DMax,
            stroke_limit: None,
            stroke_penalty: 100.0,
            constraints: LimitsConfig::default(),
            seed_classical: false,
            superposition: None,
            road: RoadConfig::default(),
            track: TrackConfig::default(),
            bridge: BeamConfig::default(),
            vehicle: VehicleConfig::default(),
            vehicles: Vec::new(),
            approach_m: 0.0,
            tail_s: None,
            uncertainty: None,
            objectives: None,
            mass_bounds: None,
            frequency_ratio_bounds: None,
            damping_ratio_bounds: None,
        }
    }
}

/// The catalogue's builder of `bridge-tmd`: deterministic, robust or a front.
impl ProblemConfig for BridgeTmdConfig {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Problem>, ConfigError> {
        self.build_problem(ctx.seed, ctx.files)
    }
}

impl BridgeTmdConfig {
    /// The problem the config asks for: robust when `[problem.uncertainty]` is given
    /// (its sample drawn from `uncertainty.seed`, else `run_seed`), else deterministic.
    pub fn build_problem(
        &self,
        run_seed: u64,
        files: &dyn Files,
    ) -> Result<Box<dyn tmdopt_algorithms::Problem>, ConfigError> {
        for (key, given, what) in [
            ("spread", self.spread.is_some(), "a frequency spread"),
            ("mass_budget", self.mass_budget.is_some(), "a mass budget"),
        ] {
            if given && (self.objectives.is_some() || self.uncertainty.is_some()) {
                return Err(ConfigError::param(
                    key,
                    format!(
                        "{what} is a design of the deterministic single-objective problem; a \
                         robust or multi-objective problem does not take it yet"
                    ),
                ));
            }
        }
        if !self.constraints.is_empty() && (self.objectives.is_some() || self.uncertainty.is_some())
        {
            return Err(ConfigError::param(
                "constraints",
                "limits are constraints of the deterministic single-objective problem; a \
                 robust or multi-objective problem does not take them yet",
            ));
        }
        let Some(objectives) = &self.objectives else {
            for (key, given) in [
                ("mass_bounds", self.mass_bounds.is_some()),
                (
                    "frequency_ratio_bounds",
                    self.frequency_ratio_bounds.is_some(),
                ),
                ("damping_ratio_bounds", self.damping_ratio_bounds.is_some()),
            ] {
                if given {
                    return Err(ConfigError::param(
                        key,
                        "only with `objectives` (a multi-objective problem)",
                    ));
                }
            }
            return match &self.uncertainty {
                None => Ok(Box::new(self.build(files)?)),
                Some(u) => Ok(Box::new(self.build_robust(u, run_seed)?)),
            };
        };
        if self.objective != ObjectiveName::default() {
            return Err(ConfigError::param(
                "objective",
                "give either `objective` (one) or `objectives` (several), not both",
            ));
        }
        let inner = match &self.uncertainty {
            None => Inner::Deterministic(Box::new(self.build(files)?)),
            Some(u) => Inner::Robust(Box::new(self.build_robust(u, run_seed)?)),
        };
        let beam = self.bridge.check()?;
        let settings = FrontSettings {
            objectives,
            mass_bounds: self.mass_bounds,
            frequency_ratio_bounds: self.frequency_ratio_bounds.unwrap_or([0.5, 1.5]),
            damping_ratio_bounds: self.damping_ratio_bounds.unwrap_or([0.0, 0.5]),
            omega1: beam.omega1(),
            bridge_mass: beam.total_mass(),
        };
        Ok(Box::new(crate::front::Front(BridgeTmdFront::new(
            inner,
            self.specs()?,
            settings,
        )?)))
    }

    /// Validates and builds the robust problem.
    pub fn build_robust(
        &self,
        u: &UncertaintyConfig,
        run_seed: u64,
    ) -> Result<RobustBridgeTmd, ConfigError> {
        if self.vehicle.is_interaction() || self.vehicles.iter().any(|v| v.vehicle.is_interaction())
        {
            return Err(ConfigError::param(
                "vehicle.model",
                "a robust problem draws ISO 8608 road profiles; \"interaction\" trains run on [track], not with [problem.uncertainty] yet",
            ));
        }
        let road = self.road.profile().map_err(|e| e.under("road"))?;
        let variables: Vec<Variable> = u
            .variable
            .iter()
            .enumerate()
            .map(|(i, v)| {
                v.check()
                    .map_err(|e| e.under(&format!("uncertainty.variable[{i}]")))
            })
            .collect::<Result<_, _>>()?;
        let limit = u.daf_limit.unwrap_or(code_limit_daf(self.bridge.span));
        let statistic = match u.statistic {
            StatisticName::Mean => Statistic::Mean,
            StatisticName::MeanPlusStd => Statistic::MeanPlusStd(u.kappa),
            StatisticName::Quantile => Statistic::Quantile(u.quantile),
            StatisticName::Exceedance => Statistic::Exceedance(limit),
        };
        if !self.vehicles.is_empty() {
            return Err(ConfigError::param(
                "vehicles",
                "a robust problem scatters one [problem.vehicle]; [[problem.vehicles]] is not supported there",
            ));
        }
        if self.speeds.is_some() || !self.trains.is_empty() {
            return Err(ConfigError::param(
                if self.speeds.is_some() {
                    "speeds"
                } else {
                    "trains"
                },
                "an envelope over speeds or trains is not supported with [problem.uncertainty]",
            ));
        }
        let beam = self.bridge.check()?;
        // `auto` from the nominal bridge and truck: every member keeps that step.
        let dt = self.parts().resolve_dt(self.dt, &crate::build::NoFiles)?;
        let nominal = Nominal {
            bridge: self.bridge.clone(),
            vehicle: self.vehicle.clone(),
            road,
            speed: self.speed,
            dt,
            contact: self.contact,
            extent: extent(self.approach_m, self.tail_s, &beam, self.vehicle.is_train()),
        };
        let seed = u.seed.unwrap_or(run_seed);
        let specs = self.specs()?;
        let p = RobustBridgeTmd::new(&nominal, specs, &variables, u.samples, statistic, seed)?;
        Ok(if u.refresh {
            p.with_refresh(&nominal, &variables, seed)
        } else {
            p
        })
    }

    /// The objective with its parameters; errors name `stroke_limit`, `stroke_penalty`.
    fn objective(&self) -> Result<Objective, ConfigError> {
        Ok(match self.objective {
            ObjectiveName::DMax => Objective::MaxDeflection,
            ObjectiveName::Daf => Objective::Daf,
            ObjectiveName::Acceleration => Objective::MaxAcceleration,
            ObjectiveName::DeckAcceleration => Objective::DeckAcceleration,
            ObjectiveName::CarBodyAcceleration => {
                let interaction = self.vehicle.is_interaction()
                    || self.vehicles.iter().any(|v| v.vehicle.is_interaction());
                if !interaction {
                    return Err(ConfigError::param(
                        "objective",
                        "\"car-body-acceleration\" needs a train of coaches: [problem.vehicle] \
                         type = \"train\" with model = \"interaction\"",
                    ));
                }
                Objective::CarBodyAcceleration
            }
            ObjectiveName::StrokeLimited => {
                let limit = self.stroke_limit.ok_or_else(|| {
                    ConfigError::param(
                        "stroke_limit",
                        "required by objective \"stroke-limited\" (m)",
                    )
                })?;
                if !(limit.is_finite() && limit > 0.0) {
                    return Err(ConfigError::param(
                        "stroke_limit",
                        format!("must be a positive length (m), got {limit}"),
                    ));
                }
                let weight = self.stroke_penalty;
                if !(weight.is_finite() && weight >= 0.0) {
                    return Err(ConfigError::param(
                        "stroke_penalty",
                        format!("must be >= 0, got {weight}"),
                    ));
                }
                Objective::StrokeLimited { limit, weight }
            }
        })
    }

    /// Validates and builds the deterministic problem (road tables read through `files`).
    pub fn build(&self, files: &dyn Files) -> Result<BridgeTmd, ConfigError> {
        if self.trains.is_code_selection() {
            self.trains.check_span(&self.bridge.check()?)?;
        }
        let (specs, placements, parameters) = self.layout_with_parameters()?;
        let interaction = self.vehicle.is_interaction()
            || self.vehicles.iter().any(|v| v.vehicle.is_interaction());
        track::check_damping(&self.bridge, interaction)?;
        let road = track::surface(&self.road, &self.track, interaction, files)?;
        let speeds = match &self.speeds {
            Some(s) => s.speeds("speeds")?,
            None => vec![self.speed],
        };
        let vehicles: Vec<(VehicleConfig, Option<String>)> = if self.trains.is_empty() {
            vec![(self.vehicle.clone(), None)]
        } else {
            self.trains
                .iter()
                .enumerate()
                .map(|(i, t)| Ok((self.train_vehicle(*t, i)?, Some(t.name()))))
                .collect::<Result<_, ConfigError>>()?
        };
        let mut crossings = Vec::with_capacity(vehicles.len() * speeds.len());
        for (vehicle, name) in &vehicles {
            let parts = Parts {
                vehicle,
                ..self.parts()
            };
            // `auto` depends on the bridge and the vehicle, not on the speed or road.
            let dt = TimeStep::Seconds(parts.resolve_dt(self.dt, files)?);
            for &speed in &speeds {
                let c = parts
                    .crossing(road.clone(), speed, dt, files)?
                    .with_contact(self.contact);
                crossings.push((c, name.clone()));
            }
        }
        let objective = self.objective()?;
        let limits = self.constraints.check(interaction)?;
        let problem = if crossings.len() == 1 {
            let (c, _) = crossings.pop().expect("one crossing");
            BridgeTmd::new(c, specs, objective, self.seed_classical)?
        } else {
            BridgeTmd::envelope(crossings, specs, objective, self.seed_classical)?
        };
        let problem = match parameters {
            Some(Parameters::Spread(s)) => problem.with_spread(s)?,
            Some(Parameters::Budget(b)) => problem.with_budget(b)?,
            None => problem.with_placements(placements)?,
        };
        problem
            .with_limits(limits)
            .with_superposition(self.superposition)
    }

    /// The vehicle of train `t` (the `i`-th of `trains`): moving forces, or interacting
    /// coaches after a `[problem.vehicle] type = "train"` template without a train
    /// ([`VehicleConfig::of_train`]); any other vehicle, or a convoy, is refused.
    fn train_vehicle(&self, t: Train, i: usize) -> Result<VehicleConfig, ConfigError> {
        let refused = || {
            ConfigError::param(
                "trains",
                "each train replaces the vehicle: remove [problem.vehicle] / [[problem.vehicles]], \
                 or keep a [problem.vehicle] type = \"train\" without `train` as the trains' \
                 model and coach",
            )
        };
        if !self.vehicles.is_empty() {
            return Err(refused());
        }
        let v = self.vehicle.of_train(t).ok_or_else(refused)?;
        // A train the coach model cannot hold (Talgo's single axles) is named here.
        if v.is_interaction() {
            v.check()
                .map_err(|e| ConfigError::param(format!("trains[{i}]"), e.to_string()))?;
        }
        Ok(v)
    }

    /// The bridge and vehicle part of the config.
    pub fn parts(&self) -> Parts<'_> {
        Parts {
            bridge: &self.bridge,
            vehicle: &self.vehicle,
            vehicles: &self.vehicles,
            approach_m: self.approach_m,
            tail_s: self.tail_s,
        }
    }
}

fn is_default_track(t: &TrackConfig) -> bool {
    *t == TrackConfig::default()
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

#[cfg(test)]
mod tests;
