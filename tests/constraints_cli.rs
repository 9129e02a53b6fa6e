//! Constraints end to end (issue 35): `tmdopt run` of a stroke-limited bridge reports the
//! best feasible design with its constraint values; an optimiser without constraint
//! handling is refused; `evaluate --json` gives every point's constraint values of a
//! COCO bbob-constrained problem; a bench counts feasible runs and ranks them first.

mod common;

use common::{assert_input_error, json, tmdopt, write};

#[test]
fn a_stroke_limited_run_ends_feasible_at_the_limit() {
    let v = json(&[
        "run",
        "--config",
        "configs/bridge-stroke-limit.toml",
        "--json",
        "-q",
    ]);
    assert_eq!(v["feasible"], true);
    assert_eq!(v["constraint_names"], serde_json::json!(["max_stroke_mm"]));
    let g = v["best_constraints"][0].as_f64().unwrap();
    // Active: the stroke ends at the limit (0.8 mm) to 1e-4 (measured 0.8000 mm).
    assert!((-1e-4..=0.0).contains(&g), "{g}");
    assert!((v["max_stroke_mm"].as_f64().unwrap() - 0.8).abs() < 1e-4);
    assert_eq!(v["max_violation"], 0.0);
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("configs/bridge-stroke-limit.toml")
        .unwrap()
        .replace("name = \"cma-es\"", "name = \"nelder-mead\"");
    let cfg = write(dir.path(), "nm.toml", &text);
    assert_input_error(
        &["run", "--config", &cfg],
        &[
            "nelder-mead does not handle constraints",
            "bridge-tmd has 1",
        ],
    );
    let bad = text.replace("max_stroke_mm = 0.8", "max_stroke_mm = -2.0");
    let cfg = write(dir.path(), "bad.toml", &bad);
    assert_input_error(
        &["run", "--config", &cfg],
        &["constraints.max_stroke_mm", "-2"],
    );
}

/// COCO's bbob-constrained f1 in 2-D, instance 1: the costs of `evaluate` are the
/// problem's whether feasible or not, with one list of constraint values per point
/// (f1 has 1 active constraint and no inactive one: 1 + floor(1/2) = 1).
#[test]
fn evaluate_gives_the_constraint_values() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(
        dir.path(),
        "c.toml",
        "[problem]\nname = \"bbob-constrained-f1\"\ndim = 2\ninstance = 1\n",
    );
    let pts = write(dir.path(), "p.csv", "0.0,0.0\n4.0,-4.0\n");
    let v = json(&["evaluate", "--config", &cfg, "--points", &pts, "--json"]);
    assert_eq!(v["constraint_names"], serde_json::json!(["g[0]"]));
    let g = v["constraints"].as_array().unwrap();
    assert_eq!(g.len(), 2);
    assert_eq!(g[0].as_array().unwrap().len(), 1);
    let feasible = v["feasible"].as_array().unwrap();
    for (gi, f) in g.iter().zip(feasible) {
        assert_eq!(f.as_bool().unwrap(), gi[0].as_f64().unwrap() <= 0.0);
    }
    assert!(v["costs"][0].as_f64().is_some() && v["costs"][1].as_f64().is_some());
    // The plain output: one cost per line.
    let o = tmdopt(&["evaluate", "--config", &cfg, "--points", &pts]);
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 2);
}

/// A bench on a constrained problem: `feasible_rate` per optimiser in summary.csv (the
/// last column, empty for unconstrained rows) and summary.md.
#[test]
fn a_bench_counts_feasible_runs() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(
        dir.path(),
        "bench.toml",
        "runs = 3\nmaster_seed = 1\nreference = \"de\"\n[budget]\nmax_evaluations = 400\n\
         [[problem]]\nname = \"bbob-constrained-f1\"\ndim = 2\n\
         [[problem]]\nname = \"f1\"\ndim = 2\n\
         [[optimizer]]\nname = \"de\"\n[[optimizer]]\nname = \"random\"\n",
    );
    let out = dir.path().join("out");
    let o = tmdopt(&[
        "bench",
        "--config",
        &cfg,
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().ends_with(",feasible_rate"));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 4);
    for r in &rows {
        if r.starts_with("bbob-constrained-f1") {
            assert!(r.ends_with(",1.0"), "{r}");
        } else {
            assert!(r.ends_with(','), "{r}");
        }
    }
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(md.contains("| feasible |"), "{md}");
}
