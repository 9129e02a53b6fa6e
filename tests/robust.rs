//! Robust bridge problems through the binary: reproducible on 1 and 2 threads, and bad
//! uncertainty input named by field.

mod common;

fn small_robust() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/configs/paper-robust.toml"
    ))
    .unwrap()
    .replace("samples = 50", "samples = 3")
    .replace("population = 100", "population = 6")
    .replace("max_iterations = 200", "max_iterations = 3")
}

fn run(cfg_text: &str, threads: &str) -> std::process::Output {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("r.toml");
    std::fs::write(&cfg, cfg_text).unwrap();
    common::command()
        .args(["run", "--config", cfg.to_str().unwrap(), "--json"])
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .unwrap()
}

#[test]
fn robust_run_is_reproducible_on_one_and_two_threads() {
    let text = small_robust();
    let parse = |o: std::process::Output| {
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let mut v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v.as_object_mut().unwrap().remove("wall_s");
        v
    };
    let a = parse(run(&text, "1"));
    let b = parse(run(&text, "2"));
    assert_eq!(a, b);
    assert_eq!(a["problem"], "bridge-tmd");
    assert_eq!(a["dim"], 6);
    assert_eq!(a["samples"], 3.0);
    assert!(
        (a["best_cost"].as_f64().unwrap() - a["mean_dynamic_max_mm"].as_f64().unwrap()).abs()
            < 1e-12
    );
    // Another run seed draws another sample.
    let c = parse(run(&text.replace("seed = 0", "seed = 1"), "2"));
    assert_ne!(a["mean_dynamic_max_mm"], c["mean_dynamic_max_mm"]);
}

#[test]
fn bad_uncertainty_input_names_the_field() {
    let text = small_robust();
    let cases = [
        (
            text.replace("cov = 0.10\n", "cov = -0.10\n"),
            "problem.uncertainty.variable[0].cov",
        ),
        (
            text.replace("min = 13.888888888888889", "min = 30.0"),
            "problem.uncertainty.variable[3].min: min 30 > max 25",
        ),
        (
            text.replace("samples = 3", "samples = 0"),
            "problem.uncertainty.samples: must be at least 1, got 0",
        ),
        (
            text.replace("parameter = \"density\"", "parameter = \"densty\""),
            "problem.uncertainty.variable[1].parameter: unknown parameter \"densty\"",
        ),
        (
            text.replace("distribution = \"uniform\"", "distribution = \"beta\""),
            "problem.uncertainty.variable[3].distribution",
        ),
        (
            text.replace("statistic = \"mean\"", "statistic = \"median\""),
            "problem.uncertainty.statistic",
        ),
    ];
    for (cfg, needle) in cases {
        let o = run(&cfg, "2");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{needle}: {err}");
        assert!(err.contains(needle), "{needle}: {err}");
    }
}

/// `refresh = true` draws a new sample every iteration: still reproducible on 1 and 2
/// threads, and a different run from the fixed-sample one.
#[test]
fn refreshed_samples_are_reproducible() {
    let text = small_robust().replace(
        "statistic = \"mean\"",
        "statistic = \"mean\"\nrefresh = true",
    );
    let parse = |o: std::process::Output| {
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let mut v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v.as_object_mut().unwrap().remove("wall_s");
        v.as_object_mut().unwrap().remove("config");
        v
    };
    let a = parse(run(&text, "1"));
    assert_eq!(a, parse(run(&text, "2")));
    assert_ne!(a["best_x"], parse(run(&small_robust(), "2"))["best_x"]);
}
