//! Input that is allowed but probably not meant gets a warning; input that cannot work is
//! a one-line error with exit code 2, flags included (clap's own errors, negative values).

mod common;

use std::process::Output;

use common::{assert_input_error, tmdopt};

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn pso_config(dir: &std::path::Path, evaluations: u64) -> String {
    let p = dir.join(format!("pso-{evaluations}.toml"));
    std::fs::write(
        &p,
        format!("[problem]\nname = \"f1\"\ndim = 2\n[optimizer]\nname = \"pso\"\n[budget]\nmax_evaluations = {evaluations}\n"),
    )
    .unwrap();
    p.to_str().unwrap().to_string()
}

/// PSO's default swarm is 40: 30 evaluations cannot even evaluate it (error), 60 evaluate
/// it and stop before the swarm moves (warning), 80 let it move (nothing said).
#[test]
fn a_budget_below_the_population_is_refused_and_one_population_warned() {
    let dir = tempfile::tempdir().unwrap();
    let c = pso_config(dir.path(), 30);
    assert_input_error(
        &["run", "--config", &c],
        &[
            &format!("{c}: optimizer.population: 40"),
            "budget.max_evaluations is 30",
        ],
    );

    let c = pso_config(dir.path(), 60);
    let o = tmdopt(&["run", "--config", &c, "--json"]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert_eq!(
        err.trim(),
        format!("warning: {c}: budget.max_evaluations = 60 allows only the first population of optimizer.population = 40 and no full iteration; give at least 80 evaluations for the optimiser to move")
    );
    serde_json::from_slice::<serde_json::Value>(&o.stdout).expect("stdout stays the JSON");

    let c = pso_config(dir.path(), 80);
    let o = tmdopt(&["run", "--config", &c]);
    assert!(o.status.success() && o.stderr.is_empty(), "{}", stderr(&o));
}

/// The check asks the optimiser, not a key called `population`: L-SHADE's first
/// population is round(population_factor · dim) = round(18 · 10) = 180, DE's default 10
/// per variable = 100; both are refused on a budget of 90 (naming the parameter that
/// sets them), and L-SHADE warned on 300 (below two populations).
#[test]
fn the_budget_check_asks_the_optimiser() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, optimizer: &str, evaluations: u64| {
        let p = dir.path().join(name);
        std::fs::write(
            &p,
            format!("[problem]\nname = \"f1\"\ndim = 10\n[optimizer]\n{optimizer}\n[budget]\nmax_evaluations = {evaluations}\n"),
        )
        .unwrap();
        p.to_str().unwrap().to_string()
    };
    let c = write("lshade.toml", "name = \"lshade\"", 90);
    assert_input_error(
        &["run", "--config", &c],
        &[
            &format!(
                "{c}: optimizer.population_factor: a first population of 180 needs 180 evaluations"
            ),
            "budget.max_evaluations is 90",
        ],
    );
    let c = write("de.toml", "name = \"de\"", 90);
    assert_input_error(
        &["run", "--config", &c],
        &[&format!(
            "{c}: optimizer.population: 100 needs 100 evaluations"
        )],
    );
    let c = write("lshade-300.toml", "name = \"lshade\"", 300);
    let o = tmdopt(&["run", "--config", &c, "--json"]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("allows only the first population of optimizer.population_factor = a first population of 180"),
        "{err}"
    );
}

/// The bench checks every optimiser against the common budget, naming its entry.
#[test]
fn a_bench_checks_every_population_against_its_budget() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("b.toml");
    std::fs::write(
        &cfg,
        "runs = 1\n[budget]\nmax_evaluations = 50\n[[problem]]\nname = \"f1\"\ndim = 2\n[[optimizer]]\nname = \"woa\"\npopulation = 10\n[[optimizer]]\nname = \"ga\"\npopulation = 60\n",
    )
    .unwrap();
    let cfg = cfg.to_str().unwrap();
    let out = dir.path().join("out");
    assert_input_error(
        &["bench", "--config", cfg, "--out", out.to_str().unwrap()],
        &["optimizer[1].population: 60", "max_evaluations is 50"],
    );
    std::fs::write(
        cfg,
        "runs = 1\n[budget]\nmax_evaluations = 50\n[[problem]]\nname = \"f1\"\ndim = 2\n[[optimizer]]\nname = \"woa\"\npopulation = 30\n",
    )
    .unwrap();
    let o = tmdopt(&["bench", "--config", cfg, "--out", "unused", "--dry-run"]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("warning: ") && err.contains("optimizer[0].population = 30"),
        "{err}"
    );
}

/// μ = mass / modal mass (74 970 kg at midspan): above 1 an error, above 0.1 a warning,
/// the default (3% of the bridge, μ ≈ 0.06) silent.
#[test]
fn design_mass_ratio_is_checked() {
    assert_input_error(
        &["design", "--mass", "1e7"],
        &["--mass: 10000000 kg", "mu = 133.387", "mu <= 1"],
    );
    let o = tmdopt(&["design", "--mass", "1e4", "--json"]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.starts_with("warning: --mass: 10000 kg gives mu = 0.133 > 0.1"),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["mu"].as_f64().unwrap() - 0.1334).abs() < 1e-3);
    let o = tmdopt(&["design"]);
    assert!(o.status.success() && o.stderr.is_empty(), "{}", stderr(&o));
}

/// A negative number after a flag is its value, so the check that knows the field says
/// what is wrong (not clap's "unexpected argument '-2'").
#[test]
fn negative_values_reach_the_checks() {
    assert_input_error(
        &["simulate", "--speed", "-25"],
        &["speed: must be a positive finite number (m/s), got -25"],
    );
    assert_input_error(
        &["design", "--mass", "-5"],
        &["--mass: must be a positive finite number (kg), got -5"],
    );
    assert_input_error(
        &["run", "--config", "configs/woa-f1.toml", "--seed", "-1"],
        &["'-1' for '--seed <SEED>'", "tmdopt run --help"],
    );
    assert_input_error(&["simulate", "--tmd", "-1:5:1:1"], &["NODE:MASS:K:C"]);
}

/// clap's own errors are one line too, pointing at the right help.
#[test]
fn flag_errors_are_one_line() {
    assert_input_error(
        &["run"],
        &[
            "required arguments were not provided: --config <CONFIG>",
            "tmdopt run --help",
        ],
    );
    assert_input_error(
        &["simulate", "--sped", "20"],
        &["unexpected argument '--sped'", "tmdopt simulate --help"],
    );
    assert_input_error(
        &["simulate", "--speed", "fast"],
        &["invalid value 'fast' for '--speed <SPEED>'"],
    );
    assert_input_error(&["frobnicate"], &["'frobnicate'", "tmdopt --help"]);
    let o = tmdopt(&["run", "--help"]);
    assert!(o.status.success() && String::from_utf8_lossy(&o.stdout).contains("--quiet"));
}

/// BBOB's and the new optimisers' bad input: a function that does not exist, a dimension
/// or instance BBOB does not have, unknown `restarts` / `variant`, L-SHADE without an
/// evaluation budget, a bench list of instances that is not one: each is one line naming
/// the field, exit code 2.
#[test]
fn bbob_and_baseline_parameters_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &str, &[&str]); 6] = [
        (
            "name = \"bbob-f25\"",
            "name = \"cma-es\"",
            "max_evaluations = 100",
            &["problem.name: unknown problem \"bbob-f25\""],
        ),
        (
            "name = \"bbob-f1\"\ndim = 1",
            "name = \"cma-es\"",
            "max_evaluations = 100",
            &["problem.dim: BBOB needs at least 2 dimensions, got 1"],
        ),
        (
            "name = \"bbob-f1\"\ninstance = 0",
            "name = \"cma-es\"",
            "max_evaluations = 100",
            &["problem.instance:", "got 0"],
        ),
        (
            "name = \"bbob-f1\"",
            "name = \"cma-es\"\nrestarts = \"sometimes\"",
            "max_evaluations = 100",
            &["optimizer.restarts:", "sometimes"],
        ),
        (
            "name = \"bbob-f1\"",
            "name = \"de\"\nvariant = \"rand-2-exp\"",
            "max_evaluations = 100",
            &["optimizer.variant:", "rand-2-exp"],
        ),
        (
            "name = \"bbob-f1\"",
            "name = \"lshade\"",
            "max_iterations = 100",
            &["budget", "max_evaluations"],
        ),
    ];
    for (i, (problem, optimizer, budget, needles)) in cases.iter().enumerate() {
        let p = dir.path().join(format!("c{i}.toml"));
        std::fs::write(
            &p,
            format!("[problem]\n{problem}\n[optimizer]\n{optimizer}\n[budget]\n{budget}\n"),
        )
        .unwrap();
        assert_input_error(&["run", "--config", p.to_str().unwrap()], needles);
    }
    let b = dir.path().join("b.toml");
    std::fs::write(
        &b,
        "runs = 2\n[budget]\nmax_evaluations = 100\n[[problem]]\nname = \"bbob-f1\"\ninstances = [1, 0]\n[[optimizer]]\nname = \"random\"\n",
    )
    .unwrap();
    assert_input_error(
        &[
            "bench",
            "--config",
            b.to_str().unwrap(),
            "--out",
            dir.path().join("o").to_str().unwrap(),
        ],
        &["problem[0].instances: expected a non-empty list of integers >= 1"],
    );
}

/// A bad modal basis, from the flag or a run config, is a one-line error naming the field.
#[test]
fn bad_modal_basis_is_an_input_error() {
    assert_input_error(
        &["simulate", "--modes", "most"],
        &["bridge.modes: expected \"all\" or a number of modes, got \"most\""],
    );
    assert_input_error(
        &["simulate", "--modes", "0"],
        &["bridge.modes: must be \"all\" or 1 to 68", "got 0"],
    );
    let dir = tempfile::tempdir().unwrap();
    for (i, (bridge, needles)) in [
        ("modes = 100", &["bridge.modes", "got 100"][..]),
        ("modes = \"few\"", &["bridge.modes", "\"few\""][..]),
        (
            "modes = 4\nmode_cutoff_hz = 200.0",
            &["bridge.mode_cutoff_hz", "not both"][..],
        ),
        (
            "mode_cutoff_hz = -3.0",
            &["bridge.mode_cutoff_hz", "got -3"][..],
        ),
    ]
    .into_iter()
    .enumerate()
    {
        let p = dir.path().join(format!("m{i}.toml"));
        std::fs::write(
            &p,
            format!(
                "[problem]\nname = \"bridge-tmd\"\nscenario = 1\n[problem.bridge]\n{bridge}\n\
                 [optimizer]\nname = \"random\"\n[budget]\nmax_evaluations = 200\n"
            ),
        )
        .unwrap();
        assert_input_error(&["run", "--config", p.to_str().unwrap()], needles);
    }
}
