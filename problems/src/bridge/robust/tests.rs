//! The robust problem's statistics: the distributions draw what they claim, the
//! statistics are what their names say, candidates of one iteration share one sample
//! (common random numbers), and a refreshed sample never lets a design win by the luck
//! of its draw.

use approx::assert_relative_eq;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use tmdopt_algorithms::{solver, Budget, Executor, Problem};
use tmdopt_algorithms::{Parts, Report, SingleObjective, Varying};

use super::*;
use crate::bridge::config::{BeamConfig, TruckConfig, VehicleConfig};
use crate::bridge::model::road::IsoProfile;

/// Mean and standard deviation (n − 1) of `n` draws of `d` around `nominal`.
fn moments(d: Distribution, nominal: f64, n: usize) -> (f64, f64) {
    let v = Variable {
        parameter: Parameter::YoungsModulus,
        distribution: d,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let xs: Vec<f64> = (0..n).map(|_| v.draw(nominal, &mut rng).unwrap()).collect();
    assert!(xs.iter().all(|x| *x > 0.0));
    mean_std(&xs)
}

/// Each distribution against its closed-form mean and standard deviation, from 200 000
/// draws. Why 4 standard errors (SE of the mean σ/√n, of the standard deviation
/// σ/√(2n)): a fixed seed makes the check deterministic, and 4 SE is far from a
/// plausible bug (a lognormal with mean = nominal instead of median is 4% off for
/// cov = 0.3; a normal not truncated is 29% off at cov = 1).
///
/// Closed forms: truncated normal N(μ, σ²) on (0, ∞), α = −μ/σ, λ = φ(α)/(1 − Φ(α)):
/// mean μ + σλ, variance σ²(1 + αλ − λ²). At cov = 1 (α = −1): λ = 0.241971/0.841345 =
/// 0.287600, mean 1.287600·μ, std 0.793528·σ. At cov = 0.5 (α = −2): λ = 0.055248, mean
/// 1.027624·μ, std 0.941516·σ = 0.470758·μ. Lognormal with median m and cov c: mean m·√(1 + c²), std
/// c·mean. Uniform(a, b): mean (a + b)/2, std (b − a)/√12.
#[test]
fn drawn_samples_have_the_stated_moments() {
    let n = 200_000;
    let check = |d, nominal, mean: f64, std: f64| {
        let (m, s) = moments(d, nominal, n);
        let (se_m, se_s) = (std / (n as f64).sqrt(), std / (2.0 * n as f64).sqrt());
        assert!((m - mean).abs() < 4.0 * se_m, "{d:?}: mean {m} vs {mean}");
        assert!((s - std).abs() < 4.0 * se_s, "{d:?}: std {s} vs {std}");
    };
    let normal = |cov| Distribution::Normal { mean: None, cov };
    check(normal(0.1), 30e9, 30e9, 3e9);
    check(
        Distribution::Normal {
            mean: Some(2.0),
            cov: 0.2,
        },
        5.0,
        2.0,
        0.4,
    );
    check(normal(1.0), 1.0, 1.287600, 0.793528);
    check(normal(0.5), 10.0, 10.27624, 4.70758);
    let c: f64 = 0.3;
    let mean = 2.0 * (1.0 + c * c).sqrt();
    check(Distribution::LogNormal { cov: c }, 2.0, mean, c * mean);
    let (a, b) = (50.0 / 3.6, 90.0 / 3.6);
    check(
        Distribution::Uniform { min: a, max: b },
        25.0,
        (a + b) / 2.0,
        (b - a) / 12f64.sqrt(),
    );
}

/// The statistics on a fixed sample, by hand: d_max = 1, 2, 4, 5 mm has mean 3 mm,
/// deviations −2, −1, 1, 2 so the sample variance is 10/3 and std 1.825742 mm; mean +
/// 1.5·std = 5.738613 mm; the 0.9 quantile sits at position 0.9·3 = 2.7 between the
/// order statistics 4 and 5: 4.7 mm; DAFs 1.0, 1.3, 1.5, 2.0 exceed 1.281 three times in
/// four: 0.75.
#[test]
fn statistics_are_what_their_names_say() {
    let s = SampleStats {
        d_max: vec![2e-3, 5e-3, 1e-3, 4e-3],
        daf: vec![1.3, 2.0, 1.0, 1.5],
    };
    assert_relative_eq!(Statistic::Mean.of(&s), 3.0, max_relative = 1e-15);
    assert_relative_eq!(
        Statistic::MeanPlusStd(1.5).of(&s),
        5.738613,
        max_relative = 1e-7
    );
    assert_relative_eq!(Statistic::Quantile(0.9).of(&s), 4.7, max_relative = 1e-14);
    assert_relative_eq!(Statistic::Quantile(0.0).of(&s), 1.0, max_relative = 1e-15);
    assert_relative_eq!(Statistic::Quantile(1.0).of(&s), 5.0, max_relative = 1e-15);
    assert_eq!(Statistic::Exceedance(1.281).of(&s), 0.75);
    // Strictly above: a DAF equal to the limit does not exceed it.
    assert_eq!(Statistic::Exceedance(1.5).of(&s), 0.25);
}

fn nominal() -> Nominal {
    Nominal {
        bridge: BeamConfig::default(),
        vehicle: VehicleConfig::Truck(TruckConfig::default()),
        road: IsoProfile::class('C', 0).unwrap(),
        speed: 25.0,
        dt: 2e-3,
        contact: Contact::Bilateral,
        extent: Default::default(),
    }
}

fn variables() -> Vec<Variable> {
    let normal = |parameter, cov| Variable {
        parameter,
        distribution: Distribution::Normal { mean: None, cov },
    };
    vec![
        normal(Parameter::YoungsModulus, 0.1),
        normal(Parameter::Gd0, 0.2),
        normal(Parameter::TmdDetuning, 0.05),
        Variable {
            parameter: Parameter::Speed,
            distribution: Distribution::Uniform {
                min: 50.0 / 3.6,
                max: 90.0 / 3.6,
            },
        },
    ]
}

fn one_tmd(k: [f64; 2], c: [f64; 2]) -> Vec<TmdSpec> {
    vec![TmdSpec {
        node: 18,
        mass: 4498.2,
        k_bounds: k,
        c_bounds: c,
    }]
}

fn problem(statistic: Statistic, samples: usize, refresh: bool) -> RobustBridgeTmd {
    let (n, v) = (nominal(), variables());
    let tmds = one_tmd([0.0, 3e8], [0.0, 3e5]);
    let p = RobustBridgeTmd::new(&n, tmds, &v, samples, statistic, 42).unwrap();
    if refresh {
        p.with_refresh(&n, &v, 42)
    } else {
        p
    }
}

const DESIGNS: [[f64; 2]; 3] = [[1.7e7, 8e4], [1.5e7, 2e4], [2e7, 1.5e5]];

/// `evaluate`, `evaluate_batch` (samples outer, candidates inner) and the combined
/// per-member parts give the same cost, bit for bit, for every statistic; and every candidate of one iteration sees the same
/// members: the static deflection d_max/DAF of each member is the same whichever design
/// is evaluated (common random numbers).
#[test]
fn candidates_of_one_iteration_share_one_sample() {
    for statistic in [
        Statistic::Mean,
        Statistic::MeanPlusStd(1.0),
        Statistic::Quantile(0.9),
        Statistic::Exceedance(1.1),
    ] {
        let p = problem(statistic, 4, false);
        let xs: Vec<Vec<f64>> = DESIGNS.iter().map(|d| d.to_vec()).collect();
        let mut batch = vec![Ok(0.0); xs.len()];
        p.evaluate_batch(&xs, &mut batch);
        assert_eq!(p.parts(), 4);
        for (x, b) in xs.iter().zip(&batch) {
            let one = p.evaluate(x).unwrap();
            assert_eq!(
                one.to_bits(),
                b.as_ref().unwrap().to_bits(),
                "{statistic:?}"
            );
            // The parts an MPI run spreads over ranks (one per member) combine to it.
            let parts: Vec<Vec<f64>> = (0..4).map(|m| p.evaluate_part(x, m).unwrap()).collect();
            let combined = p.combine_parts(x, &parts).unwrap();
            assert_eq!(combined.to_bits(), one.to_bits(), "{statistic:?}");
            assert!(p.combine_parts(x, &parts[..3]).is_err());
        }
        assert!(p.evaluate_part(&xs[0], 4).is_err());
        // The same parts, all designs of a member at once (what an MPI rank's block runs).
        for m in 0..4 {
            let mut out = vec![Ok(Vec::new()); xs.len()];
            p.evaluate_part_batch(&xs, m, &mut out);
            for (x, got) in xs.iter().zip(&out) {
                let want = p.evaluate_part(x, m).unwrap()[0].to_bits();
                assert_eq!(got.as_ref().unwrap()[0].to_bits(), want, "member {m}");
            }
        }
        let mut out = vec![Ok(Vec::new()); 2];
        p.evaluate_part_batch(&xs[..2], 4, &mut out);
        assert!(out.iter().all(|o| o.is_err()));
    }
    let p = problem(Statistic::Mean, 4, false);
    let statics = |x: Option<&[f64]>| -> Vec<f64> {
        let s = p.sample_stats(x).unwrap();
        s.d_max.iter().zip(&s.daf).map(|(d, f)| d / f).collect()
    };
    let bare = statics(None);
    for d in DESIGNS {
        for (a, b) in statics(Some(&d)).iter().zip(&bare) {
            assert_relative_eq!(*a, *b, max_relative = 1e-14);
        }
    }
    // The members differ from each other (the sample is random) but not between designs.
    assert!(bare.windows(2).any(|w| (w[0] / w[1] - 1.0).abs() > 1e-3));
}

/// The full performances of the report path (whole crossings with contact forces and
/// strokes) agree with the objective's d_max path member by member: the same sample in
/// the same order, d_max to 1e-12 (the two integrate the same system; the objective's
/// path records no envelope), DAF against each member's own static deflection.
#[test]
fn sample_performance_matches_the_objective_path() {
    let p = problem(Statistic::Mean, 4, false);
    for x in [None, Some(&DESIGNS[0][..])] {
        let s = p.sample_stats(x).unwrap();
        let perf = p.sample_performance(x).unwrap();
        assert_eq!(perf.len(), 4);
        for ((q, d), f) in perf.iter().zip(&s.d_max).zip(&s.daf) {
            assert_relative_eq!(q.d_max, *d, max_relative = 1e-12);
            assert_relative_eq!(q.daf, *f, max_relative = 1e-12);
            assert_eq!(q.tmd_max_stroke.len(), usize::from(x.is_some()));
            assert_eq!(q.min_contact_force.len(), 3);
        }
    }
}

/// With `refresh`, iteration i ≥ 1 draws its own sample from the seed and i: candidates
/// within an iteration share it, a new iteration changes it, and the same iteration of
/// a rebuilt problem draws the same one.
#[test]
fn refreshed_samples_are_per_iteration_and_reproducible() {
    let p = problem(Statistic::Mean, 3, true);
    assert!(p.as_varying().is_some());
    let x = DESIGNS[0];
    let c0 = p.evaluate(&x).unwrap();
    p.start_iteration(0).unwrap();
    assert_eq!(
        p.evaluate(&x).unwrap(),
        c0,
        "iteration 0 keeps the first sample"
    );
    p.start_iteration(1).unwrap();
    let c1 = p.evaluate(&x).unwrap();
    assert!((c1 / c0 - 1.0).abs() > 1e-4, "{c0} {c1}");
    let q = problem(Statistic::Mean, 3, true);
    q.start_iteration(1).unwrap();
    assert_eq!(q.evaluate(&x).unwrap(), c1);
    assert!(problem(Statistic::Mean, 3, false).as_varying().is_none());
}

/// The bug this guards against: with a refreshed sample the leader and the best cost
/// kept values from earlier, easier samples, so the reported best cost was the luckiest
/// draw and not the design's statistic. Here a single design is the whole search space
/// (bounds of zero width), so every candidate is the same design: its reported cost must
/// be exactly its mean on the last sample, the reported metric, and a free search must
/// report a best cost equal to its metric too. The validation sample is reported beside.
#[test]
fn a_refreshed_run_reports_the_best_design_on_the_last_sample() {
    let (n, v) = (nominal(), variables());
    let [k, c] = DESIGNS[0];
    for (tmds, what) in [
        (one_tmd([k, k], [c, c]), "one design"),
        (one_tmd([0.0, 3e8], [0.0, 3e5]), "free search"),
    ] {
        let p = RobustBridgeTmd::new(&n, tmds, &v, 3, Statistic::Mean, 42)
            .unwrap()
            .with_refresh(&n, &v, 42);
        for name in ["woa", "ga", "random"] {
            let mut opt = solver::find(name)
                .unwrap()
                .build(&serde_json::json!({"population": 4}))
                .unwrap();
            let budget = Budget {
                max_iterations: Some(4),
                max_evaluations: Some(60),
                ..Default::default()
            };
            let r = Executor::new(&p, budget.check().unwrap(), 7)
                .run(opt.as_mut())
                .unwrap();
            let metrics = p.metrics(&r.best_x);
            let get = |key: &str| {
                metrics
                    .iter()
                    .find(|(k, _)| k == key)
                    .map(|(_, v)| *v)
                    .unwrap_or_else(|| panic!("{key} in {metrics:?}"))
            };
            assert_eq!(r.best_cost, get("mean_dynamic_max_mm"), "{what}, {name}");
            assert_eq!(get("validation_samples"), 3.0);
            assert!(get("validation_mean_dynamic_max_mm") > 0.0);
        }
    }
}

/// Optimisers that cannot re-score what they keep are refused on a refreshed problem
/// before anything is evaluated.
#[test]
fn refresh_needs_an_optimiser_that_rescores() {
    let p = problem(Statistic::Mean, 2, true);
    let mut pso = solver::find("pso")
        .unwrap()
        .build(&serde_json::json!({}))
        .unwrap();
    let budget = Budget {
        max_evaluations: Some(10),
        ..Default::default()
    };
    let e = Executor::new(&p, budget.check().unwrap(), 1)
        .run(pso.as_mut())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("optimizer: pso keeps costs"), "{e}");
}

/// On class E roads the truck loses tyre contact in every member: the count is reported
/// with either contact model, the warning (d_max from tyres glued to the road) only with
/// bilateral contact, where it is true.
#[test]
fn lost_contact_is_counted_and_warned_only_when_bilateral() {
    for contact in [Contact::Bilateral, Contact::Unilateral] {
        let n = Nominal {
            road: IsoProfile::class('E', 0).unwrap(),
            contact,
            ..nominal()
        };
        let tmds = one_tmd([0.0, 3e8], [0.0, 3e5]);
        let p = RobustBridgeTmd::new(&n, tmds, &variables(), 2, Statistic::Mean, 42).unwrap();
        let d = p.details(&DESIGNS[0]);
        assert_eq!(d["samples_contact_lost"], 2, "{contact:?}");
        let warned = d
            .get("warnings")
            .is_some_and(|w| w.to_string().contains("lost contact"));
        assert_eq!(warned, contact == Contact::Bilateral, "{contact:?}");
    }
}
