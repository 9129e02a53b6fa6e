//! The 23 classical benchmark functions of the WOA paper (F1–F23), and shifted F1–F13.
//!
//! Formulas, domains and optima follow Mirjalili & Lewis (2016), Tables 1–3, and the
//! reference code's `Get_Functions_details.m`. Where the two differ the choice is noted:
//! - F6 (step) is the paper's `Σ ⌊x_i + 0.5⌋²`; the reference code computes
//!   `Σ |x_i + 0.5|²`, which is not a step function.
//! - F7's noise `rand[0, 1)` comes from the problem's own seeded generator, derived from
//!   the point itself (a hash of `noise_seed` and the bits of `x`), so that the value of a
//!   point does not depend on evaluation order or thread count. Its known optimum is 0
//!   (the noise is non-negative).
//! - F14 uses the domain `[-65.536, 65.536]²` of the reference code.
//! - F20 (Hartmann 6-D) uses the literature's `p[3][2] = 0.1451`; the reference code has
//!   the transposed digits `.1415`, which moves the optimum to about −3.3219 instead of
//!   the published −3.32237.
//!
//! F1–F13 take any dimension (30 by default); F14–F23 have fixed dimensions.
//!
//! **Shifted functions** (`shifted-f1` … `shifted-f13`) move the optimum off the centre of
//! the box, which exposes algorithms biased towards the centre (WOA's encircling moves
//! pull towards the origin). The new optimum `z*` is drawn, per coordinate, uniformly in
//! the inner 80% of the box from the seed `shift_seed`; the function is
//! `g(x) = f(clamp(x − z* + x*, box))`, where `x*` is the unshifted optimum. The clamp
//! keeps the argument in the original domain, so the known optimum `f*` stays exact.
//!
//! ## References
//! - S. Mirjalili, A. Lewis (2016). The Whale Optimization Algorithm. *Advances in
//!   Engineering Software* 95, 51–67. doi:10.1016/j.advengsoft.2016.01.008
//! - X. Yao, Y. Liu, G. Lin (1999). Evolutionary programming made faster. *IEEE Trans.
//!   Evolutionary Computation* 3(2), 82–102. doi:10.1109/4235.771163 (the original suite)

mod functions;

use rand::{Rng as _, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use tmdopt_algorithms::{Bounds, EvalError, Problem};

use crate::error::ConfigError;
pub use functions::Function;

/// Parameters of a test-function problem as written in `[problem]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TestFunctionConfig {
    /// Dimension for F1–F13 (defaults to 30); must be unset or equal to the fixed
    /// dimension for F14–F23.
    pub dim: Option<usize>,
    /// Seed of the optimum's position for shifted functions. Defaults to 0.
    pub shift_seed: u64,
    /// Seed of F7's noise. Defaults to 0.
    pub noise_seed: u64,
    /// `[min, max]` replacing the standard domain of every variable. The known optimum is
    /// kept only when its point lies in the new box. Defaults to the standard domain.
    pub bounds: Option<[f64; 2]>,
}

/// A benchmark function as a [`Problem`].
#[derive(Debug, Clone)]
pub struct TestFunction {
    function: Function,
    bounds: Vec<Bounds>,
    /// For shifted functions: `z* − x*`, subtracted from the point.
    offset: Option<Vec<f64>>,
    noise_seed: u64,
}

impl TestFunction {
    /// The unshifted function in its default dimension.
    pub fn new(function: Function) -> Self {
        Self::build(function, false, &TestFunctionConfig::default())
            .expect("the default configuration is valid")
    }

    /// A function, shifted or not, from its config.
    pub fn build(
        function: Function,
        shifted: bool,
        config: &TestFunctionConfig,
    ) -> Result<Self, ConfigError> {
        let dim = match (function.fixed_dim(), config.dim) {
            (Some(d), None) => d,
            (Some(d), Some(g)) if g == d => d,
            (Some(d), Some(g)) => {
                return Err(ConfigError::param(
                    "dim",
                    format!("{} has fixed dimension {d}, got {g}", function.id()),
                ))
            }
            (None, None) => 30,
            (None, Some(0)) => return Err(ConfigError::param("dim", "must be at least 1, got 0")),
            (None, Some(g)) => g,
        };
        crate::memory::check_dim(dim)?;
        if function == Function::F5 && dim < 2 {
            return Err(ConfigError::param(
                "dim",
                format!("f5 (rosenbrock) needs at least 2 dimensions, got {dim}"),
            ));
        }
        let custom = match config.bounds {
            Some([lo, hi]) if !(lo.is_finite() && hi.is_finite()) => {
                return Err(ConfigError::param(
                    "bounds",
                    format!("must be finite, got [{lo}, {hi}]"),
                ))
            }
            Some([lo, hi]) if lo > hi => {
                return Err(ConfigError::param("bounds", format!("min {lo} > max {hi}")))
            }
            Some([lo, hi]) => Some(Bounds {
                lower: lo,
                upper: hi,
            }),
            None => None,
        };
        let bounds: Vec<Bounds> = (0..dim)
            .map(|j| {
                custom.unwrap_or_else(|| {
                    let (lo, hi) = function.bounds(j);
                    Bounds {
                        lower: lo,
                        upper: hi,
                    }
                })
            })
            .collect();
        if shifted && !function.is_scalable() {
            return Err(ConfigError::param(
                "name",
                format!("only f1..f13 have shifted versions, not {}", function.id()),
            ));
        }
        let offset = shifted.then(|| {
            let mut rng = ChaCha8Rng::seed_from_u64(config.shift_seed);
            let x_star = function.optimum_point(dim);
            bounds
                .iter()
                .zip(&x_star)
                .map(|(b, xs)| {
                    let z = b.lower + b.width() * (0.1 + 0.8 * rng.random::<f64>());
                    z - xs
                })
                .collect()
        });
        Ok(Self {
            function,
            bounds,
            offset,
            noise_seed: config.noise_seed,
        })
    }

    /// The underlying function.
    pub fn function(&self) -> Function {
        self.function
    }

    /// A point where the known optimum is attained.
    pub fn optimum_point(&self) -> Vec<f64> {
        let x = self.function.optimum_point(self.bounds.len());
        match &self.offset {
            Some(o) => x.iter().zip(o).map(|(x, o)| x + o).collect(),
            None => x,
        }
    }

    /// The function value at `x` (no bounds check).
    pub fn value(&self, x: &[f64]) -> f64 {
        match &self.offset {
            None => self.function.value(x, self.noise_seed),
            Some(o) => {
                let z: Vec<f64> = x
                    .iter()
                    .zip(o)
                    .zip(&self.bounds)
                    .map(|((x, o), b)| b.clamp(x - o))
                    .collect();
                self.function.value(&z, self.noise_seed)
            }
        }
    }
}

impl Problem for TestFunction {
    fn name(&self) -> String {
        match self.offset {
            Some(_) => format!("shifted-{}", self.function.id()),
            None => self.function.id().to_string(),
        }
    }

    fn bounds(&self) -> &[Bounds] {
        &self.bounds
    }

    fn known_optimum(&self) -> Option<f64> {
        let inside = self
            .optimum_point()
            .iter()
            .zip(&self.bounds)
            .all(|(x, b)| b.contains(*x));
        inside.then(|| self.function.optimum_value(self.bounds.len()))
    }

    fn objective(&self) -> tmdopt_algorithms::Objective<'_> {
        tmdopt_algorithms::Objective::Single(self)
    }
}

impl tmdopt_algorithms::SingleObjective for TestFunction {
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        Ok(self.value(x))
    }

    /// Sequential: a test function costs well under a microsecond, far less than
    /// handing work to rayon's threads (harnesses parallelise across runs instead).
    fn evaluate_batch(&self, xs: &[Vec<f64>], out: &mut [Result<f64, EvalError>]) {
        for (x, o) in xs.iter().zip(out.iter_mut()) {
            *o = Ok(self.value(x));
        }
    }
}
#[cfg(test)]
mod tests;
