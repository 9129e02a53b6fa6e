//! `bbob-mixint` against cocoex 2.8.4's own values (scripts/coco_suites_reference.py).

use std::collections::BTreeMap;

use tmdopt_algorithms::{Problem, SingleObjective, VariableType};

use super::*;
use crate::bbob::reference_table::{key, parse_vec, rows, Key};

/// `function,dim,instance,number_of_integer_variables,lower,upper,best_value,initial_solution`.
const PROBLEMS: &str = include_str!("reference_problems.csv");
/// `function,dim,instance,x,f` rows.
const POINTS: &str = include_str!("reference.csv");

/// Relative tolerance against COCO: the values are [`Bbob`]'s (equal to COCO's within
/// 1e-11, see its tests) at inner points computed with COCO's operations in COCO's
/// order, times a power of 10. A plausible bug is ≫ 1e-9: a wrong lattice, offset,
/// arity or rounding moves an inner coordinate by at least `8/17 ≈ 0.5`, a wrong
/// scaling factor changes `f` tenfold.
const RTOL: f64 = 1e-9;

fn build(k: Key) -> BbobMixint {
    BbobMixint::new(
        k.0,
        &BbobConfig {
            dim: k.1,
            instance: k.2,
        },
    )
    .unwrap()
}

fn rel(got: f64, want: f64) -> f64 {
    if got == want {
        0.0
    } else {
        (got - want).abs() / want.abs()
    }
}

/// For all 24 functions in 5, 10, 20 and 40 dimensions, instances 1, 2 and 15: the bounds
/// (integer ends for the integer variables), the variable types, COCO's best value and
/// initial solution.
#[test]
fn problems_match_coco() {
    let mut n = 0;
    for r in rows(PROBLEMS) {
        let k = key(&r);
        let p = build(k);
        let ints: usize = r[3].parse().unwrap();
        let (lo, up) = (parse_vec(r[4]), parse_vec(r[5]));
        assert_eq!(p.integer_count(), ints, "{k:?}");
        let types = p.variable_types();
        for (i, b) in p.bounds().iter().enumerate() {
            assert_eq!((b.lower, b.upper), (lo[i], up[i]), "{k:?} variable {i}");
            let t = if i < ints {
                assert_eq!(b.upper.fract(), 0.0);
                VariableType::Integer
            } else {
                VariableType::Continuous
            };
            assert_eq!(types[i], t, "{k:?} variable {i}");
        }
        let best: f64 = r[6].parse().unwrap();
        assert!(
            rel(p.known_optimum().unwrap(), best) <= 1e-15,
            "{k:?}: {} vs {best}",
            p.optimum_value()
        );
        assert_eq!(p.initial_solution(), parse_vec(r[7]), "{k:?}");
        n += 1;
    }
    assert_eq!(n, 24 * 4 * 3);
}

/// At COCO's points (the initial solution, COCO's best parameter, integer points in the
/// bounds and points off the lattice or outside the bounds): the value to [`RTOL`]; the
/// message lists the worst relative error per function.
#[test]
fn values_match_coco() {
    let mut probs: BTreeMap<Key, BbobMixint> = BTreeMap::new();
    let mut worst = [0.0_f64; 24];
    let mut failures = Vec::new();
    let mut n = 0;
    for r in rows(POINTS) {
        let k = key(&r);
        let p = probs.entry(k).or_insert_with(|| build(k));
        let x = parse_vec(r[3]);
        let want: f64 = r[4].parse().unwrap();
        let got = p.evaluate(&x).unwrap();
        let e = rel(got, want);
        worst[k.0 as usize - 1] = worst[k.0 as usize - 1].max(e);
        if e.is_nan() || e > RTOL {
            failures.push(format!("{k:?} x {x:?}: {got} vs COCO {want}"));
        }
        n += 1;
    }
    assert!(n >= 1700, "only {n} rows");
    let msg: Vec<String> = worst
        .iter()
        .enumerate()
        .map(|(f, e)| format!("f{} {e:.2e}", f + 1))
        .collect();
    let msg = format!("worst relative error per function: {}", msg.join(", "));
    assert!(
        failures.is_empty(),
        "{}\n{msg}",
        failures[..failures.len().min(10)].join("\n")
    );
    println!("{msg}");
}

/// The optimum point is a lattice point with the best value; COCO's published values.
#[test]
fn optimum_and_published_values() {
    for f in 1..=24 {
        let p = build((f, 10, 4));
        let v = p.value(p.optimum_point());
        assert!(
            (v - p.optimum_value()).abs() <= 1e-9 * p.optimum_value().abs().max(1.0),
            "f{f}: {v} vs {}",
            p.optimum_value()
        );
    }
    let p = build((1, 5, 1));
    assert_eq!(p.optimum_point()[..4], [1.0, 1.0, 3.0, 12.0]);
    assert_eq!(p.value(&[1.0, 2.0, 4.0, 8.0, 0.0]), 93.56006469194584);
    let p = build((2, 5, 1));
    let a = p.value(&[-3.0, 10.0, 100.0, 20.2, 0.0]);
    assert_eq!(a, p.value(&[0.0, 3.0, 7.0, 15.0, 0.0]));
    let a = p.value(&[0.5, 2.5, -0.5, 1.5, 0.0]);
    assert_eq!(a, p.value(&[1.0, 3.0, 0.0, 2.0, 0.0]));
}

/// Names and config errors: dimensions not multiples of 5, and the largescale ones.
#[test]
fn config_and_errors() {
    let p = build((7, 20, 1));
    assert_eq!(p.name(), "bbob-mixint-f7");
    assert_eq!(p.function(), 7);
    assert!(p.evaluate(&[0.0; 3]).is_err());
    assert!(p.value(&[f64::NAN; 20]).is_nan());
    let err = |f, dim| {
        BbobMixint::new(f, &BbobConfig { dim, instance: 1 })
            .unwrap_err()
            .to_string()
    };
    assert_eq!(
        err(25, 10),
        "name: bbob-mixint has functions 1 to 24, got 25"
    );
    assert_eq!(
        err(1, 12),
        "dim: bbob-mixint needs a positive multiple of 5 dimensions, got 12"
    );
    assert!(err(1, 80)
        .starts_with("dim: bbob-mixint in 80 dimensions is built on COCO's bbob-largescale"));
    assert!(err(1, 160).ends_with("got 160"));
}
