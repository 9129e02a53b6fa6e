//! L-SHADE: the population schedule, the memory update, the archive, convergence, the
//! budget it needs, its defaults and bad input.

use crate::solver::de::tests::{run, shifted_ellipsoid, shifted_sphere};
use crate::solver::lshade::{planned_population, Lshade, LshadeConfig, Memory, INITIAL_MEMORY};
use crate::solver::{self, OptimizerConfig};
use crate::{
    rng_from_seed, Budget, Context, Evaluator, Executor, FnProblem, Horizon, Optimizer, Problem,
    Stop, Termination,
};

/// Runs `o` on `p` with `max` evaluations step by step, calling `each` after every
/// completed iteration with the evaluations spent.
fn drive(o: &mut Lshade, p: &FnProblem, max: u64, seed: u64, mut each: impl FnMut(&Lshade, u64)) {
    let horizon = Horizon {
        max_evaluations: Some(max),
        max_iterations: None,
    };
    o.prepare(p.bounds(), horizon).unwrap();
    let mut ev = Evaluator::new(p, Some(max), false);
    let mut rng = rng_from_seed(seed);
    let mut ctx = Context {
        eval: &mut ev,
        rng: &mut rng,
        horizon,
    };
    o.init(&mut ctx).unwrap();
    loop {
        match o.step(&mut ctx) {
            Ok(_) => each(o, ctx.eval.evaluations()),
            Err(Stop::Budget) => break,
            Err(e) => panic!("{e}"),
        }
    }
}

fn lshade() -> Lshade {
    Lshade::new(LshadeConfig::default().check().unwrap())
}

/// `N = round((N_min − N_init)/MAX_NFE · NFE + N_init)`, worked by hand.
///
/// `N_init = 180` (18·10), `N_min = 4`, `MAX_NFE = 100 000`, slope −176/100 000 =
/// −0.00176 per evaluation: NFE 180 → 179.68 → 180; 50 000 → 92; 75 000 → 48;
/// 99 999 → 4.00176 → 4; 100 000 → 4.
/// `N_init = 18`, `N_min = 4`, `MAX_NFE = 28`, slope −0.5 (exact in binary): NFE 1 →
/// 17.5 → 18 and NFE 27 → 4.5 → 5 (halves round away from zero, as C's `round`);
/// NFE 3 → 16.5 → 17; NFE 14 → 11.
#[test]
fn population_schedule_follows_the_formula() {
    for (nfe, n) in [
        (180, 180),
        (50_000, 92),
        (75_000, 48),
        (99_999, 4),
        (100_000, 4),
    ] {
        assert_eq!(planned_population(180, 4, 100_000, nfe), n, "NFE {nfe}");
    }
    for (nfe, n) in [(0, 18), (1, 18), (3, 17), (14, 11), (27, 5), (28, 4)] {
        assert_eq!(planned_population(18, 4, 28, nfe), n, "NFE {nfe}");
    }
}

/// In a run, the population after every generation is the planned size at the
/// evaluations spent (10-D sphere, 20 000 evaluations: 180 down to 4 or close to it).
#[test]
fn the_run_follows_the_schedule() {
    let p = shifted_sphere(10);
    let mut o = lshade();
    let mut sizes = Vec::new();
    let mut first = true;
    drive(&mut o, &p, 20_000, 3, |o, nfe| {
        let expected = if first {
            180
        } else {
            planned_population(180, 4, 20_000, nfe)
        };
        first = false;
        assert_eq!(o.population_size(), expected, "NFE {nfe}");
        sizes.push(o.population_size());
    });
    assert_eq!(sizes[0], 180);
    assert_eq!(sizes[1], 177); // 360 evaluations: 180 − 176·360/20 000 = 176.83
    assert!(*sizes.last().unwrap() <= 6, "{sizes:?}");
}

/// The memory update worked by hand: `S_F = [0.5, 1]`, `S_CR = [0.2, 0.6]`,
/// `Δf = [1, 3]`, so `w = [1/4, 3/4]`:
/// `M_F = (¼·0.25 + ¾·1)/(¼·0.5 + ¾·1) = 0.8125/0.875 = 13/14` and
/// `M_CR = (¼·0.04 + ¾·0.36)/(¼·0.2 + ¾·0.6) = 0.28/0.5 = 0.56`
/// (weighted arithmetic means would give 0.875 and 0.5). The slot index cycles; no
/// success leaves everything as it is; all-zero `CR` successes make the slot ⊥, and a ⊥
/// slot stays ⊥; an infinite `Δf` takes all the weight.
#[test]
fn memory_update_is_the_weighted_lehmer_mean() {
    let mut m = Memory::new(2);
    assert_eq!(m.f, vec![INITIAL_MEMORY; 2]);
    m.update(&[0.5, 1.0], &[0.2, 0.6], &[1.0, 3.0]);
    // Sums of four products: a few ulps.
    approx::assert_abs_diff_eq!(m.f[0], 13.0 / 14.0, epsilon = 1e-15);
    approx::assert_abs_diff_eq!(m.cr[0].unwrap(), 0.56, epsilon = 1e-15);
    assert_eq!((m.f[1], m.cr[1], m.k), (0.5, Some(0.5), 1));
    let before = m.clone();
    m.update(&[], &[], &[]);
    assert_eq!(m, before);
    // (Values whose squares divide back exactly: v²/v = v.)
    m.update(&[0.5], &[0.0], &[2.0]);
    assert_eq!((m.f[1], m.cr[1], m.k), (0.5, None, 0));
    m.update(&[0.25], &[0.75], &[1.0]);
    m.update(&[0.25], &[0.75], &[1.0]);
    assert_eq!((m.cr[0], m.cr[1]), (Some(0.75), None), "⊥ is kept");
    // Δf = inf (parent cost +inf): the limit of w ∝ Δf.
    let mut m = Memory::new(1);
    m.update(&[0.2, 0.75], &[0.1, 0.25], &[1.0, f64::INFINITY]);
    assert_eq!((m.f[0], m.cr[0]), (0.75, Some(0.25)));
}

/// The archive never holds more than `round(2.6·N)` and does fill up (so the check is
/// not vacuous), while `N` and with it the capacity shrink.
#[test]
fn archive_never_exceeds_its_capacity() {
    let p = shifted_ellipsoid(10);
    let mut o = lshade();
    let (mut full, mut checks) = (0, 0);
    drive(&mut o, &p, 30_000, 5, |o, _| {
        assert_eq!(
            o.archive_capacity(),
            (2.6 * o.population_size() as f64).round() as usize
        );
        assert!(o.archive_len() <= o.archive_capacity());
        full += usize::from(o.archive_len() == o.archive_capacity());
        checks += 1;
    });
    assert!(full > 10 && checks > 100, "{full} of {checks}");
}

/// With its defaults and CEC 2014's budget (10 000·D = 100 000), L-SHADE reaches 1e-8
/// on the 10-D shifted sphere and ellipsoid (condition 1e6) on each of 3 seeds, within
/// 60 000 evaluations. Measured on seeds 0–4 (evaluations to 1e-8): sphere
/// 29 300–31 500, ellipsoid 38 100–39 800; 60 000 is 1.5 times the slowest. (The
/// schedule is planned over the 100 000 whatever the target, so it is the early,
/// large-population part of the run that is tested.)
#[test]
fn reaches_1e_8_on_10_d_sphere_and_ellipsoid() {
    for p in [shifted_sphere(10), shifted_ellipsoid(10)] {
        for seed in 0..3 {
            let r = run(
                "lshade",
                serde_json::json!({}),
                &p,
                100_000,
                Some(1e-8),
                seed,
            );
            assert!(
                r.termination == Termination::TargetReached && r.evaluations <= 60_000,
                "{} (seed {seed}): {} after {}",
                p.name(),
                r.best_cost,
                r.evaluations
            );
        }
    }
}

/// Without `max_evaluations` there is no schedule: the run is refused before anything
/// is evaluated, with a one-line error naming `budget`.
#[test]
fn a_budget_without_evaluations_is_refused() {
    let p = shifted_sphere(4);
    for budget in [
        Budget {
            max_iterations: Some(100),
            ..Default::default()
        },
        Budget {
            max_seconds: Some(1.0),
            ..Default::default()
        },
    ] {
        let mut o = solver::find("l-shade")
            .unwrap()
            .build(&serde_json::json!({}))
            .unwrap();
        let e = Executor::new(&p, budget.check().unwrap(), 0)
            .run(o.as_mut())
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "budget: lshade reduces its population linearly over the evaluation budget and needs budget.max_evaluations"
        );
        assert!(!e.contains('\n'));
    }
}

/// The defaults are the paper's: `N_init = round(18·D)`, `N_min = 4`, `H = 6`,
/// `p = 0.11`, `|A| = round(2.6·N)`, memories at 0.5.
#[test]
fn defaults_are_the_papers() {
    let c = LshadeConfig::default();
    assert_eq!(
        (
            c.population_factor,
            c.min_population,
            c.memory_size,
            c.p,
            c.archive_rate
        ),
        (18.0, 4, 6, 0.11, 2.6)
    );
    assert_eq!(
        solver::find("lshade").unwrap().defaults(),
        serde_json::json!({
            "population_factor": 18.0, "min_population": 4, "memory_size": 6, "p": 0.11,
            "archive_rate": 2.6, "constraint_handling": "feasibility", "epsilon_theta": 0.2,
            "epsilon_tc": 0.2, "epsilon_cp": 5.0
        })
    );
    let p = shifted_sphere(10);
    let mut o = lshade();
    let mut seen = false;
    drive(&mut o, &p, 1_000, 0, |o, nfe| {
        if nfe == 180 {
            // After the first iteration (the initial population): nothing reduced yet.
            assert_eq!(o.initial_population_size(), 180);
            assert_eq!(o.population_size(), 180);
            assert_eq!(o.archive_capacity(), 468);
            assert_eq!(o.memory(), &Memory::new(6));
            assert_eq!(o.memory().f, vec![0.5; 6]);
            seen = true;
        }
    });
    assert!(seen);
    // round(18·D) for other dimensions; the factor need not give an integer.
    for (dim, factor, n) in [(2, 18.0, 36), (3, 18.0, 54), (3, 2.5, 8)] {
        let p = shifted_sphere(dim);
        let mut o = Lshade::new(
            LshadeConfig {
                population_factor: factor,
                ..Default::default()
            }
            .check()
            .unwrap(),
        );
        o.prepare(
            p.bounds(),
            Horizon {
                max_evaluations: Some(10),
                max_iterations: None,
            },
        )
        .unwrap();
        assert_eq!(o.initial_population_size(), n);
    }
}

/// Bad input names the field.
#[test]
fn bad_input_names_the_field() {
    let entry = solver::find("lshade").unwrap();
    let err = |v: serde_json::Value| entry.build(&v).err().unwrap().to_string();
    assert_eq!(
        err(serde_json::json!({"min_population": 3})),
        "min_population: must be at least 4, got 3"
    );
    assert_eq!(
        err(serde_json::json!({"memory_size": 0})),
        "memory_size: must be at least 1, got 0"
    );
    assert_eq!(
        err(serde_json::json!({"p": 1.5})),
        "p: must be a finite number in (0, 1], got 1.5"
    );
    assert_eq!(
        err(serde_json::json!({"population_factor": 0})),
        "population_factor: must be a finite number in (0, 10000], got 0"
    );
    assert!(err(serde_json::json!({"archive_rate": -1})).starts_with("archive_rate: "));
    assert!(err(serde_json::json!({"population": 10})).starts_with("population: unknown field"));
    // A factor too small for the dimension is caught by prepare.
    let mut o = entry
        .build(&serde_json::json!({"population_factor": 0.1}))
        .unwrap();
    let e = o
        .prepare(
            shifted_sphere(10).bounds(),
            Horizon {
                max_evaluations: Some(100),
                max_iterations: None,
            },
        )
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "population_factor: round(population_factor · dim) = round(0.1 · 10) = 1 is below min_population (4)"
    );
}
