//! `[problem.uncertainty]`: the random sample that makes `bridge-tmd` robust (its size,
//! statistic and random parameters).

use serde::{Deserialize, Serialize};

use super::super::robust::{Distribution, Parameter, Variable};
use crate::error::ConfigError;

/// The statistic of d_max over the sample that a robust problem minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum StatisticName {
    /// Mean of d_max (mm).
    #[default]
    #[serde(rename = "mean")]
    Mean,
    /// Mean + κ·std of d_max (mm).
    #[serde(rename = "mean+std")]
    MeanPlusStd,
    /// Quantile q of d_max (mm).
    #[serde(rename = "quantile")]
    Quantile,
    /// Share of samples whose DAF exceeds `daf_limit`.
    #[serde(rename = "exceedance")]
    Exceedance,
}

/// `[problem.uncertainty]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UncertaintyConfig {
    /// Sample size S. Defaults to 50.
    pub samples: usize,
    /// `mean` (default), `mean+std`, `quantile` or `exceedance`.
    pub statistic: StatisticName,
    /// κ of `mean+std`. Defaults to 2.
    pub kappa: f64,
    /// q of `quantile`. Defaults to 0.95.
    pub quantile: f64,
    /// DAF limit of `exceedance`. Defaults to the NBR 7187 limit 1.4 − 0.007·L.
    pub daf_limit: Option<f64>,
    /// Seed of the sample. Defaults to the run's seed.
    pub seed: Option<u64>,
    /// Draw a fresh sample before every iteration. Defaults to false (one sample per run).
    pub refresh: bool,
    /// `[[problem.uncertainty.variable]]`.
    pub variable: Vec<VariableConfig>,
}

impl Default for UncertaintyConfig {
    fn default() -> Self {
        Self {
            samples: 50,
            statistic: StatisticName::Mean,
            kappa: 2.0,
            quantile: 0.95,
            daf_limit: None,
            seed: None,
            refresh: false,
            variable: Vec::new(),
        }
    }
}

/// The distribution family of a random parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DistributionName {
    /// Normal truncated to positive values (`mean`, `cov`).
    Normal,
    /// Lognormal with median = nominal (`cov`).
    Lognormal,
    /// Uniform on [`min`, `max`].
    Uniform,
}

/// One `[[problem.uncertainty.variable]]`: a random parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariableConfig {
    /// The parameter (`youngs_modulus`, `density`, `damping_ratio`, `speed` (m/s), `gd0`
    /// (m³), `sprung_mass`, `unsprung_mass`, `suspension_k`, `tyre_k`, `tmd_detuning`).
    pub parameter: Parameter,
    /// `normal` (truncated to positive values), `lognormal` or `uniform`.
    pub distribution: DistributionName,
    /// Mean of a normal (defaults to the nominal value).
    pub mean: Option<f64>,
    /// Coefficient of variation (normal, lognormal).
    pub cov: Option<f64>,
    /// Lower end (uniform).
    pub min: Option<f64>,
    /// Upper end (uniform).
    pub max: Option<f64>,
}

impl VariableConfig {
    /// The validated variable; errors name the field (`cov`, `min`, ...).
    pub fn check(&self) -> Result<Variable, ConfigError> {
        let need = |v: Option<f64>, key: &str| {
            v.ok_or_else(|| {
                // serde's `lowercase` name is the lower-cased variant name.
                let name = format!("{:?}", self.distribution).to_lowercase();
                ConfigError::param(key, format!("required by distribution \"{name}\""))
            })
        };
        let distribution = match self.distribution {
            DistributionName::Normal => Distribution::Normal {
                mean: self.mean,
                cov: need(self.cov, "cov")?,
            },
            DistributionName::Lognormal => Distribution::LogNormal {
                cov: need(self.cov, "cov")?,
            },
            DistributionName::Uniform => Distribution::Uniform {
                min: need(self.min, "min")?,
                max: need(self.max, "max")?,
            },
        };
        let v = Variable {
            parameter: self.parameter,
            distribution,
        };
        v.check()?;
        Ok(v)
    }
}
