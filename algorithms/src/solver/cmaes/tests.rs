//! CMA-ES against pycma and the tutorial's equations, its restarts and stopping tests.
//!
//! The reference numbers come from `reference.py` next to this file (pycma 4.6.0,
//! numpy 2): `python3 algorithms/src/solver/cmaes/reference.py`.

use approx::assert_relative_eq;

use super::bounds::{phenotype, transform, MARGIN};
use super::stopping::{check, History, RunInfo};
use super::strategy::{Distribution, Strategy};
use super::*;
use crate::core::rng::rng_from_seed;
use crate::{Budget, Evaluator, Executor, FnProblem, Termination};

fn cma(params: serde_json::Value) -> CmaEs {
    let config: CmaEsConfig = serde_json::from_value(params).unwrap();
    CmaEs::new(config.check().unwrap())
}

/// Default strategy parameters: weights, μ_eff, c_c, c_1, c_μ as printed by pycma
/// (`es.sp` of `cma.CMAEvolutionStrategy(n * [0.5], 0.2)`, part 1 of `reference.py`);
/// c_σ and d_σ from the tutorial's formulas (pycma 4.6 uses `+ 3` in c_σ's denominator
/// and caps it at 0.5). Both compute the same formulas in a different order, so they
/// agree to a few ulps: 1e-14 relative. A wrong learning rate (c_μ without its 1/4, a
/// different α_cov) or weight normalisation is off by a percent or more.
#[test]
fn default_parameters_match_pycma_and_the_tutorial() {
    struct Expected {
        n: usize,
        lambda: usize,
        weights: &'static [f64],
        mueff: f64,
        cc: f64,
        c1: f64,
        cmu: f64,
        cs: f64,
        ds: f64,
    }
    let cases = [
        Expected {
            n: 2,
            lambda: 6,
            weights: &[
                0.6370425712412168,
                0.28457025743803294,
                0.07838717132075033,
                -0.28638378259655295,
                -0.7649580940851277,
                -1.1559817781589212,
            ],
            mueff: 2.0286114646100617,
            cc: 0.6245545390268264,
            c1: 0.1548153998964136,
            cmu: 0.08559277942666424,
            cs: 0.44620498737831715,
            ds: 1.4462049873783172,
        },
        Expected {
            n: 10,
            lambda: 10,
            weights: &[
                0.45627264690340597,
                0.2707530970017852,
                0.16223111715866978,
                0.08523354710016448,
                0.025509591835974777,
                -0.08001260758087224,
                -0.22176416099914653,
                -0.34455494178482093,
                -0.45286408637842196,
                -0.5497499176973853,
            ],
            mueff: 3.1672992814107017,
            cc: 0.29499038303562225,
            c1: 0.015283824524751714,
            cmu: 0.02355177665041747,
            cs: 0.28442858794636744,
            ds: 1.2844285879463675,
        },
    ];
    for e in cases {
        assert_eq!(default_population(e.n), e.lambda);
        let sp = Strategy::new(e.n, e.lambda);
        assert_eq!(sp.mu, e.lambda / 2);
        for (w, x) in sp.weights.iter().zip(e.weights) {
            assert_relative_eq!(*w, *x, max_relative = 1e-14);
        }
        for (got, want) in [
            (sp.mueff, e.mueff),
            (sp.cc, e.cc),
            (sp.c1, e.c1),
            (sp.cmu, e.cmu),
            (sp.cs, e.cs),
            (sp.ds, e.ds),
        ] {
            assert_relative_eq!(got, want, max_relative = 1e-14);
        }
    }
}

/// One generation of the update against the tutorial's equations written out with numpy
/// (part 3 of `reference.py`: `C^{-1/2}` as `B D^{-1} Bᵀ`, `‖C^{-1/2} y‖` for the active
/// weights, pycma's recombination weights, n = 3, λ = 7 with a zero weight), once with
/// `h_σ = 1` and once with a long `p_σ` that makes `h_σ = 0`. Same arithmetic up to
/// rounding on O(1) numbers: 1e-13 absolute. A dropped `h_σ`, a missing `δ(h_σ)`
/// correction, the Mahalanobis factor of the negative weights or a wrong `c_σ` changes
/// some entry by 1e-3 or more.
#[test]
fn one_generation_matches_the_tutorial_equations() {
    let sp = Strategy::new(3, 7);
    let want_w = [
        0.5856451065097651,
        0.29282255325488254,
        0.12153234023535246,
        0.0,
        -0.4241269418431742,
        -0.7706638857059223,
        -1.0636566969842556,
    ];
    for (w, x) in sp.weights.iter().zip(want_w) {
        assert_relative_eq!(*w, x, max_relative = 1e-14);
    }
    let b = vec![
        -0.7955572841757299,
        -0.5931165301076241,
        -0.12369878458589825,
        0.238667185252719,
        -0.49444108944846354,
        0.8358025985533671,
        -0.5568900989230109,
        0.6354060046758361,
        0.5349136630741549,
    ];
    let c = vec![
        0.5712206236202878,
        -0.16775823349322147,
        -0.5307829909546492,
        -0.16775823349322147,
        3.0529764322583413,
        1.440930233101034,
        -0.5307829909546492,
        1.440930233101034,
        1.6258029441213708,
    ];
    let z = vec![
        vec![0.3, -1.2, 0.8],
        vec![1.5, 0.2, -0.4],
        vec![-0.7, 0.9, 1.1],
        vec![0.1, 0.1, -2.0],
        vec![-1.3, -0.5, 0.6],
        vec![0.8, 1.7, 0.2],
        vec![-0.2, -0.9, -1.4],
    ];
    let f: [f64; 7] = [3.0, 1.0, 4.0, 1.5, 9.0, 2.6, 5.0];
    struct Case {
        ps: [f64; 3],
        hsig: bool,
        mean: [f64; 3],
        ps_new: [f64; 3],
        pc_new: [f64; 3],
        sigma: f64,
        c: [f64; 9],
    }
    let cases = [
        Case {
            ps: [0.1, -0.2, 0.3],
            hsig: true,
            mean: [0.21753820093774218, 0.22309161651956105, 0.518665409079674],
            ps_new: [
                -1.0502316163340113,
                -0.8472468022594528,
                -0.7510945396695861,
            ],
            pc_new: [
                -0.5335486101886585,
                -1.8216248229069347,
                -1.2659104324558743,
            ],
            sigma: 0.19807939745216596,
            c: [
                0.5230271758537249,
                -0.020765026370250433,
                -0.3695998951830858,
                -0.020765026370250433,
                3.2071527602180834,
                1.425304231732664,
                -0.3695998951830858,
                1.425304231732664,
                1.4759485996136341,
            ],
        },
        Case {
            ps: [8.0, -8.0, 8.0],
            hsig: false,
            mean: [0.21753820093774218, 0.22309161651956105, 0.518665409079674],
            ps_new: [3.5719872749913018, -5.410956593694572, 3.7541061518753396],
            pc_new: [
                0.022059933855699057,
                0.044119867711398114,
                -0.044119867711398114,
            ],
            sigma: 0.5904418286494325,
            c: [
                0.53997998711717,
                -0.1273993972094039,
                -0.4760227079369447,
                -0.1273993972094039,
                3.124464627308534,
                1.3146726063559229,
                -0.4760227079369447,
                1.3146726063559229,
                1.4478690572099342,
            ],
        },
    ];
    for case in cases {
        let mut dist = Distribution {
            mean: vec![0.3, 0.5, 0.7],
            sigma: 0.2,
            c: c.clone(),
            b: b.clone(),
            d: vec![0.5, 1.0, 2.0],
            pc: vec![0.05, 0.1, -0.1],
            ps: case.ps.to_vec(),
            generation: 4,
            decomposed_at: 4,
        };
        let sample = dist.sample(z.clone());
        let mut order: Vec<usize> = (0..7).collect();
        order.sort_by(|&a, &b| f[a].total_cmp(&f[b]));
        assert_eq!(dist.update(&sp, &sample, &order), case.hsig);
        let close = |got: &[f64], want: &[f64]| {
            for (g, w) in got.iter().zip(want) {
                assert_relative_eq!(*g, *w, epsilon = 1e-13);
            }
        };
        close(&dist.mean, &case.mean);
        close(&dist.ps, &case.ps_new);
        close(&dist.pc, &case.pc_new);
        close(&dist.c, &case.c);
        assert_relative_eq!(dist.sigma, case.sigma, epsilon = 1e-13);
        assert_eq!(dist.generation, 5);
    }
}

/// pycma's `BoxConstraintsLinQuadTransformation([[0, 1]])` at the points of part 2 of
/// `reference.py`: the same operations, except pycma's floor division `//` for the
/// periodic shift, so agreement to rounding (1e-12 on values in [0, 1]).
#[test]
fn bound_transform_matches_pycma() {
    let x = [
        -7.3, -1.2, -0.6, -0.3, -0.05, -0.02, 0.0, 0.03, 0.05, 0.5, 0.95, 0.97, 1.0, 1.04, 1.05,
        1.2, 1.7, 2.15, 9.81,
    ];
    let t = [
        0.5999999999999991,
        0.9875,
        0.4999999999999999,
        0.2,
        0.0,
        0.0045000000000000005,
        0.012500000000000002,
        0.032,
        0.05,
        0.5,
        0.95,
        0.968,
        0.9874999999999999,
        0.9994999999999999,
        1.0,
        0.9,
        0.40000000000000024,
        3.4763035496189607e-31,
        0.9919999999999999,
    ];
    for (x, t) in x.iter().zip(t) {
        assert_relative_eq!(transform(*x), t, epsilon = 1e-12);
    }
}

/// The transformation maps every real into [0, 1], is exactly the identity on the inner
/// [0.05, 0.95] and continuous (no jump larger than the slope bound 1 times the step).
#[test]
fn bound_transform_maps_into_the_box_and_is_the_identity_inside() {
    let mut prev = transform(-50.0);
    let h = 1e-4;
    for k in 1..1_000_000 {
        let g = -50.0 + k as f64 * h;
        let t = transform(g);
        assert!((0.0..=1.0).contains(&t), "{g} -> {t}");
        assert!((t - prev).abs() <= h * (1.0 + 1e-6), "jump at {g}");
        prev = t;
        if (MARGIN..=1.0 - MARGIN).contains(&g) {
            assert_eq!(t, g);
        }
    }
    for g in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300] {
        assert!((0.0..=1.0).contains(&transform(g)), "{g}");
    }
    // A zero-width variable stays at its value; the others are mapped into their ranges.
    let bounds = [
        Bounds::new(-1.0, 3.0).unwrap(),
        Bounds::new(2.0, 2.0).unwrap(),
        Bounds::new(1e6, 1e6 + 1e-9).unwrap(),
    ];
    let free = bounds::free_variables(&bounds);
    assert_eq!(free, vec![0, 2]);
    for g in [[0.5, 0.5], [-3.0, 7.0], [1.0, f64::NAN], [1e20, -1e20]] {
        let x = phenotype(&g, &bounds, &free);
        assert_eq!(x[1], 2.0);
        assert!(x.iter().zip(&bounds).all(|(v, b)| b.contains(*v)), "{x:?}");
    }
    assert_eq!(phenotype(&[0.5, 0.5], &bounds, &free)[0], 1.0);
}

/// An n-D ellipsoid `Σ 10^{6 i/(n−1)} (R x)_i²` rotated by the orthonormal DCT-II matrix
/// `R`, on [−5, 5]ⁿ; optimum 0 at the origin.
fn rotated_ellipsoid(n: usize) -> FnProblem {
    let pi = std::f64::consts::PI;
    let r: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            let s = if i == 0 {
                1.0 / (n as f64).sqrt()
            } else {
                (2.0 / n as f64).sqrt()
            };
            (0..n)
                .map(|j| s * (pi * i as f64 * (2 * j + 1) as f64 / (2 * n) as f64).cos())
                .collect()
        })
        .collect();
    FnProblem::new(
        "ellipsoid",
        vec![Bounds::new(-5.0, 5.0).unwrap(); n],
        move |x: &[f64]| {
            Ok(r.iter()
                .enumerate()
                .map(|(i, row)| {
                    let v: f64 = row.iter().zip(x).map(|(a, b)| a * b).sum();
                    10f64.powf(6.0 * i as f64 / (n as f64 - 1.0)) * v * v
                })
                .sum())
        },
    )
}

/// Evaluations to reach 1e-8 on the 10-D rotated ellipsoid (condition 1e6) from x0 = 1
/// with σ0 = 2 (sigma0 = 0.2 of the range [−5, 5]), the median of 5 seeds, against
/// pycma's median of 4105 over seeds 1..10 (part 4 of `reference.py`:
/// `CMAEvolutionStrategy(10 * [1.0], 2.0, {'bounds': [-5, 5], 'ftarget': 1e-8})`,
/// 3810–4630 evaluations). Within a factor 1.5 either way. The tutorial's c_σ, smaller
/// than pycma's, gives a longer tail (3571–6901 over seeds 1..10 here, median 4276;
/// pycma with the tutorial's c_σ: median 4295 over seeds 1..20, 3690–7520): a median of
/// 5 seeds can reach 1.3× pycma's, hence the factor 1.5. Gross errors fail here (no negative
/// weights: 1.6×); the exact formulas are pinned by the two tests above (a halved c_μ
/// costs only about 20 % on this function).
#[test]
fn rotated_ellipsoid_costs_what_pycma_needs() {
    let p = rotated_ellipsoid(10);
    let mut evals: Vec<u64> = (1..=5)
        .map(|seed| {
            let mut opt = cma(serde_json::json!({"restarts": "none"}));
            opt.set_initial_points(vec![vec![1.0; 10]]);
            let budget = Budget {
                max_evaluations: Some(50_000),
                target_cost: Some(1e-8),
                ..Default::default()
            };
            let r = Executor::new(&p, budget.check().unwrap(), seed)
                .run(&mut opt)
                .unwrap();
            assert_eq!(r.termination, Termination::TargetReached, "seed {seed}");
            r.evaluations
        })
        .collect();
    evals.sort_unstable();
    let median = evals[2] as f64;
    let pycma = 4105.0;
    assert!(
        median <= 1.5 * pycma && median >= pycma / 1.5,
        "median {median} vs pycma {pycma}: {evals:?}"
    );
}

/// Runs `opt` step by step on `p` (at most `max_evaluations`), calling `each` after every
/// completed generation; returns whether it converged.
fn drive(
    opt: &mut CmaEs,
    p: &FnProblem,
    max_evaluations: u64,
    seed: u64,
    mut each: impl FnMut(&CmaEs),
) -> bool {
    let mut eval = Evaluator::new(p, Some(max_evaluations), false);
    let mut rng = rng_from_seed(seed);
    let horizon = Budget {
        max_evaluations: Some(max_evaluations),
        ..Default::default()
    }
    .check()
    .unwrap()
    .horizon();
    let mut ctx = Context {
        eval: &mut eval,
        rng: &mut rng,
        horizon,
    };
    opt.init(&mut ctx).unwrap();
    loop {
        match opt.step(&mut ctx) {
            Ok(StepStatus::Continue) => each(opt),
            Ok(StepStatus::Converged) => {
                each(opt);
                return true;
            }
            Err(Stop::Budget) => return false,
            Err(e) => panic!("{e}"),
        }
    }
}

/// Rastrigin `10n + Σ (x_i² − 10 cos 2πx_i)` on [−5.12, 5.12]ⁿ: many local optima.
fn rastrigin(n: usize) -> FnProblem {
    FnProblem::new(
        "rastrigin",
        vec![Bounds::new(-5.12, 5.12).unwrap(); n],
        |x: &[f64]| {
            Ok(10.0 * x.len() as f64
                + x.iter()
                    .map(|v| v * v - 10.0 * (2.0 * std::f64::consts::PI * v).cos())
                    .sum::<f64>())
        },
    )
}

/// IPOP on the 5-D Rastrigin function: runs end in local optima and restart with twice
/// the population each time (λ_0 = 4 + ⌊3 ln 5⌋ = 8), from new start points.
#[test]
fn ipop_restarts_on_rastrigin_double_the_population() {
    let p = rastrigin(5);
    let mut opt = cma(serde_json::json!({}));
    let mut seen = vec![(0, 8)];
    let mut means = Vec::new();
    drive(&mut opt, &p, 30_000, 1, |o| {
        if o.restarts() != seen.last().unwrap().0 {
            seen.push((o.restarts(), o.population()));
            means.push(o.state.run.dist.mean.clone());
            assert!(o.last_stop().is_some());
            assert_eq!(o.sigma_and_generation(), (0.2, 0));
        }
    });
    assert!(seen.len() >= 3, "{seen:?}");
    for (k, lambda) in &seen {
        assert_eq!(*lambda, 8 << k, "{seen:?}");
    }
    assert_ne!(means[0], means[1]);
}

/// BIPOP on the 5-D Rastrigin function: the first restart is a large run (2λ_0); a small
/// run (λ_0 ≤ λ ≤ the last large λ, σ0 ≤ sigma0, fewer generations) follows only while
/// the small runs have spent fewer evaluations than the large ones; large runs double.
#[test]
fn bipop_alternates_small_and_large_runs_by_budget() {
    let p = rastrigin(5);
    let mut opt = cma(serde_json::json!({"restarts": "bipop"}));
    let mut runs = Vec::new();
    let mut restarts = 0;
    drive(&mut opt, &p, 60_000, 2, |o| {
        let s = &o.state;
        if s.restarts != restarts {
            // The budgets now include the run that just ended.
            restarts = s.restarts;
            runs.push((s.clone(), s.budget_small < s.budget_large));
        }
    });
    assert!(runs.len() >= 4, "{} runs", runs.len());
    assert!(!runs[0].0.run.small && runs[0].0.run.lambda == 16);
    assert!(runs.iter().any(|r| r.0.run.small));
    assert!(runs.iter().filter(|r| !r.0.run.small).count() >= 2);
    for (s, small_budget_lower) in runs {
        let run = &s.run;
        assert_eq!(run.small, small_budget_lower);
        if run.small {
            assert!(
                (8..=8 << s.large_runs).contains(&run.lambda),
                "{}",
                run.lambda
            );
            assert!((0.002..=0.2).contains(&run.sigma0));
            assert!(run.max_generations <= 0.5 * s.budget_large as f64 / run.lambda as f64);
        } else {
            assert_eq!(run.lambda, 8 << s.large_runs);
            assert_eq!(run.sigma0, 0.2);
        }
    }
}

/// With `restarts = "none"` on a 5-D sphere the run stops by itself (TolFun or
/// TolHistFun) once the values of a generation span less than 1e-12, i.e. at about
/// 1e-12, long before the budget.
#[test]
fn restarts_none_converges_on_the_sphere() {
    let p = FnProblem::new(
        "sphere",
        vec![Bounds::new(-5.0, 5.0).unwrap(); 5],
        |x: &[f64]| Ok(x.iter().map(|v| (v - 1.0).powi(2)).sum()),
    );
    let mut opt = cma(serde_json::json!({"restarts": "none"}));
    let budget = Budget {
        max_evaluations: Some(100_000),
        ..Default::default()
    };
    let r = Executor::new(&p, budget.check().unwrap(), 3)
        .run(&mut opt)
        .unwrap();
    assert_eq!(r.termination, Termination::Converged);
    assert!(r.best_cost < 1e-11 && r.evaluations < 10_000, "{r:?}");
    assert!(matches!(
        opt.last_stop(),
        Some(Criterion::TolFun | Criterion::TolHistFun)
    ));
    assert_eq!(opt.restarts(), 0);
}

/// A fixed variable is never moved and does not disturb the search; with every variable
/// fixed the single point is evaluated once and the run converges.
#[test]
fn zero_width_variables_are_fixed() {
    let bounds = vec![
        Bounds::new(-1.0, 1.0).unwrap(),
        Bounds::new(2.0, 2.0).unwrap(),
        Bounds::new(-1.0, 1.0).unwrap(),
    ];
    let p = FnProblem::new("fixed", bounds, |x: &[f64]| {
        assert_eq!(x[1], 2.0);
        Ok(x[0] * x[0] + x[2] * x[2])
    });
    let mut opt = cma(serde_json::json!({"restarts": "none"}));
    assert!(drive(&mut opt, &p, 20_000, 4, |_| {}));
    assert_eq!(opt.state.run.dist.dim(), 2);
    let p = FnProblem::new(
        "point",
        vec![Bounds::new(3.0, 3.0).unwrap(); 2],
        |x: &[f64]| Ok(x[0] + x[1]),
    );
    let r = Executor::new(
        &p,
        Budget {
            max_evaluations: Some(100),
            ..Default::default()
        }
        .check()
        .unwrap(),
        0,
    )
    .run(&mut cma(serde_json::json!({})))
    .unwrap();
    assert_eq!(
        (r.termination, r.evaluations, r.best_cost),
        (Termination::Converged, 1, 6.0)
    );
}

/// `max_restarts` bounds the restarts; then the optimiser reports convergence.
#[test]
fn max_restarts_ends_the_run() {
    let p = rastrigin(3);
    let mut opt = cma(serde_json::json!({"max_restarts": 2, "restarts": "ipop"}));
    assert!(drive(&mut opt, &p, 1_000_000, 5, |_| {}));
    assert_eq!(opt.restarts(), 2);
    assert_eq!(opt.population(), 4 * default_population(3));
}

/// Criteria that need a run made to meet them: a staircase whose best and k-th best
/// values are often equal (EqualFunValues) and a sphere scaled by 1e30 whose values
/// never get flat before the distribution is tiny (TolX).
#[test]
fn stopping_criteria_fire_on_runs_made_to_meet_them() {
    let stairs = FnProblem::new(
        "stairs",
        vec![Bounds::new(0.0, 1.0).unwrap(); 2],
        |x: &[f64]| Ok((x[0] * 4.0).floor() + (x[1] * 4.0).floor() + x[0].max(x[1]).floor()),
    );
    let mut opt = cma(serde_json::json!({"restarts": "none"}));
    assert!(drive(&mut opt, &stairs, 100_000, 6, |_| {}));
    assert_eq!(opt.last_stop(), Some(Criterion::EqualFunValues));
    let steep = FnProblem::new(
        "steep",
        vec![Bounds::new(-1.0, 1.0).unwrap(); 3],
        |x: &[f64]| Ok(1e30 * x.iter().map(|v| (v - 0.1).powi(2)).sum::<f64>()),
    );
    let mut opt = cma(serde_json::json!({"restarts": "none"}));
    assert!(drive(&mut opt, &steep, 100_000, 7, |_| {}));
    assert_eq!(opt.last_stop(), Some(Criterion::TolX));
}

/// The criteria on the distribution, each on a state made to meet it and no earlier one.
#[test]
fn stopping_criteria_on_the_distribution() {
    let sp = Strategy::new(2, 6);
    let sorted = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
    let mut hist = History::default();
    hist.record(&sp, &sorted);
    let info = RunInfo {
        sorted: &sorted,
        sigma0: 0.2,
        sigma0_config: 0.2,
        max_generations: 1000.0,
        positive_definite: true,
        changing: false,
    };
    let base = Distribution {
        generation: 5,
        ..Distribution::new(vec![0.5, 0.5], 0.2)
    };
    assert_eq!(check(&sp, &base, &hist, &info), None);
    let with = |f: &dyn Fn(&mut Distribution)| {
        let mut d = base.clone();
        f(&mut d);
        check(&sp, &d, &hist, &info)
    };
    assert_eq!(with(&|d| d.generation = 1000), Some(Criterion::MaxIter));
    assert_eq!(with(&|d| d.sigma = 201.0), Some(Criterion::TolXUp));
    assert_eq!(
        with(&|d| {
            d.sigma = 1e-3;
            d.d = vec![1e-30, 1e-30];
        }),
        Some(Criterion::TolUpSigma)
    );
    assert_eq!(
        with(&|d| d.d = vec![1.0, 1e8]),
        Some(Criterion::ConditionCov)
    );
    assert_eq!(with(&|d| d.sigma = f64::NAN), Some(Criterion::ConditionCov));
    assert_eq!(
        with(&|d| {
            d.mean = vec![1e20, 0.5];
            d.generation = 6; // axis 6 mod 2 = 0, the first coordinate
        }),
        Some(Criterion::NoEffectAxis)
    );
    assert_eq!(
        with(&|d| {
            d.mean = vec![1e20, 0.5];
            d.generation = 5; // axis 1: moves the second coordinate
        }),
        Some(Criterion::NoEffectCoord)
    );
    let info = RunInfo {
        positive_definite: false,
        changing: false,
        ..info
    };
    assert_eq!(
        check(&sp, &base, &hist, &info),
        Some(Criterion::ConditionCov)
    );
}

/// Stagnation: the medians of the newest 30 % of the best and median values are no better
/// than those of the oldest 30 % of the last `max(0.2 g, 120 + 30n/λ)` generations.
#[test]
fn stagnation_compares_old_and_new_medians() {
    let sp = Strategy::new(2, 6);
    let dist = Distribution {
        generation: 200,
        ..Distribution::new(vec![0.5, 0.5], 0.2)
    };
    let run = |values: &dyn Fn(usize) -> f64| {
        let mut hist = History::default();
        let mut last = vec![];
        for k in 0..200 {
            last = (0..6).map(|i| values(k) + i as f64).collect();
            hist.record(&sp, &last);
        }
        let info = RunInfo {
            sorted: &last,
            sigma0: 0.2,
            sigma0_config: 0.2,
            max_generations: 1e9,
            positive_definite: true,
            changing: false,
        };
        check(&sp, &dist, &hist, &info)
    };
    // Improving steadily: no stop.
    assert_eq!(run(&|k| 1000.0 - k as f64), None);
    // Oscillating without progress.
    assert_eq!(run(&|k| (k % 7) as f64), Some(Criterion::Stagnation));
}

/// The decomposition is lazy in high dimension: with n = 100 and λ = 17 it is renewed
/// every second generation (gap 1/(10 n (c_1 + c_μ)) ≈ 1.14); with n = 10 every generation.
#[test]
fn eigendecomposition_is_lazy_in_high_dimension() {
    let sp = Strategy::new(100, default_population(100));
    assert!(sp.decomposition_gap() > 1.0 && sp.decomposition_gap() < 2.0);
    assert!(Strategy::new(10, 10).decomposition_gap() < 1.0);
    let mut d = Distribution::new(vec![0.5; 100], 0.2);
    let mut rng = rng_from_seed(1);
    for expected in [0, 2, 2, 4] {
        let z = (0..sp.lambda)
            .map(|_| (0..100).map(|_| StandardNormal.sample(&mut rng)).collect())
            .collect();
        let sample = d.sample(z);
        let order: Vec<usize> = (0..sp.lambda).collect();
        d.update(&sp, &sample, &order);
        assert!(d.decompose_if_due(&sp));
        assert_eq!(d.decomposed_at, expected);
    }
}

/// Bad parameters are refused, naming the field.
#[test]
fn bad_input_names_the_field() {
    let entry = crate::solver::find("cma").unwrap();
    assert_eq!(entry.name, "cma-es");
    let err = |v: serde_json::Value| entry.build(&v).err().unwrap().to_string();
    assert_eq!(
        err(serde_json::json!({"sigma0": 0.0})),
        "sigma0: must be a finite number in (0, 1], got 0"
    );
    assert_eq!(
        err(serde_json::json!({"sigma0": 1.5})),
        "sigma0: must be a finite number in (0, 1], got 1.5"
    );
    assert_eq!(
        err(serde_json::json!({"population": 1})),
        "population: must be at least 2, got 1"
    );
    assert_eq!(
        err(serde_json::json!({"ipop_factor": 0.5})),
        "ipop_factor: must be a finite number in [1, 10], got 0.5"
    );
    let e = err(serde_json::json!({"restarts": "sometimes"}));
    assert!(
        e.starts_with(
            "restarts: unknown variant `sometimes`, expected one of `none`, `ipop`, `bipop`"
        ),
        "{e}"
    );
    assert!(err(serde_json::json!({"max_restarts": -1})).starts_with("max_restarts: "));
    assert!(err(serde_json::json!({"sigma": 0.3})).starts_with("sigma: unknown field"));
    assert!(entry
        .build(&serde_json::json!({"population": 2, "sigma0": 1.0}))
        .is_ok());
}
