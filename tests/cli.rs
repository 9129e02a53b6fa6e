//! End-to-end tests of the `tmdopt` binary: outputs, determinism, bad input.

use std::path::{Path, PathBuf};
mod common;

use std::process::Output;

fn tmdopt(args: &[&str], threads: Option<usize>) -> Output {
    let mut c = common::command();
    c.args(args);
    if let Some(t) = threads {
        c.env("RAYON_NUM_THREADS", t.to_string());
    }
    c.output().expect("binary runs")
}

fn write_config(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn json_of(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON object")
}

#[test]
fn run_prints_the_documented_json_fields() {
    let out = tmdopt(&["run", "--config", "configs/woa-f1.toml", "--json"], None);
    let v = json_of(&out);
    for key in [
        "optimizer",
        "problem",
        "seed",
        "best_x",
        "best_cost",
        "evaluations",
        "iterations",
        "wall_s",
        "termination",
        "tmdopt_version",
        "config",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["optimizer"], "woa");
    assert_eq!(v["problem"], "f1");
    assert_eq!(v["evaluations"], 15_000);
    assert_eq!(v["iterations"], 500);
    assert_eq!(v["termination"], "max-iterations");
    assert_eq!(v["best_x"].as_array().unwrap().len(), 30);
    assert!(v["best_cost"].as_f64().unwrap() < 1e-20);
}

/// Same seed → identical JSON except `wall_s`, with 1 and with 2 rayon threads, for a
/// population method whose batches go through rayon.
#[test]
fn same_seed_same_json_on_one_and_two_threads() {
    for cfg in [
        "configs/woa-f1.toml",
        "configs/pso-f9.toml",
        "configs/ga-f18.toml",
    ] {
        let mut a = json_of(&tmdopt(
            &["run", "--config", cfg, "--json", "--seed", "5"],
            Some(1),
        ));
        let mut b = json_of(&tmdopt(
            &["run", "--config", cfg, "--json", "--seed", "5"],
            Some(2),
        ));
        a.as_object_mut().unwrap().remove("wall_s");
        b.as_object_mut().unwrap().remove("wall_s");
        assert_eq!(a, b, "{cfg}");
        assert_eq!(a["seed"], 5);
    }
}

#[test]
fn out_dir_gets_result_and_trace() {
    let dir = tempfile::tempdir().unwrap();
    let out = tmdopt(
        &[
            "run",
            "--config",
            "configs/woa-f1.toml",
            "--out",
            dir.path().to_str().unwrap(),
        ],
        None,
    );
    assert!(out.status.success());
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("result.json")).unwrap())
            .unwrap();
    assert_eq!(v["evaluations"], 15_000);
    let trace = std::fs::read_to_string(dir.path().join("trace.csv")).unwrap();
    let mut lines = trace.lines();
    assert_eq!(lines.next(), Some("evaluations,best_cost"));
    let rows: Vec<(u64, f64)> = lines
        .map(|l| {
            let (e, c) = l.split_once(',').unwrap();
            (e.parse().unwrap(), c.parse().unwrap())
        })
        .collect();
    assert!(rows.len() > 10);
    assert!(
        rows.windows(2).all(|w| w[0].0 < w[1].0 && w[0].1 > w[1].1),
        "trace improves monotonically"
    );
    assert_eq!(rows.last().unwrap().1, v["best_cost"].as_f64().unwrap());
}

/// Every member of the tmdopt-rw suite has its long-run config in `configs/rw/`, naming
/// the member, and the config validates (its seed and budget are a run's).
#[test]
fn rw_long_run_configs_are_shipped() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/rw");
    let mut n = 0;
    for m in tmdopt_problems::rw::SUITE {
        let path = dir.join(format!("{}.toml", &m.name[3..]));
        let text =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let doc: toml::Table = toml::from_str(&text).unwrap();
        assert_eq!(
            doc["problem"]["name"].as_str(),
            Some(m.name),
            "{}",
            path.display()
        );
        let best = tmdopt_problems::rw::best_known(m.name).unwrap();
        assert_eq!(best.config, format!("configs/rw/{}.toml", &m.name[3..]));
        assert!(
            text.contains("with seeds "),
            "{}: the seeds tried",
            path.display()
        );
        n += 1;
    }
    assert_eq!(
        n,
        std::fs::read_dir(&dir).unwrap().count(),
        "a config of no member"
    );
}

/// Every shipped config parses, validates and runs.
#[test]
fn every_shipped_config_runs() {
    let mut n = 0;
    for entry in std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("configs")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let file = path.file_name().unwrap().to_str().unwrap();
        if file == "paper-robust.toml" {
            // A million crossings (minutes): tests/robust.rs runs it with a small sample.
            continue;
        }
        if file == "rail-hslm-tmd-en1991.toml" || file == "rail-hslm-mtmd.toml" {
            // 330 crossings per design (72 s, 113 s with five TMDs): one train at two
            // speeds here, so that the shipped EN 1991-2 damping keys and the spread
            // still parse and run.
            let text = std::fs::read_to_string(&path)
                .unwrap()
                .replace("speeds = { from = 40.0, to = 120.0, step = 2.5 }", "speeds = [70.0, 80.0]")
                .replace("trains = [\"HSLM-A1\", \"HSLM-A2\", \"HSLM-A3\", \"HSLM-A4\", \"HSLM-A5\",\n          \"HSLM-A6\", \"HSLM-A7\", \"HSLM-A8\", \"HSLM-A9\", \"HSLM-A10\"]", "trains = [\"HSLM-A1\"]");
            assert!(
                text.contains("speeds = [70.0, 80.0]") && text.contains("trains = [\"HSLM-A1\"]")
            );
            let dir = tempfile::tempdir().unwrap();
            let small = dir.path().join(file);
            std::fs::write(&small, text).unwrap();
            let v = json_of(&tmdopt(
                &["run", "--config", small.to_str().unwrap(), "--json"],
                None,
            ));
            assert!(
                v["best_cost"].as_f64().is_some_and(f64::is_finite),
                "{file}"
            );
            n += 1;
            continue;
        }
        if file == "rail-hslm-tmd.toml" {
            // 330 crossings per design (minutes): tests/rail_cli.rs runs it on two trains
            // and three speeds.
            continue;
        }
        if file == "building-kt-robust.toml" {
            // 20 000 record analyses (half a minute): tests/building_cli.rs runs it with 3
            // records and 40 evaluations.
            continue;
        }
        if file.starts_with("bench-") {
            let out = tmdopt(
                &[
                    "bench",
                    "--config",
                    path.to_str().unwrap(),
                    "--out",
                    "unused",
                    "--dry-run",
                ],
                None,
            );
            assert!(
                out.status.success(),
                "{file}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            continue;
        }
        let v = json_of(&tmdopt(
            &["run", "--config", path.to_str().unwrap(), "--json"],
            None,
        ));
        // A multi-objective run has a front and its hypervolume instead of a best cost.
        let result = if v["front"].is_array() {
            &v["hypervolume"]
        } else {
            &v["best_cost"]
        };
        assert!(
            result.as_f64().is_some_and(f64::is_finite),
            "{}",
            path.display()
        );
        n += 1;
    }
    assert!(n >= 6, "one config per optimiser");
}

fn assert_input_error(config: &str, expected: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let p = write_config(dir.path(), "c.toml", config);
    let out = tmdopt(&["run", "--config", p.to_str().unwrap()], None);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "one line: {stderr}");
    assert!(!stderr.contains("panicked"));
    for e in expected {
        assert!(stderr.contains(e), "{stderr:?} lacks {e:?}");
    }
}

const GOOD: &str = "seed = 1\n[problem]\nname = \"f1\"\n[optimizer]\nname = \"woa\"\n[budget]\nmax_iterations = 5\n";

#[test]
fn bad_input_is_a_one_line_error_with_exit_code_2() {
    assert_input_error(
        &GOOD.replace("\"woa\"", "\"whale\""),
        &[
            "optimizer.name",
            "\"whale\"",
            "woa, ga, nelder-mead, pso, sa, random",
        ],
    );
    assert_input_error(
        &GOOD.replace("\"f1\"", "\"f99\""),
        &["problem.name", "\"f99\"", "f1, f2"],
    );
    assert_input_error(
        &GOOD.replace("name = \"woa\"", "name = \"woa\"\npopulation = 0"),
        &["optimizer.population", "at least 2, got 0"],
    );
    assert_input_error(
        &GOOD
            .replace("name = \"ga\"", "")
            .replace("\"woa\"", "\"ga\"\npopulation = 0"),
        &["optimizer.population", "got 0"],
    );
    assert_input_error(
        &GOOD.replace("name = \"f1\"", "name = \"f1\"\nbounds = [5.0, -5.0]"),
        &["problem.bounds", "min 5 > max -5"],
    );
    assert_input_error(
        &GOOD.replace("name = \"woa\"", "name = \"woa\"\npopulaton = 30"),
        &["optimizer.populaton", "unknown field"],
    );
    assert_input_error(
        &GOOD.replace("seed = 1", "sed = 1"),
        &[":1:", "unknown field `sed`"],
    );
    assert_input_error(
        &GOOD.replace("max_iterations = 5", "max_iteratons = 5"),
        &[":7:", "budget.max_iteratons"],
    );
    assert_input_error(
        &GOOD.replace("max_iterations = 5", ""),
        &["budget", "no limit"],
    );
    assert_input_error(
        &GOOD.replace("max_iterations = 5", "max_evaluations = 0"),
        &["budget.max_evaluations", "at least 1"],
    );
    assert_input_error(
        &GOOD.replace("max_iterations = 5", "max_seconds = nan"),
        &["budget.max_seconds", "NaN"],
    );
    assert_input_error(
        &GOOD.replace("name = \"f1\"", "name = \"f16\"\ndim = 5"),
        &["problem.dim", "fixed dimension 2"],
    );
    assert_input_error("this is not toml", &["c.toml:1"]);
}

#[test]
fn missing_config_file_is_an_input_error() {
    let out = tmdopt(&["run", "--config", "no/such/file.toml"], None);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("no/such/file.toml") && stderr.contains("cannot read config"),
        "{stderr}"
    );
}

#[test]
fn list_names_every_optimizer() {
    let out = tmdopt(&["list"], None);
    let s = String::from_utf8_lossy(&out.stdout);
    for o in [
        "woa",
        "ga",
        "nelder-mead",
        "pso",
        "sa",
        "random",
        "shifted-f13",
        "goldstein-price",
    ] {
        assert!(s.contains(o), "{o}");
    }
}

/// The README's parameter table has a row for every optimiser of the catalogue, and
/// `tmdopt list` names every optimiser and problem of the catalogues.
#[test]
fn readme_and_list_follow_the_catalogues() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    let list = String::from_utf8_lossy(&tmdopt(&["list"], None).stdout).to_string();
    for e in tmdopt::algorithms::solver::CATALOGUE {
        assert!(
            readme.contains(&format!("| `{}` |", e.name)),
            "README lacks {}",
            e.name
        );
        assert!(
            list.contains(&format!("  {} ", e.name)),
            "list lacks {}",
            e.name
        );
    }
    for p in tmdopt::problems::catalogue::catalogue() {
        assert!(
            list.contains(&format!("  {} ", p.name)),
            "list lacks {}",
            p.name
        );
    }
}
