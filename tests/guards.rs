//! Resource guards and messages that name the real cause. Each input here used to abort
//! with a bare allocation failure (exit code 134), run for minutes without a word, or
//! fail with a message about something else ("invalid type: null, expected f64",
//! "seed: unknown field `seed`", "no points (an empty file)"). Now each is one line
//! naming the field and the estimate, exit code 2, before anything is allocated.

mod common;

use common::{assert_input_error, command, tmdopt, write};

fn run_config(dir: &std::path::Path, name: &str, problem: &str, optimizer: &str) -> String {
    write(
        dir,
        name,
        &format!("[problem]\n{problem}\n[optimizer]\n{optimizer}\n[budget]\nmax_iterations = 10\n"),
    )
}

/// Oversized models are refused with the estimate and the limit, naming the field.
#[test]
fn oversized_models_are_refused_before_they_are_allocated() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let bridge = "name = \"bridge-tmd\"";
    let woa = "name = \"woa\"";
    let cases = [
        (
            run_config(
                d,
                "a.toml",
                &format!("{bridge}\n[problem.bridge]\nelements = 2000000"),
                woa,
            ),
            vec![
                "problem.bridge.elements: a beam of 2000000 elements",
                "TiB",
                "the limit is 8.0 GiB",
            ],
        ),
        (
            run_config(d, "b.toml", &format!("{bridge}\ntail_s = 1e5"), woa),
            vec!["problem.tail_s: 100000 s gives 5.0e7 steps", "lower tail_s"],
        ),
        (
            run_config(d, "c.toml", &format!("{bridge}\napproach_m = 1e7"), woa),
            vec![
                "problem.approach_m: 10000000 m gives 2.0e8 steps",
                "lower approach_m",
            ],
        ),
        (
            run_config(d, "d.toml", &format!("{bridge}\ndt = 1e-7"), woa),
            vec![
                "problem.dt: 1e-7 s gives 9.4e6 steps",
                "at most 2e6",
                "raise dt",
            ],
        ),
        (
            run_config(
                d,
                "e.toml",
                "name = \"f1\"",
                "name = \"woa\"\npopulation = 100000000",
            ),
            vec!["optimizer.population: 30 variables × 100000000 points needs ~"],
        ),
        (
            run_config(d, "f.toml", "name = \"f1\"\ndim = 100000000", woa),
            vec!["problem.dim: 100000000 variables × 30 points needs ~"],
        ),
        (
            run_config(
                d,
                "g.toml",
                "name = \"f1\"\ndim = 100000",
                "name = \"cma-es\"",
            ),
            vec![
                "problem.dim: 100000 variables",
                "CMA-ES's dim × dim matrices",
            ],
        ),
        // L-SHADE sets its population per variable: the optimiser's own count names it.
        (
            run_config(
                d,
                "h.toml",
                "name = \"f1\"\ndim = 20000",
                "name = \"lshade\"\npopulation_factor = 5000.0",
            ),
            vec!["optimizer.population_factor: 20000 variables × 100000000 points needs ~"],
        ),
    ];
    for (cfg, needles) in &cases {
        assert_input_error(&["run", "--config", cfg], needles);
    }
    assert_input_error(
        &["simulate", "--dt", "1e-7"],
        &["dt: 1e-7 s gives 9.4e6 steps"],
    );
}

/// The limit is the user's: `--max-memory` and `TMDOPT_MAX_MEMORY` set it (here below
/// the paper crossing's history, which is then refused), and a size that is not one is
/// an error naming where it came from.
#[test]
fn the_memory_limit_can_be_set() {
    assert!(tmdopt(&["simulate"]).status.success());
    assert_input_error(
        &["--max-memory", "100K", "simulate"],
        &["the limit is 100.0 KiB"],
    );
    assert_input_error(
        &["simulate", "--max-memory", "100K"],
        &["the limit is 100.0 KiB"],
    );
    let o = command()
        .arg("simulate")
        .env("TMDOPT_MAX_MEMORY", "100K")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("the limit is 100.0 KiB"));
    let o = command()
        .arg("simulate")
        .env("TMDOPT_MAX_MEMORY", "lots")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr)
        .starts_with("error: TMDOPT_MAX_MEMORY: expected a size such as 16G"));
    let o = command()
        .arg("list")
        .env("RAYON_NUM_THREADS", "abc")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("RAYON_NUM_THREADS"));
}

/// Messages that named something else than the cause.
#[test]
fn messages_name_the_real_cause() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // TOML's nan and inf: "invalid type: null, expected f64" before.
    for (v, shown) in [("nan", "NaN"), ("inf", "inf"), ("-inf", "-inf")] {
        let cfg = run_config(
            d,
            &format!("{v}.toml"),
            &format!("name = \"bridge-tmd\"\nspeed = {v}"),
            "name = \"woa\"",
        );
        assert_input_error(
            &["run", "--config", &cfg],
            &[&format!("problem.speed: not a finite number ({shown})")],
        );
    }
    let cfg = run_config(
        d,
        "tmd.toml",
        "name = \"bridge-tmd\"\n[[problem.tmd]]\nnode = 18\nmass = nan\nk_bounds = [0.0, 1e7]\nc_bounds = [0.0, 1e5]",
        "name = \"woa\"",
    );
    assert_input_error(
        &["run", "--config", &cfg],
        &["problem.tmd[0].mass: not a finite number (NaN)"],
    );
    // speed = 1e9: "problem.vehicle: the static crossing does not deflect the bridge".
    let cfg = run_config(
        d,
        "fast.toml",
        "name = \"bridge-tmd\"\nspeed = 1e9",
        "name = \"woa\"",
    );
    assert_input_error(
        &["run", "--config", &cfg],
        &["problem.speed: 1000000000 m/s crosses the 17 m bridge in 0.00 steps"],
    );
    // A file of the wrong kind: "seed: unknown field `seed`" before.
    for cmd in ["simulate", "assess"] {
        assert_input_error(
            &[cmd, "--config", "configs/woa-f1.toml"],
            &[
                "this is a run config ([problem] and [optimizer]), which `tmdopt run`",
                &format!("`tmdopt {cmd}` takes a simulation config"),
            ],
        );
    }
    assert_input_error(
        &[
            "bench",
            "--config",
            "configs/woa-f1.toml",
            "--out",
            "unused",
        ],
        &[
            "this is a run config",
            "`tmdopt bench` takes a bench config",
        ],
    );
    assert_input_error(
        &["run", "--config", "configs/simulate/two-span-hslm.toml"],
        &[
            "this is a simulation config",
            "`tmdopt run` takes a run config",
        ],
    );
    assert_input_error(
        &["run", "--config", "configs/bench-classic.toml"],
        &["this is a bench config"],
    );
    // A points file whose only row is not numbers: "no points (an empty file)" before.
    let pts = write(d, "p.csv", "garbage,more\n");
    assert_input_error(
        &[
            "evaluate",
            "--config",
            "configs/paper-s1-woa.toml",
            "--points",
            &pts,
        ],
        &["its only row (\"garbage,more\") has no number"],
    );
    // `[problem.vehicle]` beside `trains` was ignored when it was itself a train.
    let cfg = run_config(
        d,
        "trains.toml",
        "name = \"bridge-tmd\"\ntrains = [\"HSLM-A1\"]\n[problem.vehicle]\ntype = \"train\"\ntrain = \"HSLM-A2\"",
        "name = \"woa\"",
    );
    assert_input_error(
        &["run", "--config", &cfg],
        &["problem.trains: each train replaces the vehicle"],
    );
}

/// `tmdopt list` shows the optimisers' aliases, and a run records the catalogue's name,
/// not the alias typed (`cmaes` runs and is reported as `cma-es`).
#[test]
fn aliases_are_listed_and_runs_report_the_catalogue_name() {
    let o = tmdopt(&["list"]);
    let text = String::from_utf8_lossy(&o.stdout);
    let cma = text
        .lines()
        .find(|l| l.trim_start().starts_with("cma-es"))
        .unwrap();
    assert!(cma.ends_with("(also: cmaes, cma)"), "{cma}");
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(
        dir.path(),
        "a.toml",
        "[problem]\nname = \"sphere\"\ndim = 2\n[optimizer]\nname = \"CMAES\"\n[budget]\nmax_evaluations = 60\n",
    );
    let v = common::json(&["run", "--config", &cfg, "--json"]);
    assert_eq!(v["optimizer"], "cma-es");
    assert_eq!(v["problem"], "f1");
}

/// `bench --dry-run` says how many evaluations the bench makes and about how long it
/// takes, not only the number of runs: 2 problems × 1 optimiser × 3 runs of 50
/// evaluations are 300; a budget of iterations counts population × iterations.
#[test]
fn a_dry_run_estimates_evaluations_and_time() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(
        dir.path(),
        "b.toml",
        "runs = 3\n[budget]\nmax_evaluations = 50\n[[problem]]\nnames = [\"f1\", \"f2\"]\ndim = 2\n[[optimizer]]\nname = \"woa\"\npopulation = 10\n",
    );
    let o = tmdopt(&["bench", "--config", &cfg, "--out", "unused", "--dry-run"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(text.contains("= 6 runs"), "{text}");
    assert!(text.contains(": at most 300 evaluations, about "), "{text}");
    let cfg = write(
        dir.path(),
        "c.toml",
        "runs = 2\n[budget]\nmax_iterations = 5\n[[problem]]\nname = \"f1\"\ndim = 2\n[[optimizer]]\nname = \"woa\"\npopulation = 10\n",
    );
    let o = tmdopt(&["bench", "--config", &cfg, "--out", "unused", "--dry-run"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains(": at most 100 evaluations, about "), "{text}");
    assert!(!std::path::Path::new("unused").exists());
}

/// Unknown or bad keys under `[problem]`, `[problem.bridge]`, `[[problem.tmd]]` and
/// `[optimizer]` of a run config name their line, as the rest of the file's errors do.
#[test]
fn keys_of_run_config_sections_name_their_line() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "seed = 1\n[problem]\nname = \"bridge-tmd\"\n[problem.bridge]\nspann = 3\n[optimizer]\nname = \"woa\"\n[budget]\nmax_iterations = 3\n",
            ":5: problem.bridge.spann: unknown field `spann`",
        ),
        (
            "seed = 1\n[problem]\nname = \"bridge-tmd\"\n[optimizer]\nname = \"woa\"\npopulaton = 3\n[budget]\nmax_iterations = 3\n",
            ":6: optimizer.populaton: unknown field `populaton`",
        ),
        (
            "[problem]\nname = \"f1\"\ndims = 3\n[optimizer]\nname = \"woa\"\n[budget]\nmax_iterations = 3\n",
            ":3: problem.dims: unknown field `dims`",
        ),
        (
            "[problem]\nname = \"bridge-tmd\"\n[[problem.tmd]]\nnode = 18\nmass = 1000.0\nk_bounds = [0.0, 1e7]\nc_bounds = [0.0, 1e5]\n[[problem.tmd]]\nnode = 9\nmass = -1.0\nk_bounds = [0.0, 1e7]\nc_bounds = [0.0, 1e5]\n[optimizer]\nname = \"woa\"\n[budget]\nmax_iterations = 3\n",
            ":10: problem.tmd[1].mass",
        ),
    ];
    for (i, (text, needle)) in cases.iter().enumerate() {
        let cfg = write(dir.path(), &format!("{i}.toml"), text);
        assert_input_error(&["run", "--config", &cfg], &[&format!("{cfg}{needle}")]);
    }
}

/// What the fuzzer found (tests/data/fuzz/ replays the inputs every run): a span of
/// 1e-320 m passed the "positive" check and the eigensolver panicked on a mass matrix
/// that underflowed; an L-SHADE `memory_size` of 2⁶³ − 1 was a capacity-overflow panic.
#[test]
fn values_far_outside_engineering_ranges_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let sim = write(
        dir.path(),
        "tiny.toml",
        "[bridge]\nspans = [15.0, 1e-320]\n[vehicle]\ntype = \"train\"\ntrain = \"HSLM-A4\"\n",
    );
    assert_input_error(
        &["simulate", "--config", &sim],
        &["bridge: the stiffness or mass matrix is not positive definite"],
    );
    let cfg = run_config(
        dir.path(),
        "h.toml",
        "name = \"f9\"\ndim = 2",
        "name = \"lshade\"\nmemory_size = 9223372036854775807",
    );
    assert_input_error(
        &["run", "--config", &cfg],
        &["optimizer.memory_size: must be at most 10000"],
    );
}

/// `span` (or `elements`) beside `spans` was silently replaced by `spans` when it held
/// the default (the paper's 17 m): now one line naming the key, in simulate and run
/// configs alike.
#[test]
fn span_beside_spans_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let sim = write(
        dir.path(),
        "s.toml",
        "[bridge]\nspan = 17.0\nspans = [15.0, 15.0]\n",
    );
    assert_input_error(
        &["simulate", "--config", &sim],
        &["bridge.span: give either span (one span) or spans (several), not both"],
    );
    let cfg = run_config(
        dir.path(),
        "r.toml",
        "name = \"bridge-tmd\"\n[problem.bridge]\nelements = 34\nspans = [15.0, 15.0]",
        "name = \"woa\"",
    );
    assert_input_error(
        &["run", "--config", &cfg],
        &["problem.bridge.elements: give either elements"],
    );
}
