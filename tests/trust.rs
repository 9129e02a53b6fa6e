//! End-to-end tests that a physically doubtful number never passes silently and that a
//! design found by an optimisation can be simulated without copying numbers by hand.
//!
//! Each case was reproduced by a user before the checks existed: class D roads reported
//! a DAF with tyres pulling the road, `dt = 0.02` reported DAF 1.22 against the
//! converged 2.26, and `best_x` had to be pasted into `--tmd` (in the report's kN/m).

mod common;

use common::tmdopt;

fn json_of(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// On class D every axle's bilateral contact force goes tensile: the JSON says so per
/// axle, `contact_lost` is set and stderr warns. On the paper's class C road the front
/// tyre gets light (a few kN of its static ≈ 17 kN) but stays on the road, silently.
#[test]
fn lost_tyre_contact_is_reported_and_warned() {
    let out = tmdopt(&["simulate", "--road-class", "d", "--json"]);
    let v = json_of(&out);
    let f = floats(&v["min_contact_force_n"]);
    assert_eq!(f.len(), 3, "one value per axle of the truck");
    assert!(f.iter().all(|x| *x < 0.0), "{f:?}");
    assert_eq!(v["contact_lost"], true);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("warning: a tyre lost contact"), "{stderr}");
    assert!(v["warnings"][0].as_str().unwrap().contains("lost contact"));

    let out = tmdopt(&["simulate", "--json"]);
    let v = json_of(&out);
    let f = floats(&v["min_contact_force_n"]);
    assert!(f.iter().all(|x| *x > 0.0), "{f:?}");
    assert_eq!(v["contact_lost"], false);
    assert!(v["warnings"].as_array().unwrap().is_empty());
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// With `contact = "unilateral"` the class D truck's tyres leave the road instead of
/// pulling it: `contact_lost` is still reported, every axle's smallest force is exactly 0,
/// and there is no warning (the result is physical); a design simulated from a run keeps
/// the run's contact model.
#[test]
fn unilateral_contact_loss_is_reported_without_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("sim.toml");
    std::fs::write(&cfg, "contact = \"unilateral\"\n[road]\nclass = \"D\"\n").unwrap();
    let out = tmdopt(&["simulate", "--config", cfg.to_str().unwrap(), "--json"]);
    let v = json_of(&out);
    assert_eq!(v["config"]["contact"], "unilateral");
    assert_eq!(floats(&v["min_contact_force_n"]), vec![0.0; 3]);
    assert_eq!(v["contact_lost"], true);
    assert!(
        v["warnings"].as_array().unwrap().is_empty(),
        "{}",
        v["warnings"]
    );
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The same from the flag.
    let flag = json_of(&tmdopt(&[
        "simulate",
        "--road-class",
        "d",
        "--contact",
        "Unilateral",
        "--json",
    ]));
    assert_eq!(flag["dynamic_max_mm"], v["dynamic_max_mm"]);
    let out = tmdopt(&["simulate", "--contact", "glued"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr)
        .contains("contact: expected bilateral or unilateral, got \"glued\""));

    let result = dir.path().join("result.json");
    std::fs::write(
        &result,
        r#"{"best_x": [1.7e7, 8e4], "config": {"problem": {"name": "bridge-tmd", "contact": "unilateral"}}}"#,
    )
    .unwrap();
    let sim = json_of(&tmdopt(&[
        "simulate",
        "--design",
        result.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(sim["config"]["contact"], "unilateral");
}

/// `--dt 0.02` resolves the 10.36 Hz first mode with 4.8 steps per period: an error naming
/// `dt`, exit 2, before anything is computed. 5 ms with a TMD tuned near 10.6 Hz (18.8
/// steps) is allowed with a warning; the default 2 ms is silent.
#[test]
fn a_coarse_time_step_is_refused_or_warned() {
    let out = tmdopt(&["simulate", "--dt", "0.02"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("dt: 0.02 s gives 4.8 steps per period of the bridge's first mode"),
        "{stderr}"
    );
    let out = tmdopt(&[
        "simulate",
        "--dt",
        "0.005",
        "--tmd",
        "18:4498.2:2.0e7:5.0e3",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("warning: dt = 0.005 s gives 18.8 steps per period of tmd[0]"),
        "{stderr}"
    );
}

/// `run --out` then `simulate --design DIR/result.json` simulates the very crossing and
/// TMDs the run scored: the same `dynamic_max_mm`, bit for bit. A design TOML and a
/// study's recommendation go through the same TMD list as `--tmd`.
#[test]
fn simulate_design_reproduces_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("run.toml");
    std::fs::write(
        &cfg,
        "seed = 3\n[problem]\nname = \"Bridge-TMD\"\nscenario = 2\nspeed = 20.0\n\
         [problem.road]\nseed = 4\n[optimizer]\nname = \"woa\"\npopulation = 6\n\
         [budget]\nmax_iterations = 3\n",
    )
    .unwrap();
    let out_dir = dir.path().join("run");
    let out = tmdopt(&[
        "run",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "--json",
    ]);
    let run = json_of(&out);
    let result = out_dir.join("result.json");
    let sim = json_of(&tmdopt(&[
        "simulate",
        "--design",
        result.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(sim["dynamic_max_mm"], run["dynamic_max_mm"]);
    assert_eq!(sim["config"]["speed"], 20.0);
    assert_eq!(sim["config"]["road"]["seed"], 4);
    assert_eq!(sim["design"]["kind"], "run");
    let x = floats(&run["best_x"]);
    let tmds = sim["config"]["tmd"].as_array().unwrap();
    assert_eq!(tmds.len(), 2);
    assert_eq!(tmds[1]["k"].as_f64().unwrap(), x[2]);
    assert_eq!(tmds[1]["c"].as_f64().unwrap(), x[3]);

    // The same TMDs from a design TOML (on the flags' crossing) and from --tmd.
    let toml = dir.path().join("design.toml");
    let mut text = String::from("speed = 20.0\n");
    for t in tmds {
        text.push_str(&format!(
            "[[tmd]]\nnode = {}\nmass = {:?}\nk = {:?}\nc = {:?}\n",
            t["node"],
            t["mass"].as_f64().unwrap(),
            t["k"].as_f64().unwrap(),
            t["c"].as_f64().unwrap()
        ));
    }
    std::fs::write(&toml, text).unwrap();
    let from_toml = json_of(&tmdopt(&[
        "simulate",
        "--design",
        toml.to_str().unwrap(),
        "--road-seed",
        "4",
        "--json",
    ]));
    assert_eq!(from_toml["dynamic_max_mm"], run["dynamic_max_mm"]);
    let flags: Vec<String> = tmds
        .iter()
        .map(|t| {
            format!(
                "{}:{:?}:{:?}:{:?}",
                t["node"],
                t["mass"].as_f64().unwrap(),
                t["k"].as_f64().unwrap(),
                t["c"].as_f64().unwrap()
            )
        })
        .collect();
    let from_flags = json_of(&tmdopt(&[
        "simulate",
        "--speed",
        "20",
        "--road-seed",
        "4",
        "--tmd",
        &flags[0],
        "--tmd",
        &flags[1],
        "--json",
    ]));
    assert_eq!(from_flags["dynamic_max_mm"], run["dynamic_max_mm"]);
}

/// A `--design` that is not a design names the file and what is wrong, exit 2.
#[test]
fn a_bad_design_file_is_a_one_line_error() {
    let dir = tempfile::tempdir().unwrap();
    let f1 = dir.path().join("f1.json");
    std::fs::write(
        &f1,
        r#"{"best_x": [0.0], "config": {"problem": {"name": "f1"}}}"#,
    )
    .unwrap();
    let wrong_len = dir.path().join("short.json");
    std::fs::write(
        &wrong_len,
        r#"{"best_x": [1e7], "config": {"problem": {"name": "bridge-tmd"}}}"#,
    )
    .unwrap();
    for (file, expected) in [
        (&f1, "config.problem.name: \"f1\" is not a bridge-tmd run"),
        (
            &wrong_len,
            "best_x: the layout has 1 TMDs, so a design has 2 values",
        ),
    ] {
        let out = tmdopt(&["simulate", "--design", file.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.contains(expected), "{stderr}");
        assert!(stderr.contains(&file.display().to_string()), "{stderr}");
    }
}

/// A damper whose box starts at 3e5 N·s/m (Den Hartog wants 8e4) ends at its lower bound:
/// `at_bounds` names it with its side and value, stderr warns; k, free inside a wide box,
/// is not flagged.
#[test]
fn a_variable_at_its_bound_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("run.toml");
    std::fs::write(
        &cfg,
        "[problem]\nname = \"bridge-tmd\"\n[[problem.tmd]]\nnode = 18\nmass = 4498.2\n\
         k_bounds = [1e6, 1e8]\nc_bounds = [3e5, 1e6]\n[optimizer]\nname = \"woa\"\n\
         population = 10\n[budget]\nmax_iterations = 30\n",
    )
    .unwrap();
    let out = tmdopt(&["run", "--config", cfg.to_str().unwrap(), "--json"]);
    let v = json_of(&out);
    assert_eq!(
        v["at_bounds"],
        serde_json::json!([{"variable": "tmd[0].c", "bound": "lower", "value": 3e5}])
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("warning: tmd[0].c = 3.000e5 is at its lower bound"),
        "{stderr}"
    );
}
