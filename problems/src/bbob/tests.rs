//! The functions against COCO's own values, their optima, the config's errors.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use tmdopt_algorithms::SingleObjective;

use tmdopt_algorithms::Problem;

use super::*;
use crate::bbob::reference_table::{key, parse_vec, rows, Key};

/// `function,dim,instance,x_1;…;x_D,f` rows computed by COCO (scripts/bbob_reference.py).
const REFERENCE: &str = include_str!("reference.csv");
/// `function,dim,instance,x_opt,f(x_opt),f_opt` rows (COCO's best parameter and its
/// value; ioh's optimum value).
const OPTIMA: &str = include_str!("reference_optima.csv");

/// Relative tolerance against COCO. COCO evaluates in double precision with the same
/// operations in the same order (this module follows its code), so differences come only
/// from the last bits of libm's `exp`/`log`/`sin`/`cos`/`pow` and, where the order
/// differs, from summation: a few ulps amplified by at most the conditioning of the
/// functions near the reference points, far below 1e-9 relative. A plausible bug changes
/// `f` by ≫ 1e-9: a wrong rotation or `x_opt` seed moves the optimum by O(1), a missing
/// `T_osz` changes coordinates by up to 10 %, a wrong `Λ^α` exponent changes terms by
/// factors of `α^(1/(D−1))`.
const RTOL: f64 = 1e-9;

/// The problems of the table, built once each.
fn problems(keys: impl Iterator<Item = Key>) -> BTreeMap<Key, Bbob> {
    keys.map(|k| {
        let p = Bbob::new(
            k.0,
            &BbobConfig {
                dim: k.1,
                instance: k.2,
            },
        )
        .unwrap();
        (k, p)
    })
    .collect()
}

/// Every row of COCO's table (4 400 points: all 24 functions in 2, 3, 5, 10, 20 and 40
/// dimensions, instances 1–15, uniform in the domain, near the optimum and a few
/// outside the domain) agrees within [`RTOL`]; the message lists the worst relative
/// error of every function.
#[test]
fn bbob_values_match_coco() {
    let table: Vec<(Key, Vec<f64>, f64)> = rows(REFERENCE)
        .map(|r| (key(&r), parse_vec(r[3]), r[4].parse().unwrap()))
        .collect();
    assert!(table.len() >= 1200, "only {} reference rows", table.len());
    let probs = problems(table.iter().map(|(k, _, _)| *k));
    let mut worst: Vec<(f64, String)> = vec![(0.0, String::new()); 24];
    let mut failures = 0;
    for ((f, d, i), x, want) in &table {
        let p = &probs[&(*f, *d, *i)];
        assert_eq!(x.len(), *d);
        let got = p.evaluate(x).unwrap();
        let rel = (got - want).abs() / want.abs();
        let rel = if got == *want { 0.0 } else { rel };
        // NaN counts as a failure.
        let ok = rel <= RTOL;
        if !ok {
            failures += 1;
        }
        let w = &mut worst[*f as usize - 1];
        let not_worse = rel <= w.0;
        if !not_worse {
            *w = (rel, format!("d {d} i {i}: got {got:e}, COCO {want:e}"));
        }
    }
    let mut msg = format!(
        "{failures} of {} rows differ from COCO by more than {RTOL:e} (relative)\n\
         worst relative error per function:\n",
        table.len()
    );
    for (k, (rel, at)) in worst.iter().enumerate() {
        let _ = writeln!(msg, "  f{:<2} {rel:9.2e}  {at}", k + 1);
    }
    assert_eq!(failures, 0, "{msg}");
    // Shown with --nocapture.
    println!("{msg}");
}

/// For every (function, dimension, instance) of the table: the optimum point is COCO's
/// best parameter (to 1e-12: COCO derives some of them through rotations), the known
/// optimum is ioh's `f_opt` exactly (both round the same Cauchy number to hundredths)
/// and our value at the optimum point is COCO's (to [`RTOL`], absolute below 1: for
/// f_opt near 0 the relative error of a value ≈ 0 is meaningless) and `f_opt` (to
/// 1e-9·max(1, |f_opt|): at `x_opt` some functions leave a rounding residue).
#[test]
fn bbob_optima_match_coco_and_ioh() {
    let table: Vec<(Key, Vec<f64>, f64, f64)> = rows(OPTIMA)
        .map(|r| {
            (
                key(&r),
                parse_vec(r[3]),
                r[4].parse().unwrap(),
                r[5].parse().unwrap(),
            )
        })
        .collect();
    assert!(table.len() >= 24 * 6, "only {} optima", table.len());
    let probs = problems(table.iter().map(|(k, ..)| *k));
    let mut bad = Vec::new();
    for (k, xopt, f_at, fopt) in &table {
        let p = &probs[k];
        let dx = p
            .optimum_point()
            .iter()
            .zip(xopt)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let v = p.value(p.optimum_point());
        let scale = fopt.abs().max(1.0);
        let ok = dx <= 1e-12
            && p.known_optimum() == Some(*fopt)
            && (v - f_at).abs() <= RTOL * f_at.abs().max(1.0)
            && (v - fopt).abs() <= 1e-9 * scale;
        if !ok {
            bad.push(format!(
                "f{} d{} i{}: |x_opt − COCO| = {dx:e}, f_opt {:?} vs ioh {fopt}, \
                 f(x_opt) {v} vs COCO {f_at}",
                k.0,
                k.1,
                k.2,
                p.known_optimum()
            ));
        }
        assert!(p.optimum_point().iter().all(|x| (-5.0..=5.0).contains(x)));
    }
    assert!(
        bad.is_empty(),
        "{} mismatches:\n{}",
        bad.len(),
        bad.join("\n")
    );
}

/// No point of a random sample beats `f_opt` (every function is `f_opt` plus a
/// non-negative term).
#[test]
fn bbob_random_points_never_beat_the_optimum() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for f in 1..=COUNT {
        for (dim, instance) in [(2, 3), (7, 1), (12, 101)] {
            let p = Bbob::new(f, &BbobConfig { dim, instance }).unwrap();
            let fopt = p.optimum_value();
            for _ in 0..300 {
                let x: Vec<f64> = (0..dim).map(|_| rng.random_range(-5.0..=5.0)).collect();
                let v = p.value(&x);
                assert!(v >= fopt - 1e-9, "f{f} d{dim}: {v} < f_opt {fopt} at {x:?}");
            }
        }
    }
}

/// Batch evaluation equals point-wise evaluation, also from several threads at once
/// (the problem is only read), and rejects a point of the wrong dimension.
#[test]
fn bbob_evaluation_is_pure() {
    use rayon::prelude::*;
    for f in [1, 7, 15, 21, 24] {
        let p = Bbob::new(f, &BbobConfig::default()).unwrap();
        let xs: Vec<Vec<f64>> = (0..64)
            .map(|k| {
                (0..10)
                    .map(|j| ((k * 10 + j) as f64 * 0.37).sin() * 5.0)
                    .collect()
            })
            .collect();
        let mut out = vec![Ok(0.0); xs.len()];
        p.evaluate_batch(&xs, &mut out);
        let par: Vec<f64> = xs.par_iter().map(|x| p.evaluate(x).unwrap()).collect();
        for ((x, o), q) in xs.iter().zip(&out).zip(&par) {
            let v = p.value(x);
            assert_eq!(o.as_ref().unwrap().to_bits(), v.to_bits());
            assert_eq!(q.to_bits(), v.to_bits());
        }
        let e = p.evaluate(&[0.0; 3]).unwrap_err();
        assert!(
            e.message.contains("3 coordinates, expected 10"),
            "{}",
            e.message
        );
    }
}

/// Names, ids and the IOH names; the config's defaults and errors (named by field).
#[test]
fn bbob_names_and_config() {
    let p = Bbob::new(19, &BbobConfig::default()).unwrap();
    assert_eq!(p.name(), "bbob-f19");
    assert_eq!(p.bbob_id(), 19);
    assert_eq!(p.ioh_name(), "GriewankRosenbrock");
    assert_eq!(p.short_name(), "GriewankRosenbrock");
    assert_eq!(p.alias(), "griewank-rosenbrock");
    assert_eq!(p.dim(), 10);
    assert_eq!(p.instance(), 1);
    assert!(p.bounds().iter().all(|b| b.lower == -5.0 && b.upper == 5.0));
    let err = |f, dim, instance| {
        Bbob::new(f, &BbobConfig { dim, instance })
            .unwrap_err()
            .to_string()
    };
    assert_eq!(err(1, 1, 1), "dim: BBOB needs at least 2 dimensions, got 1");
    assert_eq!(err(1, 0, 1), "dim: BBOB needs at least 2 dimensions, got 0");
    assert!(err(1, MAX_DIM + 1, 1).starts_with("dim: BBOB supports at most 1000"));
    assert_eq!(
        err(2, 5, 0),
        "instance: BBOB instances are numbered from 1, got 0"
    );
    assert!(err(2, 5, MAX_INSTANCE + 1).starts_with("instance: must be at most 200000"));
    assert!(err(25, 5, 1).starts_with("name: BBOB has functions 1 to 24"));
    assert!(err(0, 5, 1).starts_with("name:"));
    // The largest instance still builds (its seeds fit the legacy generator).
    Bbob::new(
        24,
        &BbobConfig {
            dim: 3,
            instance: MAX_INSTANCE,
        },
    )
    .unwrap();
}
