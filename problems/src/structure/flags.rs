//! The `simulate` and `design` flags, typed: the application's command line fills them,
//! each structure reads the ones it declares ([`super::Structure::flags`]).

use std::path::PathBuf;

use crate::bridge::config::{RoadClass, TmdConfig};
use crate::bridge::model::beam::Modes;
use crate::bridge::model::system::Contact;
use crate::bridge::speeds::SpeedRange;
use crate::bridge::time_step::TimeStep;

/// A flag of `tmdopt simulate` that not every structure takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flag {
    /// `--design FILE`.
    Design,
    /// `--speed` (m/s).
    Speed,
    /// `--dt` (s or `auto`).
    Dt,
    /// `--contact`.
    Contact,
    /// `--smooth`.
    Smooth,
    /// `--road-class`.
    RoadClass,
    /// `--road-seed`.
    RoadSeed,
    /// `--road-harmonics`.
    RoadHarmonics,
    /// `--tmd NODE:MASS:K:C`.
    Tmd,
    /// `--dense`.
    Dense,
    /// `--modes`.
    Modes,
    /// `--speed-range`.
    SpeedRange,
}

impl Flag {
    /// As written on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Flag::Design => "--design",
            Flag::Speed => "--speed",
            Flag::Dt => "--dt",
            Flag::Contact => "--contact",
            Flag::Smooth => "--smooth",
            Flag::RoadClass => "--road-class",
            Flag::RoadSeed => "--road-seed",
            Flag::RoadHarmonics => "--road-harmonics",
            Flag::Tmd => "--tmd",
            Flag::Dense => "--dense",
            Flag::Modes => "--modes",
            Flag::SpeedRange => "--speed-range",
        }
    }
}

/// The structure-specific flags of `tmdopt simulate` as given (unset: `None`, `false`,
/// empty).
#[derive(Debug, Clone, Default)]
pub struct SimulateFlags {
    /// `--design FILE`: the TMDs (and crossing) an optimisation found.
    pub design: Option<PathBuf>,
    /// `--speed` (m/s).
    pub speed: Option<f64>,
    /// `--dt`.
    pub dt: Option<TimeStep>,
    /// `--contact`.
    pub contact: Option<Contact>,
    /// `--smooth`.
    pub smooth: bool,
    /// `--road-class`.
    pub road_class: Option<RoadClass>,
    /// `--road-seed`.
    pub road_seed: Option<u64>,
    /// `--road-harmonics`.
    pub road_harmonics: Option<PathBuf>,
    /// `--tmd`, in order.
    pub tmd: Vec<TmdConfig>,
    /// `--dense`.
    pub dense: bool,
    /// `--modes`.
    pub modes: Option<Modes>,
    /// `--speed-range`.
    pub speed_range: Option<SpeedRange>,
}

impl SimulateFlags {
    /// The flags that are set, in the order of `--help`.
    pub fn set(&self) -> Vec<Flag> {
        [
            (self.design.is_some(), Flag::Design),
            (self.speed.is_some(), Flag::Speed),
            (self.dt.is_some(), Flag::Dt),
            (self.contact.is_some(), Flag::Contact),
            (self.smooth, Flag::Smooth),
            (self.road_class.is_some(), Flag::RoadClass),
            (self.road_seed.is_some(), Flag::RoadSeed),
            (self.road_harmonics.is_some(), Flag::RoadHarmonics),
            (!self.tmd.is_empty(), Flag::Tmd),
            (self.dense, Flag::Dense),
            (self.modes.is_some(), Flag::Modes),
            (self.speed_range.is_some(), Flag::SpeedRange),
        ]
        .into_iter()
        .filter_map(|(set, f)| set.then_some(f))
        .collect()
    }
}

/// A classical tuning rule of `tmdopt design`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TuningRule {
    /// Den Hartog (1956).
    DenHartog,
    /// Warburton (1982).
    Warburton,
    /// Sadek et al. (1997).
    Sadek,
    /// Tsai & Lin (1993).
    TsaiLin,
}

impl TuningRule {
    /// As written on the command line.
    pub fn name(self) -> &'static str {
        match self {
            TuningRule::DenHartog => "den-hartog",
            TuningRule::Warburton => "warburton",
            TuningRule::Sadek => "sadek",
            TuningRule::TsaiLin => "tsai-lin",
        }
    }
}

/// The flags of `tmdopt design`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignRequest {
    /// `--method`.
    pub method: TuningRule,
    /// `--mass` (kg).
    pub mass: Option<f64>,
    /// `--node` (1-based; bridges).
    pub node: Option<usize>,
    /// `--floor` (1 = lowest; buildings).
    pub floor: Option<usize>,
}
