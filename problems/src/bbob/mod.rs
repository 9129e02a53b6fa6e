//! The 24 noiseless BBOB functions, exactly as COCO's `bbob` suite computes them.
//!
//! Each function `f1` … `f24` exists in any dimension `D ≥ 2` and in numbered
//! *instances* (1, 2, …): an instance fixes, through the legacy random generators of
//! BBOB 2009, the optimum location `x_opt`, the optimum value `f_opt` and the random
//! rotations. The search domain is `[−5, 5]^D`; the global minimum `f_opt` is attained at
//! [`Bbob::optimum_point`], which lies in the domain. Values are dimensionless.
//!
//! The implementation follows the definitions of Hansen et al. (2009) and reproduces
//! COCO's computation in double precision, in COCO's order of operations (its
//! `suite_bbob_legacy_code.c`, `f_*.c` and `transform_*.c`), including the details the
//! definitions leave open:
//! - instance → seed: `rseed = f + 10⁴·instance`; f4 and f18 use the seeds of f3 and f17,
//!   f12 also draws `x_opt` from `rseed + 10⁶`;
//! - f4 takes `|x_opt,i|` for the odd-numbered (1-based) coordinates;
//! - f5's optimum lies on the corner `5·sign(x_opt)` of the domain;
//! - f8/f9 and f19 scale by `max(1, √D/8)`; f8's `x_opt` is `0.75` times the legacy one,
//!   f9's and f19's is `Rᵀ1/(2·max(1, √D/8))`;
//! - f20's `x_opt` is `4.2096874633/2 · 1±` (COCO uses `…637` inside the formula);
//! - f21/f22: 101/21 Gallagher peaks, f23 Katsuura with 32 terms, f24 Lunacek with
//!   `x_opt = μ₀/2 · 1±`.
//!
//! Everything that depends only on (function, dimension, instance) — rotations, `x_opt`,
//! `f_opt`, `Λ^α`, peaks — is computed when the problem is built; an evaluation of a
//! point allocates nothing (after the first on a thread, which sizes a per-thread
//! scratch buffer) and only reads the problem, so that parallel evaluation is safe.
//!
//! Up to 40-D (COCO's largest dimension) the values are checked against a table
//! computed by COCO (cocoex 2.8.2) with `scripts/bbob_reference.py`: they agree to the
//! last bit for most functions and within 1e-11 relative for all (`T_osz` is computed as
//! `exp(0.1·u)` instead of COCO's `exp(u)^0.1`, which is faster and differs by an ulp).
//! Higher dimensions follow the same definitions.
//!
//! | entry | alias | function | IOH name |
//! |---|---|---|---|
//! | `bbob-f1` | `bbob-sphere` | sphere | `Sphere` |
//! | `bbob-f2` | `bbob-ellipsoid` | separable ellipsoid | `Ellipsoid` |
//! | `bbob-f3` | `bbob-rastrigin` | separable Rastrigin | `Rastrigin` |
//! | `bbob-f4` | `bbob-buche-rastrigin` | Büche–Rastrigin | `BuecheRastrigin` |
//! | `bbob-f5` | `bbob-linear-slope` | linear slope | `LinearSlope` |
//! | `bbob-f6` | `bbob-attractive-sector` | attractive sector | `AttractiveSector` |
//! | `bbob-f7` | `bbob-step-ellipsoid` | step ellipsoid | `StepEllipsoid` |
//! | `bbob-f8` | `bbob-rosenbrock` | Rosenbrock, original | `Rosenbrock` |
//! | `bbob-f9` | `bbob-rosenbrock-rotated` | Rosenbrock, rotated | `RosenbrockRotated` |
//! | `bbob-f10` | `bbob-ellipsoid-rotated` | ellipsoid (rotated) | `EllipsoidRotated` |
//! | `bbob-f11` | `bbob-discus` | discus | `Discus` |
//! | `bbob-f12` | `bbob-bent-cigar` | bent cigar | `BentCigar` |
//! | `bbob-f13` | `bbob-sharp-ridge` | sharp ridge | `SharpRidge` |
//! | `bbob-f14` | `bbob-different-powers` | different powers | `DifferentPowers` |
//! | `bbob-f15` | `bbob-rastrigin-rotated` | Rastrigin (rotated) | `RastriginRotated` |
//! | `bbob-f16` | `bbob-weierstrass` | Weierstrass | `Weierstrass` |
//! | `bbob-f17` | `bbob-schaffers10` | Schaffer's F7, condition 10 | `Schaffers10` |
//! | `bbob-f18` | `bbob-schaffers1000` | Schaffer's F7, condition 1000 | `Schaffers1000` |
//! | `bbob-f19` | `bbob-griewank-rosenbrock` | composite Griewank–Rosenbrock F8F2 | `GriewankRosenbrock` |
//! | `bbob-f20` | `bbob-schwefel` | Schwefel `x·sin(√|x|)` | `Schwefel` |
//! | `bbob-f21` | `bbob-gallagher101` | Gallagher's 101 Gaussian peaks | `Gallagher101` |
//! | `bbob-f22` | `bbob-gallagher21` | Gallagher's 21 Gaussian peaks | `Gallagher21` |
//! | `bbob-f23` | `bbob-katsuura` | Katsuura | `Katsuura` |
//! | `bbob-f24` | `bbob-lunacek` | Lunacek bi-Rastrigin | `LunacekBiRastrigin` |
//!
//! The IOH names are those of the IOHprofiler `ioh` package (`problem.meta_data.name`),
//! for IOHprofiler logs: [`Bbob::ioh_name`], [`IOH_NAMES`].
//!
//! ```
//! use tmdopt_problems::bbob::{Bbob, BbobConfig};
//! use tmdopt_algorithms::Problem;
//! let p = Bbob::new(8, &BbobConfig { dim: 5, instance: 1 }).unwrap();
//! assert_eq!(p.name(), "bbob-f8");
//! assert_eq!(p.ioh_name(), "Rosenbrock");
//! assert_eq!(p.known_optimum(), Some(149.15)); // COCO's f_opt of f8, instance 1
//! let at_opt = p.value(p.optimum_point());
//! assert!((at_opt - 149.15).abs() < 1e-12);
//! ```
//!
//! ## References
//! - N. Hansen, S. Finck, R. Ros, A. Auger (2009). Real-Parameter Black-Box Optimization
//!   Benchmarking 2009: Noiseless Functions Definitions. INRIA Research Report RR-6829
//!   (updated 2010). <https://hal.inria.fr/inria-00362633>
//! - N. Hansen, A. Auger, R. Ros, O. Mersmann, T. Tušar, D. Brockhoff (2021). COCO: a
//!   platform for comparing continuous optimizers in a black-box setting. *Optimization
//!   Methods and Software* 36(1), 114–144. doi:10.1080/10556788.2020.1808977
//!   (source: <https://github.com/numbbo/coco>, `code-experiments/src`)
//! - C. Doerr, H. Wang, F. Ye, S. van Rijn, T. Bäck (2018). IOHprofiler: a benchmarking
//!   and profiling tool for iterative optimization heuristics. arXiv:1810.05281

pub mod constrained;
mod functions;
pub mod mixint;
mod transforms;

use serde::{Deserialize, Serialize};
use tmdopt_algorithms::{Bounds, EvalError, Problem};

use crate::error::ConfigError;
use functions::Model;

/// Number of BBOB functions.
pub const COUNT: u32 = 24;

/// The largest accepted dimension: a problem stores up to three `D × D` matrices and
/// builds them in `O(D³)`; 1000 keeps that within about 25 MB and a few seconds. COCO's
/// largest dimension is 40.
pub const MAX_DIM: usize = 1000;

/// The largest accepted instance: the legacy generator's seeds (up to
/// `24 + 10⁴·instance + 10⁶`) must stay below `2³¹ − 1`, as in COCO.
pub const MAX_INSTANCE: u64 = 200_000;

/// Readable alias of each function (index `f − 1`), used as `bbob-<alias>`.
pub const ALIASES: [&str; 24] = [
    "sphere",
    "ellipsoid",
    "rastrigin",
    "buche-rastrigin",
    "linear-slope",
    "attractive-sector",
    "step-ellipsoid",
    "rosenbrock",
    "rosenbrock-rotated",
    "ellipsoid-rotated",
    "discus",
    "bent-cigar",
    "sharp-ridge",
    "different-powers",
    "rastrigin-rotated",
    "weierstrass",
    "schaffers10",
    "schaffers1000",
    "griewank-rosenbrock",
    "schwefel",
    "gallagher101",
    "gallagher21",
    "katsuura",
    "lunacek",
];

/// The names of the IOHprofiler `ioh` package (`meta_data.name`), index `f − 1`.
pub const IOH_NAMES: [&str; 24] = [
    "Sphere",
    "Ellipsoid",
    "Rastrigin",
    "BuecheRastrigin",
    "LinearSlope",
    "AttractiveSector",
    "StepEllipsoid",
    "Rosenbrock",
    "RosenbrockRotated",
    "EllipsoidRotated",
    "Discus",
    "BentCigar",
    "SharpRidge",
    "DifferentPowers",
    "RastriginRotated",
    "Weierstrass",
    "Schaffers10",
    "Schaffers1000",
    "GriewankRosenbrock",
    "Schwefel",
    "Gallagher101",
    "Gallagher21",
    "Katsuura",
    "LunacekBiRastrigin",
];

/// One-line summaries for the catalogue, index `f − 1`.
pub const SUMMARIES: [&str; 24] = [
    "BBOB f1 sphere (COCO bbob suite)",
    "BBOB f2 separable ellipsoid, condition 1e6",
    "BBOB f3 separable Rastrigin",
    "BBOB f4 Büche-Rastrigin (separable, asymmetric)",
    "BBOB f5 linear slope, optimum on a corner",
    "BBOB f6 attractive sector",
    "BBOB f7 step ellipsoid (plateaus)",
    "BBOB f8 Rosenbrock, original",
    "BBOB f9 Rosenbrock, rotated",
    "BBOB f10 ellipsoid, rotated, condition 1e6",
    "BBOB f11 discus (one steep direction)",
    "BBOB f12 bent cigar (narrow ridge)",
    "BBOB f13 sharp ridge (non-smooth)",
    "BBOB f14 different powers",
    "BBOB f15 Rastrigin, rotated and asymmetric",
    "BBOB f16 Weierstrass (rugged, periodic)",
    "BBOB f17 Schaffer's F7, condition 10",
    "BBOB f18 Schaffer's F7, condition 1000",
    "BBOB f19 composite Griewank-Rosenbrock F8F2",
    "BBOB f20 Schwefel x sin(sqrt|x|)",
    "BBOB f21 Gallagher's 101 Gaussian peaks",
    "BBOB f22 Gallagher's 21 Gaussian peaks",
    "BBOB f23 Katsuura (rugged everywhere)",
    "BBOB f24 Lunacek bi-Rastrigin (two funnels)",
];

/// Parameters of a BBOB problem as written in `[problem]` (the function is the entry's
/// name, `bbob-f1` … `bbob-f24`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BbobConfig {
    /// Dimension `D`, from 2 to [`MAX_DIM`]. Defaults to 10.
    pub dim: usize,
    /// Instance number, from 1 to [`MAX_INSTANCE`] (COCO's suite of 2009/2010 used
    /// 1–15; recent workshops use 1–5 and 101–110). Defaults to 1.
    pub instance: u64,
}

impl Default for BbobConfig {
    fn default() -> Self {
        Self {
            dim: 10,
            instance: 1,
        }
    }
}

impl BbobConfig {
    /// Checks the ranges; errors name the field (`dim`, `instance`).
    pub fn check(&self) -> Result<(), ConfigError> {
        if self.dim < 2 {
            return Err(ConfigError::param(
                "dim",
                format!("BBOB needs at least 2 dimensions, got {}", self.dim),
            ));
        }
        if self.dim > MAX_DIM {
            return Err(ConfigError::param(
                "dim",
                format!(
                    "BBOB supports at most {MAX_DIM} dimensions here, got {}",
                    self.dim
                ),
            ));
        }
        if self.instance == 0 {
            return Err(ConfigError::param(
                "instance",
                "BBOB instances are numbered from 1, got 0",
            ));
        }
        if self.instance > MAX_INSTANCE {
            return Err(ConfigError::param(
                "instance",
                format!(
                    "must be at most {MAX_INSTANCE} (the legacy seeds are 31-bit), got {}",
                    self.instance
                ),
            ));
        }
        Ok(())
    }
}

/// Refuses a function number outside `1..=count` of `suite`, naming `name`.
pub(crate) fn check_function(suite: &str, function: u32, count: u32) -> Result<(), ConfigError> {
    if !(1..=count).contains(&function) {
        return Err(ConfigError::param(
            "name",
            format!("{suite} has functions 1 to {count}, got {function}"),
        ));
    }
    Ok(())
}

/// A BBOB function in one dimension and instance, as a [`Problem`] on `[−5, 5]^D`.
#[derive(Debug, Clone)]
pub struct Bbob {
    model: Model,
    instance: u64,
    bounds: Vec<Bounds>,
}

impl Bbob {
    /// Function `function` (1..=24) from its config; errors name the field.
    pub fn new(function: u32, config: &BbobConfig) -> Result<Self, ConfigError> {
        check_function("BBOB", function, COUNT)?;
        config.check()?;
        Ok(Self {
            model: Model::new(function, config.dim, config.instance),
            instance: config.instance,
            bounds: vec![
                Bounds {
                    lower: -5.0,
                    upper: 5.0
                };
                config.dim
            ],
        })
    }

    /// The BBOB function number, 1..=24.
    pub fn bbob_id(&self) -> u32 {
        self.model.id()
    }

    /// The instance number.
    pub fn instance(&self) -> u64 {
        self.instance
    }

    /// The function's name in the IOHprofiler `ioh` package (`"Sphere"`, …,
    /// `"LunacekBiRastrigin"`), for IOHprofiler logs.
    pub fn ioh_name(&self) -> &'static str {
        IOH_NAMES[self.bbob_id() as usize - 1]
    }

    /// A short name: the same as [`Bbob::ioh_name`].
    pub fn short_name(&self) -> &'static str {
        self.ioh_name()
    }

    /// The readable alias (`"rosenbrock"`), as in the entry alias `bbob-rosenbrock`.
    pub fn alias(&self) -> &'static str {
        ALIASES[self.bbob_id() as usize - 1]
    }

    /// `x_opt`, where the minimum [`Bbob::optimum_value`] is attained (COCO's best
    /// parameter; for f5 a corner of the domain).
    pub fn optimum_point(&self) -> &[f64] {
        self.model.optimum_point()
    }

    /// `f_opt`, the global minimum (a multiple of 0.01 in [−1000, 1000]).
    pub fn optimum_value(&self) -> f64 {
        self.model.fopt()
    }

    /// The value at `x`, which must have [`Problem::dim`] coordinates (outside the
    /// domain the functions' own penalties apply, as in COCO).
    ///
    /// # Panics
    /// If `x` has the wrong length ([`tmdopt_algorithms::SingleObjective::evaluate`] returns an error instead).
    pub fn value(&self, x: &[f64]) -> f64 {
        assert_eq!(x.len(), self.bounds.len(), "point of the wrong dimension");
        self.model.value(x)
    }
}

impl Problem for Bbob {
    fn name(&self) -> String {
        format!("bbob-f{}", self.bbob_id())
    }

    fn bounds(&self) -> &[Bounds] {
        &self.bounds
    }

    fn known_optimum(&self) -> Option<f64> {
        Some(self.model.fopt())
    }

    fn objective(&self) -> tmdopt_algorithms::Objective<'_> {
        tmdopt_algorithms::Objective::Single(self)
    }
}

impl tmdopt_algorithms::SingleObjective for Bbob {
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        if x.len() != self.bounds.len() {
            return Err(EvalError::new(format!(
                "{}: point has {} coordinates, expected {}",
                self.name(),
                x.len(),
                self.bounds.len()
            )));
        }
        Ok(self.model.value(x))
    }

    /// Sequential: an evaluation costs about a microsecond (20-D), far less than handing
    /// work to rayon's threads (harnesses parallelise across runs instead).
    fn evaluate_batch(&self, xs: &[Vec<f64>], out: &mut [Result<f64, EvalError>]) {
        for (x, o) in xs.iter().zip(out.iter_mut()) {
            *o = self.evaluate(x);
        }
    }
}
#[cfg(test)]
mod reference_table;
#[cfg(test)]
mod tests;
