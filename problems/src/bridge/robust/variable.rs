//! The random parameters of a robust problem (`Parameter`, its `Distribution`, a
//! `Variable` drawn from it) and the `Statistic` of a design over the sample.

use rand::Rng as _;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution as _, Normal};
use tmdopt_algorithms::stats::{mean_std, quantile};

use super::SampleStats;
use crate::error::ConfigError;

/// A model parameter that can be random; in configs by its snake-case name
/// (`youngs_modulus`, `gd0`, `tmd_detuning`, ...).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "String", into = "&'static str")]
pub enum Parameter {
    /// Young's modulus E (Pa).
    YoungsModulus,
    /// Density ρ (kg/m³).
    Density,
    /// Damping ratio ζ₁.
    DampingRatio,
    /// Vehicle speed (m/s).
    Speed,
    /// Road roughness G_d(n₀) (m³).
    Gd0,
    /// Truck sprung mass (kg).
    SprungMass,
    /// Truck unsprung masses (factor on all axles).
    UnsprungMass,
    /// Truck suspension stiffnesses (factor on all axles).
    SuspensionK,
    /// Truck tyre stiffnesses (factor on all axles).
    TyreK,
    /// Factor on every TMD's stiffness.
    TmdDetuning,
}

impl Parameter {
    /// Every parameter with its config name: the one table of names.
    pub const NAMES: [(Parameter, &'static str); 10] = [
        (Parameter::YoungsModulus, "youngs_modulus"),
        (Parameter::Density, "density"),
        (Parameter::DampingRatio, "damping_ratio"),
        (Parameter::Speed, "speed"),
        (Parameter::Gd0, "gd0"),
        (Parameter::SprungMass, "sprung_mass"),
        (Parameter::UnsprungMass, "unsprung_mass"),
        (Parameter::SuspensionK, "suspension_k"),
        (Parameter::TyreK, "tyre_k"),
        (Parameter::TmdDetuning, "tmd_detuning"),
    ];

    /// The config name (`youngs_modulus`, ...).
    pub fn name(self) -> &'static str {
        Self::NAMES
            .iter()
            .find(|(p, _)| *p == self)
            .map(|(_, n)| *n)
            .expect("every parameter has a name")
    }
}

impl From<Parameter> for &'static str {
    fn from(p: Parameter) -> &'static str {
        p.name()
    }
}

impl TryFrom<String> for Parameter {
    type Error = String;
    /// From the config name; the error lists every name.
    fn try_from(name: String) -> Result<Self, String> {
        Parameter::NAMES
            .iter()
            .find(|(_, n)| *n == name)
            .map(|(p, _)| *p)
            .ok_or_else(|| {
                let known: Vec<&str> = Parameter::NAMES.iter().map(|(_, n)| *n).collect();
                format!("unknown parameter \"{name}\"; known: {}", known.join(", "))
            })
    }
}

/// A distribution of one parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    /// Normal truncated to positive values; `mean` defaults to the nominal value.
    Normal {
        /// Mean (defaults to nominal).
        mean: Option<f64>,
        /// Coefficient of variation.
        cov: f64,
    },
    /// Lognormal with median = nominal.
    LogNormal {
        /// Coefficient of variation of the scale.
        cov: f64,
    },
    /// Uniform on [min, max].
    Uniform {
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
    },
}

/// A random parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    /// Which parameter.
    pub parameter: Parameter,
    /// Its distribution.
    pub distribution: Distribution,
}

impl Variable {
    /// Validates ranges (`cov >= 0` and finite, `min <= max`); errors name `cov`, `mean`
    /// or `min` relative to the variable's table.
    pub fn check(&self) -> Result<(), ConfigError> {
        match self.distribution {
            Distribution::Normal { cov, mean } => {
                if !(cov.is_finite() && cov >= 0.0) {
                    return Err(ConfigError::param(
                        "cov",
                        format!("must be a finite number >= 0, got {cov}"),
                    ));
                }
                if let Some(m) = mean {
                    if !(m.is_finite() && m > 0.0) {
                        return Err(ConfigError::param(
                            "mean",
                            format!("must be positive, got {m}"),
                        ));
                    }
                }
                Ok(())
            }
            Distribution::LogNormal { cov } => {
                if !(cov.is_finite() && cov >= 0.0) {
                    return Err(ConfigError::param(
                        "cov",
                        format!("must be a finite number >= 0, got {cov}"),
                    ));
                }
                Ok(())
            }
            Distribution::Uniform { min, max } => {
                if !(min.is_finite() && max.is_finite()) {
                    return Err(ConfigError::param(
                        "min",
                        format!("min and max must be finite, got [{min}, {max}]"),
                    ));
                }
                if min > max {
                    return Err(ConfigError::param("min", format!("min {min} > max {max}")));
                }
                if min <= 0.0 {
                    return Err(ConfigError::param(
                        "min",
                        format!("must be positive (physical values), got {min}"),
                    ));
                }
                Ok(())
            }
        }
    }

    pub(crate) fn draw(&self, nominal: f64, rng: &mut ChaCha8Rng) -> Result<f64, ConfigError> {
        match self.distribution {
            Distribution::Normal { mean, cov } => {
                let m = mean.unwrap_or(nominal);
                let n = Normal::new(m, (cov * m).abs())
                    .map_err(|e| ConfigError::param("uncertainty", e.to_string()))?;
                for _ in 0..1000 {
                    let v = n.sample(rng);
                    if v > 0.0 {
                        return Ok(v);
                    }
                }
                Err(ConfigError::param(
                    "uncertainty",
                    "1000 draws of a truncated normal were all <= 0; lower its cov",
                ))
            }
            Distribution::LogNormal { cov } => {
                let s = (1.0 + cov * cov).ln().sqrt();
                let z: f64 = rand_distr::StandardNormal.sample(rng);
                Ok(nominal * (s * z).exp())
            }
            Distribution::Uniform { min, max } => Ok(min + (max - min) * rng.random::<f64>()),
        }
    }
}

/// The statistic of d_max over the sample that is minimised.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Statistic {
    /// Mean of d_max (mm) (docs/MODEL.md §6).
    Mean,
    /// Mean + κ·std of d_max (mm).
    MeanPlusStd(f64),
    /// Quantile q of d_max (mm).
    Quantile(f64),
    /// Share of samples whose DAF exceeds the limit.
    Exceedance(f64),
}

impl Statistic {
    /// The statistic of a sample: d_max in mm for the mean, mean + κ·std (sample standard
    /// deviation, n − 1) and quantile (linear interpolation between order statistics); a
    /// share in [0, 1] for the exceedance of a DAF limit (strictly above).
    pub fn of(self, s: &SampleStats) -> f64 {
        let (mean, std) = mean_std(&s.d_max);
        match self {
            Statistic::Mean => mean * 1e3,
            Statistic::MeanPlusStd(k) => (mean + k * std) * 1e3,
            Statistic::Quantile(q) => quantile(&s.d_max, q) * 1e3,
            Statistic::Exceedance(limit) => {
                s.daf.iter().filter(|d| **d > limit).count() as f64 / s.daf.len() as f64
            }
        }
    }
}
