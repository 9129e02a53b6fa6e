//! A single crossing as `tmdopt simulate` reads it (`SimulateConfig`: `[bridge]`,
//! `[vehicle]` or `[[vehicles]]`, `[road]`, `[[tmd]]`), and the parts a crossing is
//! built from (`Parts`), shared with the problem's config.

use serde::{Deserialize, Serialize};

use super::super::model::beam::Beam;
use super::super::model::en1991::LoadDistribution;
use super::super::model::road::Road;
use super::super::model::system::{Contact, Crossing, Extent, Tmd};
use super::super::model::timestep::auto_dt;
use super::super::model::vehicle::Vehicle;
use super::super::time_step::TimeStep;
use super::track::{surface, TrackConfig};
use super::{is_zero, BeamConfig, RoadConfig, VehicleConfig};
use crate::build::Files;
use crate::error::ConfigError;

/// One `[[tmd]]` of a crossing: a TMD with given properties.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TmdConfig {
    /// 1-based node.
    pub node: usize,
    /// Mass (kg).
    pub mass: f64,
    /// Stiffness (N/m).
    pub k: f64,
    /// Damping (N·s/m).
    pub c: f64,
}

impl From<TmdConfig> for Tmd {
    fn from(t: TmdConfig) -> Tmd {
        Tmd {
            at: t.node,
            mass: t.mass,
            k: t.k,
            c: t.c,
        }
    }
}

impl From<Tmd> for TmdConfig {
    fn from(t: Tmd) -> TmdConfig {
        TmdConfig {
            node: t.at,
            mass: t.mass,
            k: t.k,
            c: t.c,
        }
    }
}

/// One crossing (`tmdopt simulate`); an empty file is the paper case without TMD.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulateConfig {
    /// Vehicle speed (m/s). Defaults to 25.
    pub speed: f64,
    /// Time step (s), or `"auto"`: the largest step that resolves every mode that
    /// matters ([`crate::bridge::model::timestep::auto_dt`]). Defaults to 0.002.
    pub dt: TimeStep,
    /// Tyre contact: `bilateral` (default, the paper's model: a tyre may pull on the
    /// surface) or `unilateral` (a tyre carries no tension and leaves the surface while
    /// its force (N) would be negative).
    pub contact: Contact,
    /// `[bridge]`. Defaults to the paper's bridge.
    pub bridge: BeamConfig,
    /// `[vehicle]`. Defaults to the paper's truck.
    pub vehicle: VehicleConfig,
    /// `[[vehicles]]`: several vehicles one behind the other, instead of `[vehicle]`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub vehicles: Vec<VehicleEntry>,
    /// Road before the bridge on which the first axle starts, the vehicle at rest in
    /// static equilibrium there (m). Defaults to 0 (docs/MODEL.md §5: the front axle at the entrance).
    #[serde(skip_serializing_if = "is_zero")]
    pub approach_m: f64,
    /// Free vibration after the last axle leaves the bridge (s). Defaults to 0, and to two
    /// periods of the bridge's first mode with a train.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tail_s: Option<f64>,
    /// `[road]`.
    pub road: RoadConfig,
    /// `[track]`: the rail under a train of interacting coaches.
    #[serde(skip_serializing_if = "is_default_track")]
    pub track: TrackConfig,
    /// `[[tmd]]`. Defaults to none.
    pub tmd: Vec<TmdConfig>,
    /// Speed sweeps (`--speed-range`, `assess`) of a train of moving forces by
    /// superposition of its axles (the step-by-step peaks to rounding): `true`, `false`
    /// (step by step) or unset, wherever it applies. A single crossing's histories are
    /// always step by step.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub superposition: Option<bool>,
}

fn is_default_track(t: &TrackConfig) -> bool {
    *t == TrackConfig::default()
}

impl SimulateConfig {
    /// Whether the vehicle (or one of the vehicles) is a train of interacting coaches.
    pub fn interaction(&self) -> bool {
        self.vehicle.is_interaction() || self.vehicles.iter().any(|v| v.vehicle.is_interaction())
    }

    /// Whether a sweep of this config's crossing `c` runs by superposition; `true` on a
    /// vehicle with tyres is an error naming `superposition`.
    pub fn superposed(&self, c: &Crossing) -> Result<bool, ConfigError> {
        match (self.superposition, c.superposable()) {
            (Some(true), false) => Err(ConfigError::param(
                "superposition",
                "applies to trains of moving forces only (a vehicle on tyres runs step by \
                 step): set superposition = false",
            )),
            (on, applies) => Ok(on.unwrap_or(true) && applies),
        }
    }
}

impl Default for SimulateConfig {
    fn default() -> Self {
        Self {
            speed: 25.0,
            dt: TimeStep::Seconds(2e-3),
            contact: Contact::Bilateral,
            bridge: BeamConfig::default(),
            vehicle: VehicleConfig::default(),
            vehicles: Vec::new(),
            approach_m: 0.0,
            tail_s: None,
            road: RoadConfig::default(),
            track: TrackConfig::default(),
            tmd: Vec::new(),
            superposition: None,
        }
    }
}

impl SimulateConfig {
    /// The crossing and its TMDs; errors name fields relative to the file's root
    /// (`bridge.span`, `road.class`, `tmd[0].node`).
    pub fn build(&self, files: &dyn Files) -> Result<(Crossing, Vec<Tmd>), ConfigError> {
        super::track::check_damping(&self.bridge, self.interaction())?;
        let road = surface(&self.road, &self.track, self.interaction(), files)?;
        let crossing = self
            .parts()
            .crossing(road, self.speed, self.dt, files)?
            .with_contact(self.contact);
        let tmds: Vec<Tmd> = self.tmd.iter().map(|&t| t.into()).collect();
        super::super::model::system::check_tmds(crossing.beam(), &tmds)?;
        Ok((crossing, tmds))
    }
}

impl SimulateConfig {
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

/// One `[[vehicles]]` entry: a vehicle (`type` and its keys, as in `[vehicle]`) and
/// `gap`, the distance (m) between its first axle and the previous vehicle's last axle
/// (ignored for the first vehicle; default 0).
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleEntry {
    /// The vehicle.
    pub vehicle: VehicleConfig,
    /// Gap to the vehicle in front (m).
    pub gap: f64,
}

impl Serialize for VehicleEntry {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut v = serde_json::to_value(&self.vehicle).map_err(serde::ser::Error::custom)?;
        if let Some(m) = v.as_object_mut() {
            m.insert("gap".into(), serde_json::json!(self.gap));
        }
        v.serialize(s)
    }
}

impl<'de> Deserialize<'de> for VehicleEntry {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let mut m = serde_json::Map::<String, serde_json::Value>::deserialize(d)?;
        let gap = match m.remove("gap") {
            None => 0.0,
            Some(g) => g
                .as_f64()
                .ok_or_else(|| D::Error::custom(format!("gap: expected a number (m), got {g}")))?,
        };
        let vehicle = crate::build::params_from(&serde_json::Value::Object(m))
            .map_err(|e: ConfigError| D::Error::custom(e.to_string()))?;
        Ok(Self { vehicle, gap })
    }
}

/// The bridge and vehicles of a crossing as written: `[bridge]`, `[vehicle]` or
/// `[[vehicles]]`, `approach_m`, `tail_s`.
#[derive(Debug, Clone, Copy)]
pub struct Parts<'a> {
    /// `[bridge]`.
    pub bridge: &'a BeamConfig,
    /// `[vehicle]`.
    pub vehicle: &'a VehicleConfig,
    /// `[[vehicles]]`.
    pub vehicles: &'a [VehicleEntry],
    /// `approach_m` (m).
    pub approach_m: f64,
    /// `tail_s` (s).
    pub tail_s: Option<f64>,
}

impl Parts<'_> {
    /// The validated vehicle (a convoy for several; files for an `axles_file`) and
    /// whether it contains a train. Errors name `vehicle.<field>` or
    /// `vehicles[i].<field>`.
    pub fn vehicle(&self, files: &dyn Files) -> Result<(Vehicle, bool), ConfigError> {
        if self.vehicles.is_empty() {
            let v = self.vehicle.build(files).map_err(|e| e.under("vehicle"))?;
            return Ok((v, self.vehicle.is_train()));
        }
        if *self.vehicle != VehicleConfig::default() {
            return Err(ConfigError::param(
                "vehicles",
                "give either [vehicle] or [[vehicles]], not both",
            ));
        }
        let mut parts = Vec::with_capacity(self.vehicles.len());
        for (i, e) in self.vehicles.iter().enumerate() {
            let field = format!("vehicles[{i}]");
            if e.vehicle.is_interaction() {
                return Err(ConfigError::param(
                    format!("{field}.model"),
                    "a train with model = \"interaction\" runs alone, as [vehicle] (its coaches ride on [track], road vehicles on [road])",
                ));
            }
            tmdopt_structures::validate::non_negative("gap", e.gap, "m")
                .map_err(|e| e.under(&field))?;
            parts.push((e.vehicle.build(files).map_err(|e| e.under(&field))?, e.gap));
        }
        let train = self.vehicles.iter().any(|e| e.vehicle.is_train());
        Ok((Vehicle::convoy(parts), train))
    }

    /// The crossing on `road` at `speed` (m/s) with step `dt` (s, or `auto`: resolved
    /// from this bridge and vehicle by [`auto_dt`], whatever the speed and road).
    pub fn crossing(
        &self,
        road: Road,
        speed: f64,
        dt: TimeStep,
        files: &dyn Files,
    ) -> Result<Crossing, ConfigError> {
        let beam = self.bridge.check()?;
        let (vehicle, train) = self.vehicle(files)?;
        let vehicle = match self
            .bridge
            .load_distribution()
            .map_err(|e| e.under("bridge"))?
        {
            LoadDistribution::None => vehicle,
            d => vehicle
                .distributed(&d)
                .map_err(|e| ConfigError::from(e).under("bridge"))?,
        };
        let extent = extent(self.approach_m, self.tail_s, &beam, train);
        let cutoff = cutoff(self.bridge.acceleration_cutoff_hz, &beam, train);
        let dt = match dt {
            TimeStep::Seconds(s) => s,
            TimeStep::Auto => auto_dt(&beam, &vehicle, cutoff).0,
        };
        Ok(
            Crossing::with_extent(beam, vehicle, road, speed, dt, extent)?
                .with_acceleration_cutoff(cutoff),
        )
    }

    /// The step (s) that `dt` stands for on this bridge and vehicle ([`auto_dt`] for
    /// `auto`): resolved once for the crossings that share them.
    pub fn resolve_dt(&self, dt: TimeStep, files: &dyn Files) -> Result<f64, ConfigError> {
        Ok(match dt {
            TimeStep::Seconds(s) => s,
            TimeStep::Auto => {
                let beam = self.bridge.check()?;
                let (vehicle, train) = self.vehicle(files)?;
                let c = cutoff(self.bridge.acceleration_cutoff_hz, &beam, train);
                auto_dt(&beam, &vehicle, c).0
            }
        })
    }
}

/// The deck accelerations' cut-off (Hz): `acceleration_cutoff_hz` if given, EN 1991-2's
/// with a train, else none (every mode of the basis).
pub(crate) fn cutoff(given: Option<f64>, beam: &Beam, train: bool) -> Option<f64> {
    match (given, train) {
        (Some(f), _) => Some(f),
        (None, true) => Some(Crossing::en1991_acceleration_cutoff_hz(beam)),
        (None, false) => None,
    }
}

/// The extent of a crossing: `approach_m`, and `tail_s` or its default (two periods of
/// the first bridge mode with a train, else 0).
pub(crate) fn extent(approach_m: f64, tail_s: Option<f64>, beam: &Beam, train: bool) -> Extent {
    let tail_s = tail_s.unwrap_or_else(|| {
        if train {
            2.0 * 2.0 * std::f64::consts::PI / beam.omega1()
        } else {
            0.0
        }
    });
    Extent { approach_m, tail_s }
}
