//! The test problems against their definitions: known fronts (closed forms), the
//! hypervolume of the true front, and config errors. Values against pymoo are in
//! `pymoo_values_agree`.

use super::*;
use tmdopt_algorithms::indicators::hypervolume;
use tmdopt_algorithms::MultiObjective;

fn problem(f: MultiFunction) -> MultiTest {
    MultiTest::build(f, &MultiTestConfig::default()).unwrap()
}

/// On the Pareto set (`g` at its minimum) each problem lies on its closed-form front;
/// off it, f2 is larger (ZDT) or the point lies outside the front's surface (DTLZ).
#[test]
fn pareto_sets_map_onto_the_closed_form_fronts() {
    for t in [0.0, 0.04, 0.25, 0.5, 0.81, 1.0] {
        let mut x = vec![0.0; 30];
        x[0] = t;
        let f = problem(MultiFunction::Zdt1).value(&x);
        assert!((f[1] - (1.0 - t.sqrt())).abs() < 1e-15);
        let f = problem(MultiFunction::Zdt2).value(&x);
        assert!((f[1] - (1.0 - t * t)).abs() < 1e-15);
        let f = problem(MultiFunction::Zdt3).value(&x);
        assert!((f[1] - (1.0 - t.sqrt() - t * (10.0 * PI * t).sin())).abs() < 1e-15);
        let f = problem(MultiFunction::Zdt4).value(&x[..10]);
        assert!((f[1] - (1.0 - t.sqrt())).abs() < 1e-13, "{f:?}");
        x[1] = 0.3; // g = 1 + 9·0.3/29 > 1: f2 = g − √(t g) grows with g
        assert!(problem(MultiFunction::Zdt1).value(&x)[1] > 1.0 - t.sqrt() + 1e-3);
    }
    for (a, b) in [(0.0, 0.0), (0.3, 0.7), (1.0, 0.5), (0.2, 1.0)] {
        let mut x = vec![0.5; 12];
        (x[0], x[1]) = (a, b);
        let f = problem(MultiFunction::Dtlz2).value(&x);
        assert!(
            (f.iter().map(|v| v * v).sum::<f64>() - 1.0).abs() < 1e-14,
            "{f:?}"
        );
        let f = problem(MultiFunction::Dtlz1).value(&x[..7]);
        assert!((f.iter().sum::<f64>() - 0.5).abs() < 1e-14, "{f:?}");
        x[5] = 0.9;
        let f = problem(MultiFunction::Dtlz2).value(&x);
        assert!(f.iter().map(|v| v * v).sum::<f64>() > 1.1);
    }
}

/// The hypervolume of each sampled true front approaches the closed form from below:
/// ZDT1/ZDT4 `1.21 − 1/3` (= 0.87667), ZDT2 `1.21 − 2/3`, DTLZ1 `1.331 − 1/48` (the
/// simplex Σf = ½ cut from the cube), DTLZ2 `1.331 − π/6` (the sphere's octant). The
/// tolerances are the discretisation's: the missing staircase area is at most Σ of the
/// gaps' products (2-D: about 1/n; 3-D grids of h divisions: about 1.5/h).
#[test]
fn known_fronts_give_the_closed_form_hypervolumes() {
    let cases = [
        (MultiFunction::Zdt1, 1.21 - 1.0 / 3.0, 2e-4),
        (MultiFunction::Zdt4, 1.21 - 1.0 / 3.0, 2e-4),
        (MultiFunction::Zdt2, 1.21 - 2.0 / 3.0, 2e-4),
        (MultiFunction::Dtlz1, 1.331 - 0.125 / 6.0, 2e-2),
        (MultiFunction::Dtlz2, 1.331 - PI / 6.0, 2e-2),
    ];
    for (f, exact, tol) in cases {
        let p = problem(f);
        let front = p.known_front(10_000).unwrap();
        let hv = hypervolume(&front, &p.reference_point().unwrap()).unwrap();
        assert!(
            hv <= exact + 1e-12 && hv > exact - tol,
            "{}: {hv} vs {exact}",
            f.id()
        );
    }
    // ZDT3's and ZDT6's fronts have no simple closed form: their samples must be
    // mutually non-dominated (by more than 1e-9 in both objectives: a piece of ZDT3
    // ends at the height where the next begins), and their hypervolumes match pymoo's exact values (quadrature over
    // the pieces; ZDT6's closed form) to the sampling's 1/n.
    for (f, exact) in [
        (MultiFunction::Zdt3, 1.331_762_908_657),
        (MultiFunction::Zdt6, 0.507_877_515),
    ] {
        let p = problem(f);
        let front = p.known_front(2_000).unwrap();
        for a in &front {
            let clearly_better = |b: &Vec<f64>| b[0] < a[0] - 1e-9 && b[1] < a[1] - 1e-9;
            assert!(!front.iter().any(clearly_better), "{a:?}");
        }
        let hv = hypervolume(&p.known_front(20_000).unwrap(), &[1.1, 1.1]).unwrap();
        assert!(
            hv <= exact + 1e-9 && hv > exact - 1e-4,
            "{}: {hv} vs {exact}",
            f.id()
        );
    }
    assert!((zdt6_f1_min() - 0.280_775_319_1).abs() < 1e-9);
}

/// Bad dimensions and objective counts name the field.
#[test]
fn config_errors_name_the_field() {
    let err = |f, dim, objectives| {
        MultiTest::build(f, &MultiTestConfig { dim, objectives })
            .unwrap_err()
            .to_string()
    };
    assert_eq!(
        err(MultiFunction::Zdt1, Some(1), None),
        "dim: zdt1 needs at least 2 variables, got 1"
    );
    assert_eq!(
        err(MultiFunction::Zdt1, None, Some(3)),
        "objectives: zdt1 has 2 objectives, got 3"
    );
    assert_eq!(
        err(MultiFunction::Dtlz2, None, Some(4)),
        "objectives: must be 2 or 3 (the exact hypervolume's range), got 4"
    );
    assert_eq!(
        err(MultiFunction::Dtlz1, Some(2), None),
        "dim: dtlz1 needs at least 3 variables, got 2"
    );
    let p = MultiTest::build(
        MultiFunction::Dtlz2,
        &MultiTestConfig {
            dim: None,
            objectives: Some(2),
        },
    )
    .unwrap();
    assert_eq!((p.dim(), p.objectives()), (11, 2));
}

/// Every value agrees with pymoo 0.6.2 (`reference.json`, 140 points: uniform in the box
/// and on the Pareto set, in the default and a small dimension) to 1e-12 relative: the
/// same formulas in another order of floating-point operations (DTLZ1's 100·(k + Σ) with
/// cosines of 20π(x − ½) loses a few more digits than the others). Bounds agree exactly.
/// DTLZ1 with 2π for 20π fails it.
#[test]
fn pymoo_values_agree() {
    let reference: serde_json::Value =
        serde_json::from_str(include_str!("reference.json")).unwrap();
    let points = reference["points"].as_array().unwrap();
    assert_eq!(points.len(), 140);
    for p in points {
        let name = p["problem"].as_str().unwrap();
        let f = MultiFunction::ALL.iter().find(|f| f.id() == name).unwrap();
        let dim = p["dim"].as_u64().unwrap() as usize;
        let m = p["n_obj"].as_u64().unwrap() as usize;
        let config = MultiTestConfig {
            dim: Some(dim),
            objectives: Some(m),
        };
        let problem = MultiTest::build(*f, &config).unwrap();
        let bounds = &reference["bounds"][name][dim.to_string()];
        for (j, b) in problem.bounds().iter().enumerate() {
            assert_eq!(b.lower, bounds["xl"][j].as_f64().unwrap());
            assert_eq!(b.upper, bounds["xu"][j].as_f64().unwrap());
        }
        let x: Vec<f64> = p["x"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let got = problem.value(&x);
        for (g, want) in got.iter().zip(p["f"].as_array().unwrap()) {
            let want = want.as_f64().unwrap();
            assert!(
                (g - want).abs() <= 1e-12 * want.abs().max(1.0),
                "{name} dim {dim}: {g} vs {want}"
            );
        }
    }
}
