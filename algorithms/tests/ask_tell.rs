//! Ask–tell is the executor inverted, not a second implementation: for every optimiser
//! of the catalogue, a loop that answers each ask with the problem's costs must end with
//! the executor's [`RunResult`] bit for bit, and a state saved at any ask and restored
//! must continue to that same result. A difference in one bit of one point fails.

use tmdopt_algorithms::core::multi::MultiValue;
use tmdopt_algorithms::{
    solver, AskTell, Bounds, Budget, EvalError, Executor, MultiObjective, Objective, Problem,
    RunResult, SingleObjective, Space, Told,
};

/// A shifted quadratic with a ripple (as the solver tests use): not trivial.
fn ripple(x: &[f64]) -> f64 {
    x.iter()
        .enumerate()
        .map(|(i, v)| {
            let z = v - 0.3 * i as f64;
            z * z + 0.5 * (1.0 - (3.0 * z).cos())
        })
        .sum()
}

/// ZDT1 on 3 variables with one constraint (x0 ≤ 0.9): two objectives.
fn zdt(x: &[f64]) -> MultiValue {
    let g = 1.0 + 9.0 * (x[1] + x[2]) / 2.0;
    let f2 = g * (1.0 - (x[0] / g).sqrt());
    MultiValue {
        objectives: vec![x[0], f2],
        constraints: vec![x[0] - 0.9],
    }
}

struct Test {
    bounds: Vec<Bounds>,
    multi: bool,
}

impl Problem for Test {
    fn name(&self) -> String {
        "test".into()
    }
    fn bounds(&self) -> &[Bounds] {
        &self.bounds
    }
    fn objective(&self) -> Objective<'_> {
        if self.multi {
            Objective::Multi(self)
        } else {
            Objective::Single(self)
        }
    }
}

impl SingleObjective for Test {
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        Ok(ripple(x))
    }
}

impl MultiObjective for Test {
    fn objectives(&self) -> usize {
        2
    }
    fn constraints(&self) -> usize {
        1
    }
    fn evaluate_multi(&self, x: &[f64]) -> Result<MultiValue, EvalError> {
        Ok(zdt(x))
    }
}

fn problem(multi: bool) -> Test {
    let (lo, hi) = if multi { (0.0, 1.0) } else { (-5.0, 5.0) };
    Test {
        bounds: vec![Bounds::new(lo, hi).unwrap(); if multi { 3 } else { 4 }],
        multi,
    }
}

fn budget() -> Budget {
    Budget {
        max_evaluations: Some(700),
        max_iterations: Some(60),
        ..Default::default()
    }
}

fn values(xs: &[Vec<f64>], multi: bool) -> Told {
    if multi {
        Told::Values(xs.iter().map(|x| zdt(x)).collect())
    } else {
        Told::Costs(xs.iter().map(|x| ripple(x)).collect())
    }
}

/// Drives `opt` to the end; with `restore_at = Some(k)`, its state is encoded after the
/// k-th tell and the loop goes on with the restored copy.
fn drive(mut opt: AskTell, multi: bool, restore_at: Option<usize>) -> (RunResult, usize) {
    let mut tells = 0;
    while let Some(xs) = opt.ask().map(<[_]>::to_vec) {
        opt.tell(&xs, values(&xs, multi)).unwrap();
        tells += 1;
        if restore_at == Some(tells) {
            let bytes = opt.state().unwrap();
            // The restored copy asks what the original asks next.
            let again = AskTell::from_state(&bytes).unwrap();
            assert_eq!(
                again.ask().map(<[_]>::to_vec),
                opt.ask().map(<[_]>::to_vec),
                "{}",
                opt.optimizer()
            );
            opt = again;
        }
    }
    (opt.result().unwrap().clone(), tells)
}

fn same(a: &RunResult, b: &RunResult, what: &str) {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.best_x), bits(&b.best_x), "{what}: best_x");
    assert_eq!(a.best_cost.to_bits(), b.best_cost.to_bits(), "{what}");
    assert_eq!(
        (a.evaluations, a.iterations, a.termination),
        (b.evaluations, b.iterations, b.termination),
        "{what}"
    );
    assert_eq!(a.trace, b.trace, "{what}: trace");
    assert_eq!(a.front, b.front, "{what}: front");
    assert_eq!(a.hypervolume, b.hypervolume, "{what}: hypervolume");
}

#[test]
fn ask_tell_equals_the_executor_for_every_optimizer_and_survives_a_restore() {
    for entry in solver::CATALOGUE {
        let params = serde_json::json!({});
        let multi = entry.build(&params).unwrap().multi_objective();
        let p = problem(multi);
        let reference = multi.then(|| vec![1.1, 10.0]);
        let mut o = entry.build(&params).unwrap();
        let direct = Executor::new(&p, budget().check().unwrap(), 7)
            .reference_point(reference.clone())
            .run(o.as_mut())
            .unwrap();
        let space = Space {
            bounds: p.bounds.clone(),
            objectives: if multi { 2 } else { 1 },
            constraints: usize::from(multi),
            types: Vec::new(),
        };
        let start = || {
            AskTell::new(
                entry.name,
                &params,
                space.clone(),
                budget(),
                7,
                reference.clone(),
            )
        };
        let (asked, tells) = drive(start().unwrap(), multi, None);
        same(&direct, &asked, entry.name);
        assert!(tells >= 3, "{}: {tells} asks", entry.name);
        // Restored after the first tell (init's population, no checkpoint yet), in the
        // middle, and before the last.
        for k in [1, 2, tells / 3, tells / 2, tells - 1] {
            let (restored, _) = drive(start().unwrap(), multi, Some(k));
            same(
                &direct,
                &restored,
                &format!("{} restored at {k}", entry.name),
            );
        }
    }
}

#[test]
fn ask_tell_refuses_what_it_cannot_use() {
    let space = Space {
        bounds: vec![Bounds::new(-1.0, 1.0).unwrap(); 2],
        objectives: 1,
        constraints: 0,
        types: Vec::new(),
    };
    let b = Budget {
        max_evaluations: Some(50),
        ..Default::default()
    };
    let e = AskTell::new(
        "nope",
        &serde_json::json!({}),
        space.clone(),
        b.clone(),
        0,
        None,
    )
    .err()
    .unwrap();
    assert!(e.to_string().contains("unknown optimiser \"nope\""), "{e}");
    let e = AskTell::new(
        "lshade",
        &serde_json::json!({"population_factor": -1}),
        space.clone(),
        b.clone(),
        0,
        None,
    )
    .err()
    .unwrap();
    assert!(e.to_string().contains("population_factor"), "{e}");
    let mut opt = AskTell::new("de", &serde_json::json!({}), space, b, 0, None).unwrap();
    let xs = opt.ask().unwrap().to_vec();
    let mut moved = xs.clone();
    moved[1][0] += 1e-9;
    let costs = Told::Costs(vec![0.0; xs.len()]);
    let e = opt.tell(&moved, costs.clone()).unwrap_err();
    assert!(
        e.to_string().contains("point 1 is not the point asked"),
        "{e}"
    );
    let e = opt
        .tell(&xs[1..], Told::Costs(vec![0.0; xs.len() - 1]))
        .unwrap_err();
    assert!(e.to_string().contains("points told"), "{e}");
    let e = opt.tell(&xs, Told::Costs(vec![0.0; 2])).unwrap_err();
    assert!(e.to_string().contains("2 values for"), "{e}");
    // Refused tells change nothing: the same points are still asked.
    assert_eq!(opt.ask().unwrap(), xs.as_slice());
    opt.tell(&xs, costs).unwrap();
    assert!(opt.ask().is_some());
    let e = AskTell::from_state(b"not a state").err().unwrap();
    assert!(e.to_string().contains("not a tmdopt ask-tell state"), "{e}");
}

/// A dropped ask–tell ends its worker thread (the test would hang otherwise).
#[test]
fn dropping_mid_run_ends_the_worker() {
    let space = Space {
        bounds: vec![Bounds::new(-1.0, 1.0).unwrap(); 3],
        objectives: 1,
        constraints: 0,
        types: Vec::new(),
    };
    for name in ["cma-es", "nelder-mead", "nsga2"] {
        let opt = AskTell::new(
            name,
            &serde_json::json!({}),
            space.clone(),
            Budget::default(),
            3,
            None,
        );
        let opt = opt.unwrap();
        assert!(opt.ask().is_some() && opt.stop().is_none());
        drop(opt);
    }
}

/// The points asked hold valid values of the discrete variables (the evaluator rounds
/// them before the caller sees them, as in a run), and an optimiser of continuous
/// variables is refused on them.
#[test]
fn ask_tell_asks_valid_integers() {
    use tmdopt_algorithms::VariableType;
    let space = Space {
        bounds: vec![Bounds::new(0.0, 5.0).unwrap(); 2],
        objectives: 1,
        constraints: 0,
        types: vec![VariableType::Integer, VariableType::Continuous],
    };
    let b = Budget {
        max_evaluations: Some(60),
        ..Default::default()
    };
    let mut opt = AskTell::new(
        "cma-es",
        &serde_json::json!({}),
        space.clone(),
        b.clone(),
        0,
        None,
    )
    .unwrap();
    let mut fractional = 0;
    while let Some(xs) = opt.ask() {
        let xs = xs.to_vec();
        assert!(xs.iter().all(|x| x[0].fract() == 0.0), "{xs:?}");
        fractional += xs.iter().filter(|x| x[1].fract() != 0.0).count();
        let costs = xs.iter().map(|x| (x[0] - 2.0).powi(2) + x[1]).collect();
        opt.tell(&xs, Told::Costs(costs)).unwrap();
    }
    assert!(fractional > 0, "the continuous variable is not rounded");
    let e = AskTell::new("nelder-mead", &serde_json::json!({}), space, b, 0, None)
        .err()
        .unwrap();
    assert!(e.to_string().contains("x[0] is integer"), "{e}");
}
