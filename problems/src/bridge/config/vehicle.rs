//! `[vehicle]` (and each vehicle of a convoy or an envelope): a vehicle as written in a
//! config, built into the physics' [`Vehicle`]. Field paths are relative to the vehicle.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use tmdopt_structures::bridge::coach::{CoachParams, CoachSet, TrackSupport};
use tmdopt_structures::bridge::train::Train;
use tmdopt_structures::bridge::vehicle::{Truck, Vehicle};

use crate::build::{Files, NoFiles};
use crate::error::ConfigError;
use crate::tables::axles_csv;

/// The paper's truck as `[vehicle] type = "truck"` writes it (every field can be set).
pub type TruckConfig = Truck;

/// Vehicle as written in a config: `[vehicle] type = "truck" | "quarter-car" |
/// "sprung-mass" | "force" | "harmonic-force" | "train"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum VehicleConfig {
    /// The paper's 5-DOF truck.
    Truck(Truck),
    /// 2-DOF quarter car: sprung mass on a suspension over an unsprung mass on a tyre.
    QuarterCar {
        /// Sprung mass (kg).
        sprung_mass: f64,
        /// Unsprung mass (kg).
        unsprung_mass: f64,
        /// Suspension stiffness (N/m).
        suspension_k: f64,
        /// Suspension damping (N·s/m).
        #[serde(default)]
        suspension_c: f64,
        /// Tyre stiffness (N/m).
        tyre_k: f64,
        /// Tyre damping (N·s/m).
        #[serde(default)]
        tyre_c: f64,
    },
    /// 1-DOF sprung mass: a mass on a spring–damper that touches the surface.
    SprungMass {
        /// Mass (kg).
        mass: f64,
        /// Spring stiffness (N/m).
        k: f64,
        /// Damping (N·s/m).
        #[serde(default)]
        c: f64,
    },
    /// A moving constant force (no DOF).
    Force {
        /// Force magnitude, downward (N).
        load: f64,
    },
    /// A moving force with a harmonic part (no DOF): `load + amplitude·sin(2π f t +
    /// phase)`, downward, t from the start of the crossing; a pedestrian's pace.
    HarmonicForce {
        /// Static force, downward (N): a pedestrian's weight, 700 N (Sétra). Defaults to 0.
        #[serde(default)]
        load: f64,
        /// Amplitude of the harmonic part (N): 280 N for walking at the pace frequency
        /// (Sétra's 0.4 × 700 N).
        amplitude: f64,
        /// Its frequency (Hz): the pace, 1.6–2.4 Hz walking.
        frequency_hz: f64,
        /// Its phase at t = 0 (rad). Defaults to 0.
        #[serde(default)]
        phase: f64,
    },
    /// A train of moving forces: an HSLM-A train of EN 1991-2 Annex E or a real train of
    /// the library (`train`), or the axles of a CSV table `position,load` (m behind the
    /// first axle, N; `axles_file`).
    Train {
        /// `HSLM-A1` … `HSLM-A10`, `AVE`, `ICE2` or `Talgo350`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        train: Option<Train>,
        /// A CSV table of axles, instead of `train`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        axles_file: Option<PathBuf>,
        /// `moving-forces` (the default) or `interaction`: the axles as multibody
        /// coaches with suspensions on the rail (docs/MODEL.md §10).
        #[serde(default, skip_serializing_if = "TrainModel::is_moving_forces")]
        model: TrainModel,
        /// The coach of an interaction train: a named set (`ice3`, the default;
        /// `shinkansen-300`; `manchester-benchmark`) or a `[vehicle.coach]` table.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        coach: Option<CoachChoice>,
        /// An interaction train's track support under each wheelset, in series with the
        /// wheel–rail contact (N/m; `inf`: rigid track). Defaults to 1.6·10⁸ (80 kN/mm
        /// per wheel, ballasted track).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        track_stiffness: Option<f64>,
        /// Its damping (N·s/m). Defaults to 1.2·10⁵.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        track_damping: Option<f64>,
    },
}

/// How a train loads the bridge (`model`): a closed set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrainModel {
    /// Every axle a moving force of its static load (EN 1991-2's model).
    #[default]
    MovingForces,
    /// Coaches with bogies, suspensions and Hertz wheel contact, interacting with the
    /// bridge (train–bridge interaction).
    Interaction,
}

impl TrainModel {
    fn is_moving_forces(&self) -> bool {
        *self == TrainModel::MovingForces
    }
}

/// A coach: a named parameter set or every field given.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum CoachChoice {
    /// A named set of [`CoachSet`].
    Named(CoachSet),
    /// A `[vehicle.coach]` table.
    Table(CoachParams),
}

/// A name is one of [`CoachSet`]'s (the error lists them), a table a [`CoachParams`]
/// (its own errors, naming the field): an untagged enum would say only that neither
/// matched.
impl<'de> Deserialize<'de> for CoachChoice {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = CoachChoice;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a coach name (ice3, shinkansen-300, manchester-benchmark) or a table")
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<CoachChoice, E> {
                CoachSet::deserialize(serde::de::value::StrDeserializer::<E>::new(s))
                    .map(CoachChoice::Named)
                    .map_err(|_| {
                        E::custom(format!(
                            "unknown coach \"{s}\"; known: ice3, shinkansen-300, manchester-benchmark, or a [vehicle.coach] table"
                        ))
                    })
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<CoachChoice, A::Error> {
                CoachParams::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(CoachChoice::Table)
            }
        }
        d.deserialize_any(Visitor)
    }
}

impl Default for VehicleConfig {
    fn default() -> Self {
        VehicleConfig::Truck(Truck::default())
    }
}

impl VehicleConfig {
    /// Whether this is a train (`type = "train"`), of moving forces or interacting.
    pub fn is_train(&self) -> bool {
        matches!(self, VehicleConfig::Train { .. })
    }

    /// Whether this is a train of coaches interacting with the bridge
    /// (`model = "interaction"`).
    pub fn is_interaction(&self) -> bool {
        matches!(
            self,
            VehicleConfig::Train {
                model: TrainModel::Interaction,
                ..
            }
        )
    }

    /// A train of moving forces on `train`'s axles.
    pub fn moving_forces(train: Train) -> Self {
        VehicleConfig::Train {
            train: Some(train),
            axles_file: None,
            model: TrainModel::MovingForces,
            coach: None,
            track_stiffness: None,
            track_damping: None,
        }
    }

    /// The vehicle of train `t` in an envelope of `trains`: moving forces under the
    /// default `[vehicle]`, or, under a `[vehicle] type = "train"` that names no train
    /// (neither `train` nor `axles_file`), `t` with that vehicle's `model`, `coach` and
    /// track support: the template of an envelope of interacting trains. `None` for any
    /// other vehicle (an envelope's train replaces it, so it would be lost).
    ///
    /// ```
    /// use tmdopt_problems::bridge::config::VehicleConfig;
    /// use tmdopt_problems::bridge::model::train::{Hslm, Train};
    /// let template: VehicleConfig = serde_json::from_value(serde_json::json!(
    ///     {"type": "train", "model": "interaction", "coach": "shinkansen-300"})).unwrap();
    /// let a1 = template.of_train(Train::Hslm(Hslm::A1)).unwrap();
    /// assert!(a1.is_interaction());
    /// assert_eq!(VehicleConfig::default().of_train(Train::Hslm(Hslm::A1)),
    ///            Some(VehicleConfig::moving_forces(Train::Hslm(Hslm::A1))));
    /// assert_eq!(a1.of_train(Train::Hslm(Hslm::A2)), None);
    /// ```
    pub fn of_train(&self, t: Train) -> Option<Self> {
        match self {
            v if *v == VehicleConfig::default() => Some(Self::moving_forces(t)),
            VehicleConfig::Train {
                train: None,
                axles_file: None,
                ..
            } => self.with_train(t),
            _ => None,
        }
    }

    /// This train on `t`'s axles, keeping its `model`, `coach` and track support (the
    /// train or axle table it named is replaced); `None` for a vehicle that is not a
    /// train.
    pub fn with_train(&self, t: Train) -> Option<Self> {
        match self {
            VehicleConfig::Train {
                model,
                coach,
                track_stiffness,
                track_damping,
                ..
            } => Some(VehicleConfig::Train {
                train: Some(t),
                axles_file: None,
                model: *model,
                coach: coach.clone(),
                track_stiffness: *track_stiffness,
                track_damping: *track_damping,
            }),
            _ => None,
        }
    }

    /// Validates (positive masses and stiffnesses, non-negative damping) and builds the
    /// vehicle; errors name `vehicle.<field>`. An `axles_file` cannot be read here: use
    /// [`VehicleConfig::build`].
    pub fn check(&self) -> Result<Vehicle, ConfigError> {
        self.build(&NoFiles).map_err(|e| e.under("vehicle"))
    }

    /// [`VehicleConfig::check`] with an axle table read through `files`; errors name the
    /// field relative to the vehicle (`sprung_mass`, `axles_file`).
    pub fn build(&self, files: &dyn Files) -> Result<Vehicle, ConfigError> {
        let vehicle = match self {
            VehicleConfig::Truck(t) => Vehicle::truck(t),
            VehicleConfig::QuarterCar {
                sprung_mass,
                unsprung_mass,
                suspension_k,
                suspension_c,
                tyre_k,
                tyre_c,
            } => Vehicle::quarter_car(
                *sprung_mass,
                *unsprung_mass,
                *suspension_k,
                *suspension_c,
                *tyre_k,
                *tyre_c,
            ),
            VehicleConfig::SprungMass { mass, k, c } => Vehicle::sprung_mass(*mass, *k, *c),
            VehicleConfig::Force { load } => Vehicle::force(*load),
            VehicleConfig::HarmonicForce {
                load,
                amplitude,
                frequency_hz,
                phase,
            } => Vehicle::harmonic_force(*load, *amplitude, *frequency_hz, *phase),
            VehicleConfig::Train {
                train,
                axles_file,
                model,
                coach,
                track_stiffness,
                track_damping,
            } => {
                let axles = match (train, axles_file) {
                    (Some(t), None) => t.axles(),
                    (None, Some(p)) => {
                        let text = files.read_text(p).map_err(|e| {
                            ConfigError::param(
                                "axles_file",
                                format!("{}: cannot read: {e}", p.display()),
                            )
                        })?;
                        axles_csv(&text, &p.display().to_string())
                            .map_err(|e| ConfigError::param("axles_file", e.to_string()))?
                    }
                    _ => {
                        return Err(ConfigError::param(
                            "train",
                            "a train needs either `train` (HSLM-A1 … HSLM-A10, AVE, ICE2, Talgo350) or `axles_file`",
                        ))
                    }
                };
                let support = match (track_stiffness, track_damping) {
                    (Some(_), _) => Some("track_stiffness"),
                    (None, Some(_)) => Some("track_damping"),
                    (None, None) => None,
                }
                .filter(|_| *model == TrainModel::MovingForces);
                match (model, coach) {
                    (TrainModel::MovingForces, None) if support.is_none() => {
                        Ok(Vehicle::moving_forces("train", &axles))
                    }
                    (TrainModel::MovingForces, c) => {
                        return Err(ConfigError::param(
                            if c.is_some() { "coach" } else { support.unwrap_or("coach") },
                            "applies to model = \"interaction\"; a train of moving forces has no coaches",
                        ))
                    }
                    (TrainModel::Interaction, coach) => {
                        let params = match coach {
                            None => CoachSet::default().params(),
                            Some(CoachChoice::Named(s)) => s.params(),
                            Some(CoachChoice::Table(p)) => p.clone(),
                        };
                        params
                            .check()
                            .map_err(|e| ConfigError::from(e).under("coach"))?;
                        let d = TrackSupport::DEFAULT;
                        let support = TrackSupport {
                            stiffness: track_stiffness.unwrap_or(d.stiffness),
                            damping: track_damping.unwrap_or(d.damping),
                        };
                        Vehicle::train_interaction(&axles, &params, &support)
                    }
                }
            }
        };
        Ok(vehicle?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `type = "harmonic-force"` builds a moving force whose harmonic part is the
    /// config's, with the defaults of INPUTS.md (load 0, phase 0); bad values name the
    /// field under `vehicle`.
    #[test]
    fn a_harmonic_force_is_built_as_written() {
        let cfg = |v: serde_json::Value| -> VehicleConfig { serde_json::from_value(v).unwrap() };
        let v = cfg(serde_json::json!({"type": "harmonic-force", "load": 700.0,
            "amplitude": 280.0, "frequency_hz": 2.0}))
        .check()
        .unwrap();
        assert_eq!(v.kind, "harmonic-force");
        assert_eq!(v.axles.len(), 1);
        assert_eq!(v.axles[0].load, 700.0);
        assert!(v.axles[0].tyre.is_none());
        // sin(2π·2·0.125) = 1: the amplitude at a quarter period.
        assert_eq!(v.axles[0].forcing.dynamic(0.125), 280.0);
        let err = |v: serde_json::Value| cfg(v).check().err().unwrap().to_string();
        assert_eq!(
            err(
                serde_json::json!({"type": "harmonic-force", "amplitude": 280.0, "frequency_hz": -2.0})
            ),
            "vehicle.frequency_hz: must be a positive finite number (Hz), got -2"
        );
        assert_eq!(
            err(
                serde_json::json!({"type": "harmonic-force", "amplitude": 0.0, "frequency_hz": 2.0})
            ),
            "vehicle.amplitude: a force of zero load and zero amplitude loads nothing"
        );
    }

    /// `model = "interaction"` builds coaches from the axle table (HSLM-A1: 50 wheelsets,
    /// 22 bodies) with the named or tabled coach; coach keys on a train of moving forces
    /// and bad coach values are refused with the field named.
    #[test]
    fn an_interaction_train_is_built_as_written() {
        let cfg = |v: serde_json::Value| -> VehicleConfig { serde_json::from_value(v).unwrap() };
        let v = cfg(serde_json::json!({"type": "train", "train": "HSLM-A1",
            "model": "interaction", "coach": "shinkansen-300"}))
        .check()
        .unwrap();
        assert_eq!((v.axles.len(), v.bodies.len()), (50, 22));
        assert_eq!(v.mass[(v.bodies[0], v.bodies[0])], 41_750.0);
        let err = |v: serde_json::Value| cfg(v).check().err().unwrap().to_string();
        assert_eq!(
            err(serde_json::json!({"type": "train", "train": "HSLM-A1", "coach": "ice3"})),
            "vehicle.coach: applies to model = \"interaction\"; a train of moving forces has no coaches"
        );
        assert_eq!(
            err(serde_json::json!({"type": "train", "train": "HSLM-A1", "track_stiffness": 1e8})),
            "vehicle.track_stiffness: applies to model = \"interaction\"; a train of moving forces has no coaches"
        );
        let mut table = serde_json::to_value(CoachSet::Ice3.params()).unwrap();
        table["primary_k"] = serde_json::json!(-1.0);
        assert_eq!(
            err(serde_json::json!({"type": "train", "train": "HSLM-A1",
                "model": "interaction", "coach": table})),
            "vehicle.coach.primary_k: must be a positive finite number (N/m), got -1"
        );
        assert!(err(serde_json::json!({"type": "train", "train": "Talgo350",
            "model": "interaction"}))
        .contains("two-axle bogies"));
        let parse = |v: serde_json::Value| {
            serde_json::from_value::<VehicleConfig>(v)
                .unwrap_err()
                .to_string()
        };
        let e = parse(serde_json::json!({"type": "train", "train": "HSLM-A1",
            "model": "interaction", "coach": "ICE3"}));
        assert!(e.contains("unknown coach \"ICE3\"; known: ice3"), "{e}");
        let e = parse(serde_json::json!({"type": "train", "train": "HSLM-A1",
            "model": "interaction", "coach": {"body_mass": 1.0}}));
        assert!(e.contains("missing field `body_pitch_inertia`"), "{e}");
    }
}
