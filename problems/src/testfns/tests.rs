//! Every function at its documented optimum, domains, aliases, shifting and noise.

use approx::assert_abs_diff_eq;
use proptest::prelude::*;
use tmdopt_algorithms::Problem;
use tmdopt_algorithms::SingleObjective;

use super::*;

/// Value at the documented optimum point equals the documented optimum value.
/// Tolerance: the optimum points of F14–F23 are published to 6–10 digits; a coordinate
/// error δ changes a smooth minimum by O(δ²·curvature), well below 1e-6 here, so 1e-6
/// absolute (with the value 0 exact for F1–F13) is tight yet safe.
#[test]
fn every_function_attains_its_optimum() {
    for f in Function::ALL {
        let dim = f.fixed_dim().unwrap_or(30);
        let p = TestFunction::new(f);
        assert_eq!(p.dim(), dim, "{}", f.id());
        let x = f.optimum_point(dim);
        let v = f.value(&x, 0);
        let tol = match f {
            // F7's noise is in [0, 1).
            Function::F7 => 1.0,
            // Schwefel's optimum is stated to 12 digits for 30 coordinates.
            Function::F8 => 1e-9,
            _ => 1e-6,
        };
        let opt = f.optimum_value(dim);
        if f == Function::F7 {
            assert!((0.0..1.0).contains(&v), "f7 at 0: {v}");
        } else {
            assert_abs_diff_eq!(v, opt, epsilon = tol);
        }
        // The optimum point lies in the domain.
        for (j, xj) in x.iter().enumerate() {
            let (lo, hi) = f.bounds(j);
            assert!(
                *xj >= lo && *xj <= hi,
                "{} x[{j}] = {xj} outside [{lo}, {hi}]",
                f.id()
            );
        }
    }
}

/// No point of a random sample in the domain beats the known optimum: guards against a
/// wrong constant making the "known optimum" not a minimum at all.
#[test]
fn random_points_never_beat_the_optimum() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    for f in Function::ALL {
        let p = TestFunction::build(
            f,
            false,
            &TestFunctionConfig {
                dim: f.fixed_dim().or(Some(5)),
                ..Default::default()
            },
        )
        .unwrap();
        let opt = p.known_optimum().unwrap();
        for _ in 0..20_000 {
            let x: Vec<f64> = p
                .bounds()
                .iter()
                .map(|b| rng.random_range(b.lower..=b.upper))
                .collect();
            let v = p.evaluate(&x).unwrap();
            assert!(v >= opt - 1e-9, "{} at {x:?}: {v} < optimum {opt}", f.id());
        }
    }
}

/// Names resolve through the catalogue to the right function, shifted or not.
#[test]
fn names_resolve_through_the_catalogue() {
    use crate::catalogue::{find, BuildContext, NoFiles};
    let ctx = BuildContext {
        seed: 0,
        files: &NoFiles,
    };
    let name = |n: &str| find(n).map(|e| e.build(&serde_json::json!({}), &ctx).unwrap().name());
    assert_eq!(name("f1").as_deref(), Some("f1"));
    assert_eq!(name("sphere").as_deref(), Some("f1"));
    assert_eq!(name("shifted-rastrigin").as_deref(), Some("shifted-f9"));
    assert_eq!(name("shifted-f16"), None);
    assert_eq!(name("whale"), None);
}

#[test]
fn dimension_rules() {
    let c = |dim| TestFunctionConfig {
        dim,
        ..Default::default()
    };
    assert_eq!(
        TestFunction::build(Function::F9, false, &c(Some(10)))
            .unwrap()
            .dim(),
        10
    );
    let e = TestFunction::build(Function::F16, false, &c(Some(5))).unwrap_err();
    assert_eq!(e.to_string(), "dim: f16 has fixed dimension 2, got 5");
    assert!(TestFunction::build(Function::F1, false, &c(Some(0))).is_err());
    assert!(TestFunction::build(Function::F5, false, &c(Some(1))).is_err());
}

/// The shifted optimum is off-centre, inside the inner 80% of the box, and the value
/// there is exactly the unshifted optimum.
#[test]
fn shifted_functions_move_the_optimum_and_keep_its_value() {
    for f in Function::ALL.into_iter().filter(|f| f.is_scalable()) {
        let p = TestFunction::build(
            f,
            true,
            &TestFunctionConfig {
                shift_seed: 3,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(p.name(), format!("shifted-{}", f.id()));
        let z = p.optimum_point();
        let mut off_centre = 0;
        for (zj, b) in z.iter().zip(p.bounds()) {
            assert!(
                *zj >= b.lower + 0.1 * b.width() - 1e-9 && *zj <= b.upper - 0.1 * b.width() + 1e-9
            );
            if (zj - 0.5 * (b.lower + b.upper)).abs() > 0.01 * b.width() {
                off_centre += 1;
            }
        }
        assert!(off_centre > 20, "{}: optimum not moved", f.id());
        if f != Function::F7 {
            assert_abs_diff_eq!(p.value(&z), f.optimum_value(30), epsilon = 1e-8);
        }
        // The centre of the box is no longer optimal.
        let centre: Vec<f64> = p
            .bounds()
            .iter()
            .map(|b| 0.5 * (b.lower + b.upper))
            .collect();
        assert!(p.value(&centre) > f.optimum_value(30) + 1e-6, "{}", f.id());
    }
}

/// F7's noise is a function of the point: same point, same value (so parallel evaluation
/// is reproducible); a different noise seed changes it.
#[test]
fn f7_noise_is_deterministic_per_point() {
    let x = vec![0.1; 30];
    let a = Function::F7.value(&x, 0);
    assert_eq!(a, Function::F7.value(&x, 0));
    assert_ne!(a, Function::F7.value(&x, 1));
    let mut y = x.clone();
    y[3] = 0.1000001;
    assert_ne!(a, Function::F7.value(&y, 0));
}

proptest! {
    /// F1–F13 are non-negative where their optimum is 0, everywhere in the domain.
    #[test]
    fn nonnegative_functions(xs in proptest::collection::vec(-1.0f64..1.0, 2..12), k in 0usize..13) {
        let f = Function::ALL[k];
        if f == Function::F8 { return Ok(()); }
        let x: Vec<f64> = xs.iter().enumerate().map(|(j, u)| {
            let (lo, hi) = f.bounds(j);
            lo + (u + 1.0) / 2.0 * (hi - lo)
        }).collect();
        prop_assert!(f.value(&x, 0) >= 0.0);
    }
}
