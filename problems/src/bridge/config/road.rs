//! `[road]` (and `[problem.road]`): the surface, smooth, an ISO 8608 class drawn from a
//! seed, or a table of harmonics or samples; with the tyre's contact patch.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::super::model::road::{class_gd0, IsoProfile, Road};
use crate::build::Files;
use crate::error::ConfigError;

/// A road surface: `smooth` or an ISO 8608 class `A`..`H` (case-insensitive).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RoadClass {
    /// No roughness.
    Smooth,
    /// ISO 8608 class A..H (upper case).
    Iso(char),
}

impl RoadClass {
    /// Every accepted name.
    pub const NAMES: &'static str = "smooth, A, B, C, D, E, F, G, H";

    /// The ISO letter, `None` for a smooth road.
    pub fn letter(self) -> Option<char> {
        match self {
            RoadClass::Smooth => None,
            RoadClass::Iso(c) => Some(c),
        }
    }
}

impl std::str::FromStr for RoadClass {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        if s.eq_ignore_ascii_case("smooth") {
            return Ok(RoadClass::Smooth);
        }
        let mut chars = s.chars();
        match (chars.next(), chars.next()) {
            (Some(c), None) if class_gd0(c).is_some() => Ok(RoadClass::Iso(c.to_ascii_uppercase())),
            _ => Err(format!("unknown class \"{s}\"; known: {}", Self::NAMES)),
        }
    }
}

impl std::fmt::Display for RoadClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.letter() {
            None => f.write_str("smooth"),
            Some(c) => write!(f, "{c}"),
        }
    }
}

impl Serialize for RoadClass {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for RoadClass {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

/// `[road]` of a crossing (`[problem.road]` of a problem). Defaults: ISO class C, seed 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RoadConfig {
    /// `smooth`, or an ISO 8608 class `A`..`H`. Defaults to `C`.
    pub class: RoadClass,
    /// Seed of the random phases. Defaults to 0.
    pub seed: u64,
    /// A harmonics table (CSV `n,amplitude,phase`), replacing the generated profile.
    pub harmonics_file: Option<PathBuf>,
    /// A samples table (CSV `x,elevation`), replacing the generated profile.
    pub samples_file: Option<PathBuf>,
    /// The tyres' contact patch (m): every tyre sees the moving average of the profile
    /// over this footprint ([`Road::averaged`]; VBI-2D's filter is 0.24 m). Defaults to
    /// none (a point contact).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_patch_m: Option<f64>,
}

impl Default for RoadConfig {
    fn default() -> Self {
        Self {
            class: RoadClass::Iso('C'),
            seed: 0,
            harmonics_file: None,
            samples_file: None,
            contact_patch_m: None,
        }
    }
}

impl RoadConfig {
    /// The road: a table read through `files`, else the generated ISO profile or the
    /// smooth road. Errors name `harmonics_file`, `samples_file`, `class`.
    pub fn build(&self, files: &dyn Files) -> Result<Road, ConfigError> {
        let road = self.point_contact(files)?;
        Ok(match self.contact_patch_m {
            None => road,
            Some(l) => road.averaged(tmdopt_structures::validate::positive(
                "contact_patch_m",
                l,
                "m",
            )?),
        })
    }

    /// The road a point contact sees.
    fn point_contact(&self, files: &dyn Files) -> Result<Road, ConfigError> {
        // A table's own errors (`r.csv: line 2: ...`) go under the key that named it.
        let table = |field: &str, p: &Path, parse: fn(&str, &str) -> Result<Road, ConfigError>| {
            let text = files.read_text(p).map_err(|e| {
                ConfigError::param(field, format!("{}: cannot read: {e}", p.display()))
            })?;
            parse(&text, &p.display().to_string())
                .map_err(|e| ConfigError::param(field, e.to_string()))
        };
        if let Some(p) = &self.harmonics_file {
            return table("harmonics_file", p, crate::tables::harmonics_csv);
        }
        if let Some(p) = &self.samples_file {
            return table("samples_file", p, crate::tables::samples_csv);
        }
        match self.class.letter() {
            None => Ok(Road::Smooth),
            Some(c) => Ok(IsoProfile::class(c, self.seed)?.generate()?),
        }
    }

    /// The ISO profile a robust problem scatters around (a smooth road: `G_d = 0`).
    pub(crate) fn profile(&self) -> Result<IsoProfile, ConfigError> {
        if self.contact_patch_m.is_some() {
            return Err(ConfigError::param(
                "contact_patch_m",
                "not supported with [problem.uncertainty] yet (its sample draws point-contact ISO 8608 profiles)",
            ));
        }
        if self.harmonics_file.is_some() || self.samples_file.is_some() {
            return Err(ConfigError::param(
                "",
                "a robust problem draws its own ISO 8608 profiles; remove harmonics_file / samples_file",
            ));
        }
        Ok(match self.class.letter() {
            None => IsoProfile {
                gd0: 0.0,
                ..IsoProfile::class('A', 0)?
            },
            Some(c) => IsoProfile::class(c, self.seed)?,
        })
    }
}
