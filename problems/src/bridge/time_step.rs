//! `dt` of a crossing: a step in seconds, or `"auto"`, the largest step that resolves
//! every mode that matters ([`crate::bridge::model::timestep::auto_dt`]).

use std::fmt;

use serde::de::{self, Deserializer, Visitor};
use serde::{Deserialize, Serialize, Serializer};

/// A time step as the config gives it: `dt = 0.002` (s) or `dt = "auto"`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeStep {
    /// A step (s), used as given (and checked against the modes that matter).
    Seconds(f64),
    /// Chosen from the model: the largest step of the 1–2–5 series with at least
    /// [`crate::bridge::model::timestep::AUTO_STEPS`] steps per period of every mode that
    /// matters (bridge mode 1, the vehicle's modes, the bridge modes inside the deck
    /// acceleration cut-off).
    Auto,
}

impl TimeStep {
    /// The step in seconds if it is given, `None` for `auto`.
    pub fn seconds(self) -> Option<f64> {
        match self {
            Self::Seconds(s) => Some(s),
            Self::Auto => None,
        }
    }
}

impl From<f64> for TimeStep {
    fn from(s: f64) -> Self {
        Self::Seconds(s)
    }
}

impl fmt::Display for TimeStep {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Seconds(s) => write!(f, "{s}"),
            Self::Auto => f.write_str("auto"),
        }
    }
}

impl std::str::FromStr for TimeStep {
    type Err = String;

    /// `auto` (any case) or a number of seconds.
    fn from_str(s: &str) -> Result<Self, String> {
        if s.eq_ignore_ascii_case("auto") {
            return Ok(Self::Auto);
        }
        s.parse::<f64>()
            .map(Self::Seconds)
            .map_err(|_| format!("dt: expected a time step in seconds or \"auto\", got \"{s}\""))
    }
}

impl Serialize for TimeStep {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Seconds(v) => s.serialize_f64(*v),
            Self::Auto => s.serialize_str("auto"),
        }
    }
}

impl<'de> Deserialize<'de> for TimeStep {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = TimeStep;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a time step in seconds or \"auto\"")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<TimeStep, E> {
                Ok(TimeStep::Seconds(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<TimeStep, E> {
                Ok(TimeStep::Seconds(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<TimeStep, E> {
                Ok(TimeStep::Seconds(v as f64))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<TimeStep, E> {
                if v == "auto" {
                    Ok(TimeStep::Auto)
                } else {
                    Err(E::invalid_value(de::Unexpected::Str(v), &self))
                }
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A number or `"auto"`; anything else names what is expected; the JSON of a run's
    /// record round-trips (a number stays a number, so recorded configs read as before).
    #[test]
    fn a_step_is_seconds_or_auto() {
        let p = |s: &str| serde_json::from_str::<TimeStep>(s);
        assert_eq!(p("0.002").unwrap(), TimeStep::Seconds(0.002));
        assert_eq!(p("1").unwrap(), TimeStep::Seconds(1.0));
        assert_eq!(p("\"auto\"").unwrap(), TimeStep::Auto);
        let e = p("\"fast\"").unwrap_err().to_string();
        assert!(
            e.contains("expected a time step in seconds or \"auto\""),
            "{e}"
        );
        assert_eq!(serde_json::to_string(&TimeStep::Auto).unwrap(), "\"auto\"");
        assert_eq!(
            serde_json::to_string(&TimeStep::Seconds(0.002)).unwrap(),
            "0.002"
        );
        assert_eq!("AUTO".parse::<TimeStep>().unwrap(), TimeStep::Auto);
        assert_eq!("5e-4".parse::<TimeStep>().unwrap(), TimeStep::Seconds(5e-4));
        assert!("x".parse::<TimeStep>().unwrap_err().starts_with("dt: "));
    }
}
