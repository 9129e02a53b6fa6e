//! The suite's members: each builds under its name with its dimension, its best-known
//! design evaluates to its best-known value again (the check that a model change has not
//! moved the values without regenerating them), and a member takes no keys (its long-run
//! config is checked by tests/cli.rs: a library does no file I/O).

use approx::assert_relative_eq;
use tmdopt_algorithms::Objective;

use super::*;
use crate::build::{BuildContext, NoFiles};

fn ctx() -> BuildContext<'static> {
    BuildContext {
        seed: 0,
        files: &NoFiles,
    }
}

fn build(name: &str) -> Box<dyn tmdopt_algorithms::Problem> {
    crate::catalogue::find(name)
        .unwrap()
        .build(&serde_json::json!({}), &ctx())
        .unwrap()
}

/// Names, IOH ids (consecutive from 1150) and dimensions; the catalogue finds each.
#[test]
fn members_build_under_their_names() {
    let dims = [2, 4, 6, 26, 2, 2, 2, 4, 3, 2, 4, 10, 2];
    assert_eq!(SUITE.len(), dims.len());
    for (i, (m, dim)) in SUITE.iter().zip(dims).enumerate() {
        assert_eq!(m.ioh_id, 1150 + i as u32, "{}", m.name);
        let p = crate::catalogue::find(m.name)
            .unwrap()
            .build(&serde_json::json!({}), &ctx())
            .unwrap();
        assert_eq!(p.name(), m.name);
        assert_eq!(p.dim(), dim, "{}", m.name);
        // At least 100 evaluations per variable: a default budget any optimiser can use.
        assert!(
            m.budget >= 100 * dim as u64,
            "{}: budget {}",
            m.name,
            m.budget
        );
    }
    let p = build("rw-road-stroke");
    assert_eq!(p.constraints(), 1);
    let p = build("rw-rail-placement");
    assert_ne!(
        p.variable_types()[2],
        tmdopt_algorithms::VariableType::Continuous
    );
}

/// Every member's best-known design is inside its box, feasible, and costs its
/// best-known value. The models are deterministic (the robust member's sample has a
/// fixed seed) and independent of the thread count, so the value comes back to
/// rounding; 1e-9 relative leaves room for a compiler's reassociation and fails on any
/// change of a model (a 1e-6 change of a stiffness moves d_max by more).
#[test]
fn best_known_designs_reproduce_their_values() {
    for m in SUITE {
        let b = best_known(m.name).unwrap_or_else(|| panic!("{}: no best-known value", m.name));
        let p = build(m.name);
        assert_eq!(p.best_known(), Some(b.value));
        assert_eq!(b.x.len(), p.dim(), "{}", m.name);
        for (v, bd) in b.x.iter().zip(p.bounds()) {
            assert!(bd.lower <= *v && *v <= bd.upper, "{}: {v} outside", m.name);
        }
        let Objective::Single(s) = p.objective() else {
            panic!("{}: one cost", m.name)
        };
        let v = s.evaluate_constrained(&b.x).unwrap();
        assert!(
            v.constraints.iter().all(|g| *g <= 0.0),
            "{}: infeasible",
            m.name
        );
        assert_relative_eq!(v.objectives[0], b.value, max_relative = 1e-9);
        assert!(
            b.config == format!("configs/rw/{}.toml", &m.name[3..]),
            "{}: {}",
            m.name,
            b.config
        );
    }
}

/// A member is fixed: keys are refused, naming the key.
#[test]
fn members_take_no_keys() {
    let e = crate::catalogue::find("rw-road-s1")
        .unwrap()
        .build(&serde_json::json!({"scenario": 2}), &ctx())
        .err()
        .unwrap();
    assert!(e.to_string().starts_with("scenario: unknown field"), "{e}");
}
