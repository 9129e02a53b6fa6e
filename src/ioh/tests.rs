//! Tests of the IOHprofiler log writer.

use super::*;
use tmdopt_algorithms::{Termination, TracePoint};

fn result() -> RunResult {
    RunResult {
        best_x: vec![0.5],
        best_cost: 3.0,
        front: Vec::new(),
        reference_point: None,
        hypervolume: None,
        front_trace: Vec::new(),
        best_constraints: Vec::new(),
        feasible: None,
        max_violation: None,
        evaluations: 10,
        iterations: 2,
        wall_s: 0.0,
        termination: Termination::MaxEvaluations,
        error: None,
        trace: vec![
            TracePoint {
                evaluations: 1,
                best_cost: 9.0,
            },
            TracePoint {
                evaluations: 4,
                best_cost: 3.0,
            },
        ],
        last_cost: 7.5,
    }
}

/// Rows at every improvement and at the last evaluation, shifted by the optimum.
#[test]
fn rows_are_improvements_then_the_last_evaluation() {
    let r = IohRun::from_result(&result(), &[], Some(1.0), 3).unwrap();
    assert_eq!(r.rows, vec![(1, 8.0), (4, 2.0), (10, 6.5)]);
    assert_eq!(r.entry.best.evals, 4);
    assert_eq!(r.entry.best.y, 2.0);
    assert_eq!(r.entry.instance, 3);
    let mut last_improves = result();
    last_improves.evaluations = 4;
    let r = IohRun::from_result(&last_improves, &[], None, 1).unwrap();
    assert_eq!(r.rows, vec![(1, 9.0), (4, 3.0)]);
}

/// The best point's integer and categorical values are JSON integers, as in `run --json`.
#[test]
fn discrete_values_of_the_best_point_are_integers() {
    use tmdopt_algorithms::VariableType::{Categorical, Continuous, Integer};
    let mut r = result();
    r.best_x = vec![3.0, 0.5, 2.0];
    let run = IohRun::from_result(&r, &[Integer, Continuous, Categorical], None, 1).unwrap();
    assert_eq!(
        serde_json::to_string(&run.entry.best.x).unwrap(),
        "[3,0.5,2]"
    );
    let run = IohRun::from_result(&r, &[], None, 1).unwrap();
    assert_eq!(
        serde_json::to_string(&run.entry.best.x).unwrap(),
        "[3.0,0.5,2.0]"
    );
}

/// The ids the catalogue entries carry are the ones logs have always had (they were
/// catalogue positions once): pinned here, so that renumbering an entry fails.
#[test]
fn function_ids_are_stable() {
    let f = IohFunction::of_problem;
    assert_eq!(
        (f("bridge-tmd").id, f("f1").id, f("f23").id),
        (1001, 1002, 1024)
    );
    assert_eq!((f("shifted-f1").id, f("shifted-f13").id), (1025, 1037));
    // Appended after the BBOB entries (1038 … 1061, which log under their BBOB ids).
    assert_eq!(f("building-tmd").id, 1062);
    // The tmdopt-rw suite: 1150 … 1162, in the suite `tmdopt` under their names.
    let (first, last) = (f("rw-road-s1"), f("rw-footbridge"));
    assert_eq!((first.id, last.id), (1150, 1162));
    assert_eq!(
        (first.suite.as_str(), first.name.as_str()),
        ("tmdopt", "rw-road-s1")
    );
    assert_eq!(f("bbob-rosenbrock"), f("bbob-f8"));
    let r = f("bbob-f8");
    assert_eq!(
        (r.suite.as_str(), r.id, r.name.as_str()),
        ("BBOB", 8, "Rosenbrock")
    );
    assert_eq!(f("bbob-f19").name, "GriewankRosenbrock");
    assert_eq!(
        IohFunction::of_bench_problem("bridge-tmd", "scenario 2", 1).id,
        1002
    );
    assert_eq!(
        IohFunction::of_bench_problem("bridge-tmd", "scenario 2", 1).name,
        "scenario-2"
    );
}

#[test]
fn numbers_are_exact() {
    assert_eq!(number(1e-10), "1e-10");
    assert_eq!(
        number(47.2964943082887).parse::<f64>().unwrap(),
        47.2964943082887
    );
    assert_eq!(number(f64::INFINITY), "Inf");
}
