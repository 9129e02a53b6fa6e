//! Inputs that used to pass without a word and give a wrong or misleading answer: each is
//! now refused on one line (exit code 2) or answered with what applies. One test per case
//! seen, each failing before its fix.

mod common;

use common::{assert_input_error, json, tmdopt, write};

/// `design` on a config that has no bridge or building (an F1 run config, a bench
/// config) used to print the paper bridge's design with exit code 0.
#[test]
fn design_refuses_a_config_without_a_structure() {
    assert_input_error(
        &["design", "--config", "configs/woa-f1.toml"],
        &[
            "configs/woa-f1.toml",
            "problem f1 has no bridge or building",
        ],
    );
    assert_input_error(
        &["design", "--config", "configs/bench-classic.toml"],
        &["is a bench config"],
    );
    // A bridge-tmd run config without [problem.bridge] is the paper's bridge, as before.
    let o = tmdopt(&["design", "--config", "configs/paper-s1-woa.toml"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// `run --out DIR` into a folder holding another run's result used to overwrite it
/// (bridge-tmd replaced by f1, exit code 0). Now it is refused unless `--force`; the same
/// config (same seed) overwrites its own result.
#[test]
fn an_out_folder_of_another_run_is_refused_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let out_s = out.to_str().unwrap();
    let f1 = write(
        dir.path(),
        "f1.toml",
        "[problem]\nname = \"f1\"\ndim = 2\n[optimizer]\nname = \"random\"\n[budget]\nmax_evaluations = 60\n",
    );
    let f2 = write(
        dir.path(),
        "f2.toml",
        "[problem]\nname = \"f2\"\ndim = 2\n[optimizer]\nname = \"random\"\n[budget]\nmax_evaluations = 60\n",
    );
    let run = |cfg: &str, extra: &[&str]| {
        let mut a = vec!["run", "--config", cfg, "--out", out_s];
        a.extend_from_slice(extra);
        tmdopt(&a)
    };
    assert!(run(&f1, &[]).status.success());
    assert!(run(&f1, &[]).status.success(), "the same run again");
    let before = std::fs::read_to_string(out.join("result.json")).unwrap();
    assert_input_error(
        &["run", "--config", &f2, "--out", out_s],
        &["--out", "already holds other results", "--force"],
    );
    assert_input_error(
        &["run", "--config", &f1, "--seed", "9", "--out", out_s],
        &["records a different config"],
    );
    assert_eq!(
        std::fs::read_to_string(out.join("result.json")).unwrap(),
        before
    );
    assert!(run(&f2, &["--force"]).status.success());
    let after: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("result.json")).unwrap()).unwrap();
    assert_eq!(after["problem"], "f2");

    // simulate and assess guard their folders the same way.
    let sim = dir.path().join("sim");
    let sim_s = sim.to_str().unwrap();
    assert!(tmdopt(&["simulate", "--out", sim_s]).status.success());
    assert!(tmdopt(&["simulate", "--out", sim_s]).status.success());
    assert_input_error(
        &["simulate", "--speed", "20", "--out", sim_s],
        &["already holds other results"],
    );
    assert!(
        tmdopt(&["simulate", "--speed", "20", "--out", sim_s, "--force"])
            .status
            .success()
    );
    // A run's folder is not a simulation's.
    assert_input_error(
        &["simulate", "--out", out_s],
        &["records a different config"],
    );
}

/// Flags and keys that do not apply were ignored: `--speed-range` on a building,
/// `[assess] track` on a road bridge.
#[test]
fn inputs_that_do_not_apply_are_refused() {
    assert_input_error(
        &[
            "simulate",
            "--config",
            "configs/simulate/building-sadek10.toml",
            "--speed-range",
            "10:20:5",
        ],
        &["--speed-range: applies to bridge simulations"],
    );
    let dir = tempfile::tempdir().unwrap();
    let road = std::fs::read_to_string("configs/designs/paper-s1-optimum.toml").unwrap();
    assert!(road.contains("\n[assess]\n"));
    let cfg = write(
        dir.path(),
        "road.toml",
        &road.replace("\n[assess]\n", "\n[assess]\ntrack = \"ballasted\"\n"),
    );
    assert_input_error(
        &["assess", "--config", &cfg],
        &["assess.track: applies to railway bridges"],
    );
}

/// A railway crossing was judged with road-bridge quantities: "DAF 1.083 (NBR 7187 limit
/// 1.295: meets it)" and one "min contact force" per axle of moving forces that have no
/// tyres. Now its text has the EN 1990 deck-acceleration verdict instead; the JSON keeps
/// its fields. And `dt = "auto"` says what it chose, in the text and in `dt_s`.
#[test]
fn a_railway_crossing_is_judged_as_a_railway() {
    let o = tmdopt(&[
        "simulate",
        "--config",
        "configs/simulate/two-span-hslm.toml",
    ]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!text.contains("NBR 7187"), "{text}");
    assert!(!text.contains("min contact force"), "{text}");
    assert!(
        text.contains("EN 1990 A2.4.4.2.1   deck acceleration "),
        "{text}"
    );
    assert!(text.contains(", auto, "), "{text}");
    assert!(err.starts_with("dt = auto: "), "{err}");
    let v = json(&[
        "simulate",
        "--config",
        "configs/simulate/two-span-hslm.toml",
        "--json",
    ]);
    assert_eq!(v["config"]["dt"], "auto");
    let dt = v["dt_s"].as_f64().unwrap();
    // Two 15 m spans: f₁ about 9.5 Hz; the cut-off holds the modes to max(30, 1.5 f₁, f₃).
    assert!((1e-4..=5e-4).contains(&dt), "{dt}");
    // A road crossing keeps its road quantities.
    let o = tmdopt(&["simulate"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("NBR 7187 limit"), "{text}");
    assert!(text.contains("min contact force"), "{text}");
}

/// The shipped railway design at its shipped step (`dt = "auto"`: 0.5 ms) under HSLM-A3
/// at 110 m/s, where 2 ms was 6.9% high: within 1% of the converged deck acceleration
/// (Richardson's extrapolation of 0.25 and 0.125 ms: Newmark converges as Δt²), and 2 ms
/// warns that its deck acceleration is coarse.
#[test]
fn the_shipped_rail_step_resolves_the_deck_acceleration() {
    let dir = tempfile::tempdir().unwrap();
    let design = std::fs::read_to_string("configs/designs/rail-hslm-optimum.toml").unwrap();
    let cfg = write(
        dir.path(),
        "a3.toml",
        &design.replace("train = \"HSLM-A1\"", "train = \"HSLM-A3\""),
    );
    let acc = |dt: Option<&str>| {
        let mut a = vec!["simulate", "--config", &cfg, "--speed", "110", "--json"];
        if let Some(dt) = dt {
            a.extend(["--dt", dt]);
        }
        let v = json(&a);
        (
            v["max_deck_acceleration"].as_f64().unwrap(),
            v["warnings"].as_array().unwrap().len(),
        )
    };
    let (shipped, warned) = acc(None);
    assert_eq!(warned, 0);
    let (fine, _) = acc(Some("0.00025"));
    let (finer, _) = acc(Some("0.000125"));
    let converged = finer + (finer - fine) / 3.0;
    let error = shipped / converged - 1.0;
    assert!(error.abs() < 0.01, "{shipped} vs {converged}: {error}");
    let (coarse, warned) = acc(Some("0.002"));
    assert!(coarse / converged - 1.0 > 0.05, "{coarse} vs {converged}");
    assert_eq!(warned, 1);
}

/// `study` and `assess` guard their output folders as `run` and `simulate` do: another
/// study's results (another seed) or another design's assessment are refused before any
/// work unless `--force`.
#[test]
fn study_and_assess_folders_of_other_results_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("pareto");
    let out_s = out.to_str().unwrap();
    let o = tmdopt(&["study", "pareto", "--quick", "--out", out_s]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_input_error(
        &["study", "pareto", "--quick", "--seed", "3", "--out", out_s],
        &[
            "already holds other results",
            "pareto.json records a different seed",
        ],
    );
    let assess = dir.path().join("assess");
    std::fs::create_dir_all(&assess).unwrap();
    std::fs::write(assess.join("assess.json"), "{\"config\": {}}").unwrap();
    assert_input_error(
        &[
            "assess",
            "--config",
            "configs/designs/paper-s1-optimum.toml",
            "--out",
            assess.to_str().unwrap(),
        ],
        &["assess.json records a different config", "--force"],
    );
}
