//! `bbob-constrained` against cocoex 2.8.4's own values (scripts/coco_suites_reference.py).

use std::collections::BTreeMap;

use tmdopt_algorithms::{Problem, SingleObjective};

use super::*;
use crate::bbob::reference_table::{key, parse_vec, rows, Key};

/// `function,dim,instance,number_of_constraints,best_value,initial_solution` rows.
const PROBLEMS: &str = include_str!("reference_problems.csv");
/// `function,dim,instance,x,f,g` rows.
const POINTS: &str = include_str!("reference.csv");

/// Tolerance against COCO, relative (absolute below 1 for the constraints, whose value
/// is 0 on the boundary through the optimum). This module follows COCO's operations in
/// COCO's order, so the differences come from the last bits of libm and of `T_osz`
/// (computed as `exp(0.1·u)`, an ulp from COCO's `exp(u)^0.1`), amplified at most by a
/// constraint's cancellation: terms `a_i z_i` of up to ~10⁶ summed to ~1 lose ~10⁻¹⁰
/// absolute. A plausible bug is ≫ 10⁻⁹: a wrong seed or a missed draw of COCO's
/// generator changes a normal or a scale factor by O(1), a constraint flipped or not
/// disguised changes `g` by its whole size, a wrong `T` changes coordinates by ~10 %.
/// The initial solution comes from COCO's root finder with relative tolerance 10⁻¹⁰,
/// which this module replicates step by step; it is compared to 10⁻⁹ absolute.
const TOL: f64 = 1e-9;

fn build(k: Key) -> BbobConstrained {
    BbobConstrained::new(
        k.0,
        &BbobConfig {
            dim: k.1,
            instance: k.2,
        },
    )
    .unwrap()
}

/// Relative difference, 0 when equal.
fn rel(got: f64, want: f64, floor: f64) -> f64 {
    if got == want {
        0.0
    } else {
        (got - want).abs() / want.abs().max(floor)
    }
}

/// For all 54 functions in 2, 5, 10 and 40 dimensions, instances 1, 2 and 15: the number
/// of constraints, COCO's best value and its initial solution, the bounds; the initial
/// solution is feasible.
#[test]
fn problems_match_coco() {
    let mut worst = (0.0_f64, 0.0_f64);
    let mut n = 0;
    for r in rows(PROBLEMS) {
        let k = key(&r);
        let p = build(k);
        let m: usize = r[3].parse().unwrap();
        assert_eq!(p.constraint_count(), m, "{k:?}");
        assert_eq!(SingleObjective::constraints(&p), m, "{k:?}");
        assert_eq!(p.active_count() + p.active_count() / 2, m, "{k:?}");
        let best: f64 = r[4].parse().unwrap();
        let e = rel(p.known_optimum().unwrap(), best, 0.0);
        assert!(e <= TOL, "{k:?}: best {} vs COCO {best}", p.optimum_value());
        worst.0 = worst.0.max(e);
        let x0 = parse_vec(r[5]);
        let got = &p.initial_points()[0];
        for (a, b) in got.iter().zip(&x0) {
            let e = (a - b).abs();
            assert!(e <= TOL, "{k:?}: initial solution {got:?} vs COCO {x0:?}");
            worst.1 = worst.1.max(e);
        }
        assert!(p.values(got).1.iter().all(|g| *g <= 0.0), "{k:?}");
        assert!(p.bounds().iter().all(|b| (b.lower, b.upper) == (-5.0, 5.0)));
        assert_eq!(p.dim(), k.1);
        n += 1;
    }
    assert_eq!(n, 54 * 4 * 3);
    println!(
        "worst: best value {:.2e} relative, initial solution {:.2e} absolute",
        worst.0, worst.1
    );
}

/// At COCO's points (initial solution, uniform, optimum, near it): the objective to
/// [`TOL`] relative, every constraint to [`TOL`] relative (absolute below 1); the
/// message gives the worst difference per objective type.
#[test]
fn values_match_coco() {
    let mut probs: BTreeMap<Key, BbobConstrained> = BTreeMap::new();
    let mut worst = [(0.0_f64, 0.0_f64); 9];
    let mut failures = Vec::new();
    let mut n = 0;
    for r in rows(POINTS) {
        let k = key(&r);
        let p = probs.entry(k).or_insert_with(|| build(k));
        let x = parse_vec(r[3]);
        let f: f64 = r[4].parse().unwrap();
        let g = parse_vec(r[5]);
        let (gf, gg) = p.values(&x);
        assert_eq!(p.evaluate(&x).unwrap(), gf);
        let mv = p.evaluate_constrained(&x).unwrap();
        assert_eq!((mv.objectives[0], &mv.constraints), (gf, &gg));
        assert_eq!(gg.len(), g.len(), "{k:?}");
        let ef = rel(gf, f, 0.0);
        let eg = gg
            .iter()
            .zip(&g)
            .map(|(a, b)| rel(*a, *b, 1.0))
            .fold(0.0, f64::max);
        let w = &mut worst[(k.0 as usize - 1) / 6];
        w.0 = w.0.max(ef);
        w.1 = w.1.max(eg);
        // NaN counts as a failure.
        if !(ef <= TOL && eg <= TOL) {
            failures.push(format!("{k:?} x {x:?}: f {gf} vs {f}, g error {eg:e}"));
        }
        n += 1;
    }
    assert!(n >= 2000, "only {n} rows");
    let mut msg = String::from("worst relative error (f, g) per objective type:\n");
    for (t, (a, b)) in worst.iter().enumerate() {
        msg += &format!("  type {} ({}): {a:.2e} {b:.2e}\n", t + 1, OBJECTIVES[t]);
    }
    assert!(
        failures.is_empty(),
        "{}\n{msg}",
        failures[..failures.len().min(10)].join("\n")
    );
    println!("{msg}");
}

/// The optimum is feasible and active: the active constraints vanish there (to the
/// rounding of `x_opt − x_opt`), the inactive ones are negative, and its value is the
/// best value.
#[test]
fn optimum_is_on_the_boundary() {
    for f in [1, 2, 6, 11, 18, 24, 30, 36, 42, 48, 54] {
        let p = build((f, 5, 3));
        let (v, g) = p.values(p.optimum_point());
        assert!(rel(v, p.optimum_value(), 1.0) < 1e-12, "f{f}: {v}");
        let zeros = g.iter().filter(|&&c| c.abs() < 1e-9).count();
        assert_eq!(zeros, p.active_count(), "f{f}: {g:?}");
        assert!(g.iter().all(|&c| c <= 1e-9), "f{f}: {g:?}");
    }
}

/// Names, config errors, NaN and wrong lengths.
#[test]
fn config_and_errors() {
    let p = build((40, 10, 2));
    assert_eq!(p.name(), "bbob-constrained-f40");
    assert_eq!(p.function(), 40);
    assert!(p.evaluate(&[0.0; 3]).is_err());
    let (f, g) = p.values(&[f64::NAN; 10]);
    assert!(f.is_nan() && g.iter().all(|v| v.is_nan()));
    let e = BbobConstrained::new(55, &BbobConfig::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "name: bbob-constrained has functions 1 to 54, got 55"
    );
    let e = BbobConstrained::new(
        1,
        &BbobConfig {
            dim: 1,
            instance: 1,
        },
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "dim: BBOB needs at least 2 dimensions, got 1"
    );
}
