//! End-to-end tests of `tmdopt bench`: outputs, interrupted and resumed benches, bad input.

use std::path::Path;
mod common;

use common::{timeless_summary, tmdopt};

const CONFIG: &str = r#"
master_seed = 7
runs = 6
reference = "woa"
[budget]
max_evaluations = 600
[[problem]]
names = ["f1", "f16"]
dim = 0
[[problem]]
name = "f9"
label = "rastrigin-5"
dim = 5
[[optimizer]]
name = "woa"
population = 10
[[optimizer]]
name = "woa"
label = "woa-big"
population = 40
[[optimizer]]
name = "random"
"#;

fn config(dir: &Path, text: &str) -> String {
    let p = dir.join("bench.toml");
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn run_bench(cfg: &str, out: &Path, resume: bool) {
    let mut args = vec!["bench", "--config", cfg, "--out", out.to_str().unwrap()];
    if resume {
        args.push("--resume");
    }
    let o = tmdopt(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn bench_writes_every_output() {
    let dir = tempfile::tempdir().unwrap();
    // f16 has a fixed dimension: dim = 0 would be invalid for f1, so use a clean config.
    let cfg = config(dir.path(), &CONFIG.replace("dim = 0\n", ""));
    let out = dir.path().join("out");
    run_bench(&cfg, &out, false);
    for f in [
        "runs.csv",
        "runs.jsonl",
        "summary.csv",
        "summary.md",
        "bench-config.json",
        "convergence_f1.svg",
        "final_f16.svg",
        "convergence_rastrigin-5.svg",
    ] {
        assert!(
            std::fs::metadata(out.join(f))
                .map(|m| m.len() > 0)
                .unwrap_or(false),
            "{f}"
        );
    }
    let runs = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert_eq!(runs.lines().count(), 1 + 3 * 3 * 6);
    let rows = timeless_summary(&out);
    assert_eq!(rows.len(), 9);
    let f1_woa = &rows[0];
    assert_eq!(
        (f1_woa[0].as_str(), f1_woa[1].as_str(), f1_woa[2].as_str()),
        ("f1", "woa", "6")
    );
    // The last three columns: the verdict, what the numbers are, and the share of
    // feasible runs (empty: f1 has no constraints).
    assert_eq!(f1_woa[f1_woa.len() - 3], "reference");
    assert_eq!(f1_woa[f1_woa.len() - 2], "cost");
    assert_eq!(f1_woa.last().unwrap(), "");
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(md.contains("| f16 | random |") && md.contains("better") || md.contains("worse"));
}

/// Kill a bench halfway (simulated: keep half of runs.jsonl and a line cut in the middle),
/// resume it: the kept runs are not repeated and the summary equals the uninterrupted
/// bench's (timing columns aside).
#[test]
fn resumed_bench_equals_uninterrupted_bench() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = config(dir.path(), &CONFIG.replace("dim = 0\n", ""));
    let full = dir.path().join("full");
    run_bench(&cfg, &full, false);

    let part = dir.path().join("part");
    run_bench(&cfg, &part, false);
    let jsonl = std::fs::read_to_string(part.join("runs.jsonl")).unwrap();
    let lines: Vec<&str> = jsonl.lines().collect();
    let kept = &lines[..lines.len() / 2];
    let cut = &lines[lines.len() / 2][..40];
    std::fs::write(
        part.join("runs.jsonl"),
        format!("{}\n{cut}", kept.join("\n")),
    )
    .unwrap();
    std::fs::remove_file(part.join("summary.csv")).unwrap();

    run_bench(&cfg, &part, true);
    let after = std::fs::read_to_string(part.join("runs.jsonl")).unwrap();
    let after: Vec<&str> = after.lines().collect();
    assert_eq!(after.len(), lines.len());
    // The first half is byte for byte what was kept (same wall times: not re-run).
    assert_eq!(&after[..kept.len()], kept);
    assert_eq!(timeless_summary(&part), timeless_summary(&full));
}

#[test]
fn resume_refuses_another_config() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = config(dir.path(), &CONFIG.replace("dim = 0\n", ""));
    let out = dir.path().join("out");
    run_bench(&cfg, &out, false);
    let cfg = config(
        dir.path(),
        &CONFIG
            .replace("dim = 0\n", "")
            .replace("runs = 6", "runs = 7"),
    );
    let o = tmdopt(&[
        "bench",
        "--config",
        &cfg,
        "--out",
        out.to_str().unwrap(),
        "--resume",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("another config"));
}

#[test]
fn bad_bench_configs_exit_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let base = CONFIG.replace("dim = 0\n", "");
    let empty_opt = "optimizer = []\n".to_string() + base.split("[[optimizer]]").next().unwrap();
    let cases = [
        (empty_opt, "optimizer: the list is empty"),
        (
            base.replace("runs = 6", "runs = 0"),
            "runs: must be at least 1, got 0",
        ),
        (
            base.replace("label = \"woa-big\"", "label = \"woa\""),
            "optimizer[1].label: \"woa\" is used twice",
        ),
        (
            base.replace("name = \"f9\"", "name = \"f99\""),
            "problem[1].name: unknown problem \"f99\"",
        ),
        (
            base.replace("reference = \"woa\"", "reference = \"whale\""),
            "reference: \"whale\"",
        ),
        (
            base.replace("names = [\"f1\", \"f16\"]", "names = [\"f1\", \"f1\"]"),
            "\"f1\" is used twice",
        ),
        (
            base.replace("population = 40", "population = 0"),
            "optimizer[1].population: must be at least 2, got 0",
        ),
    ];
    for (text, needle) in cases {
        assert!(text != base, "{needle}: the case changes the config");
        let cfg = config(dir.path(), &text);
        let o = tmdopt(&[
            "bench",
            "--config",
            &cfg,
            "--out",
            dir.path().join("o").to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{needle}: {err}");
        assert!(err.contains(needle), "{needle}: {err}");
    }
}

fn bench_with(cfg: &str, out: &Path, flags: &[&str]) -> std::process::Output {
    let mut args = vec!["bench", "--config", cfg, "--out", out.to_str().unwrap()];
    args.extend_from_slice(flags);
    tmdopt(&args)
}

/// A folder holding another bench's results is refused (nothing touched) unless
/// `--force`, which removes them and starts afresh.
#[test]
fn another_benchs_folder_is_refused_unless_force() {
    let dir = tempfile::tempdir().unwrap();
    let base = CONFIG.replace("dim = 0\n", "");
    let cfg = config(dir.path(), &base);
    let out = dir.path().join("out");
    run_bench(&cfg, &out, false);
    let before = std::fs::read_to_string(out.join("runs.jsonl")).unwrap();

    // The second bench drops the rastrigin-5 problem and has one run more.
    let other = base.replace("runs = 6", "runs = 7").replace(
        "[[problem]]\nname = \"f9\"\nlabel = \"rastrigin-5\"\ndim = 5\n",
        "",
    );
    assert_ne!(other, base);
    let cfg2 = dir.path().join("other.toml");
    std::fs::write(&cfg2, &other).unwrap();
    let cfg2 = cfg2.to_str().unwrap();
    let o = bench_with(cfg2, &out, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    for needle in [
        "--out:",
        out.to_str().unwrap(),
        "another config",
        "bench-config.json",
        "--force",
    ] {
        assert!(err.contains(needle), "{needle}: {err}");
    }
    assert_eq!(
        std::fs::read_to_string(out.join("runs.jsonl")).unwrap(),
        before
    );

    let o = bench_with(cfg2, &out, &["--resume"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--resume") && err.contains("--force"), "{err}");

    let o = bench_with(cfg2, &out, &["--force"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let runs = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert_eq!(runs.lines().count(), 1 + 2 * 3 * 7);
    assert!(out.join("convergence_f1.svg").exists());
    assert!(
        !out.join("convergence_rastrigin-5.svg").exists(),
        "the old bench's figures are removed"
    );
    // The folder now holds the second bench: the first is refused in its turn.
    let o = bench_with(&cfg, &out, &[]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn records_without_a_config_record_count_as_another_bench() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = config(dir.path(), &CONFIG.replace("dim = 0\n", ""));
    let out = dir.path().join("out");
    run_bench(&cfg, &out, false);
    std::fs::remove_file(out.join("bench-config.json")).unwrap();
    for flags in [&[][..], &["--resume"][..]] {
        let o = bench_with(&cfg, &out, flags);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flags:?}: {err}");
        assert!(err.contains("config is unknown"), "{flags:?}: {err}");
    }
    let o = bench_with(&cfg, &out, &["--force"]);
    assert!(o.status.success());
}

/// The same config again is refused too unless `--resume` or `--force` (finished runs
/// are never lost to a forgotten flag); `--force` starts afresh; `--resume` and
/// `--force` together are refused.
#[test]
fn the_same_bench_again_needs_resume_or_force() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = config(dir.path(), &CONFIG.replace("dim = 0\n", ""));
    let out = dir.path().join("out");
    run_bench(&cfg, &out, false);
    let before = std::fs::read_to_string(out.join("runs.jsonl")).unwrap();
    let o = bench_with(&cfg, &out, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    for needle in [
        "--out:",
        out.to_str().unwrap(),
        "54 runs of this bench",
        "--resume",
        "--force",
    ] {
        assert!(err.contains(needle), "{needle}: {err}");
    }
    assert_eq!(
        std::fs::read_to_string(out.join("runs.jsonl")).unwrap(),
        before
    );
    let o = bench_with(&cfg, &out, &["--force"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("54 runs (54 new)"));
    let o = bench_with(&cfg, &out, &["--resume", "--force"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--force"));
}

#[test]
fn bench_help_says_what_happens_to_the_folder() {
    let o = tmdopt(&["bench", "--help"]);
    let help = String::from_utf8_lossy(&o.stdout);
    for needle in ["--force", "another bench", "bench-config.json", "--resume"] {
        assert!(help.contains(needle), "{needle}: {help}");
    }
}

/// One run per instance (COCO's convention): statistics are of the gap f − f_opt (the
/// instances' optima differ by tens, the gaps are below 1e-8), and two optimisers that
/// both solve every instance are tied by the rank test rather than ranked on residues
/// below the tolerance (on f6 in 5-D cma-es ends at ~3e-14, L-SHADE at exactly 0, which
/// without the tie the rank test calls `better`, p < 0.05).
#[test]
fn per_run_instances_compare_gaps_and_tie_solved_runs() {
    let (h, rows) = bench_summary("runs = 15\nsuccess_tolerance = 1e-8\n[budget]\nmax_evaluations_per_dim = 4000\n[[problem]]\nname = \"bbob-f6\"\ndims = [5]\ninstances = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15]\n[[optimizer]]\nname = \"cma-es\"\n[[optimizer]]\nname = \"lshade\"\n");
    let col = |r: &csv::StringRecord, name: &str| {
        r[h.iter().position(|c| c == name).unwrap()].to_string()
    };
    assert_eq!(rows.len(), 2);
    for r in &rows {
        assert_eq!(col(r, "problem"), "bbob-f6-5d");
        assert!(col(r, "worst").parse::<f64>().unwrap() <= 1e-8, "{r:?}");
        assert_eq!(col(r, "success_rate"), "1.0");
    }
    assert_eq!(col(&rows[1], "vs_reference"), "no significant difference");
}

/// Without a known optimum, runs that agree with the best final to `success_tolerance`
/// are tied: on the building TMD problem CMA-ES and L-SHADE both end at the optimum to
/// ~1e-12 mm, which the rank test once called a significant difference (p ~ 3e-5).
#[test]
fn runs_that_agree_to_the_tolerance_are_tied_without_a_known_optimum() {
    let (h, rows) = bench_summary("runs = 6\n[budget]\nmax_evaluations = 1500\n[[problem]]\nname = \"building-tmd\"\n[[optimizer]]\nname = \"cma-es\"\n[[optimizer]]\nname = \"lshade\"\n[[optimizer]]\nname = \"random\"\n");
    let col = |r: &csv::StringRecord, name: &str| {
        r[h.iter().position(|c| c == name).unwrap()].to_string()
    };
    let (best, worst) = (
        col(&rows[0], "best").parse::<f64>().unwrap(),
        col(&rows[1], "worst").parse::<f64>().unwrap(),
    );
    assert!((worst - best).abs() < 1e-4, "{best} {worst}");
    assert_eq!(col(&rows[1], "vs_reference"), "no significant difference");
    // Random search is still told apart: its finals are 1e-2 mm off.
    assert_eq!(col(&rows[2], "vs_reference"), "worse");
}

/// A tmdopt-rw member is solved within 0.1 % of its best-known value (it has no known
/// optimum): CMA-ES reaches it on the 2-variable building in 300 evaluations, random
/// search does not on the 26-variable road bridge.
#[test]
fn rw_members_are_solved_near_their_best_known_values() {
    let (h, rows) = bench_summary("runs = 2\n[budget]\nmax_evaluations = 300\n[[problem]]\nnames = [\"rw-building-1\", \"rw-road-13tmd\"]\n[[optimizer]]\nname = \"cma-es\"\n[[optimizer]]\nname = \"random\"\n");
    let col = |r: &csv::StringRecord, name: &str| {
        r[h.iter().position(|c| c == name).unwrap()].to_string()
    };
    let row = |p: &str, o: &str| {
        rows.iter()
            .find(|r| col(r, "problem") == p && col(r, "optimizer") == o)
            .unwrap()
    };
    assert_eq!(col(row("rw-building-1", "cma-es"), "success_rate"), "1.0");
    assert_eq!(col(row("rw-road-13tmd", "random"), "success_rate"), "0.0");
}

/// Runs a bench of `config` (TOML text) quietly in a temporary folder and returns the
/// header and rows of its summary.csv.
/// A multi-objective bench compares hypervolumes: the summary's `indicator` is
/// `hypervolume`, best ≥ median ≥ worst, every value below the true front's 0.8767 (ZDT1)
/// and 0.5433 (ZDT2) and above what a random front reaches; runs.csv has each run's
/// hypervolume; the figures are drawn. NSGA-II against itself with another η_c is the
/// rank test's comparison.
#[test]
fn multi_objective_benches_compare_hypervolumes() {
    let (header, rows) = bench_summary(
        "master_seed = 1\nruns = 3\n[budget]\nmax_evaluations = 2000\n[[problem]]\nnames = [\"zdt1\", \"zdt2\"]\ndim = 10\n[[optimizer]]\nname = \"nsga2\"\npopulation = 20\n[[optimizer]]\nname = \"nsga2\"\nlabel = \"eta15\"\npopulation = 20\neta_c = 15.0\n",
    );
    let col = |r: &csv::StringRecord, name: &str| -> String {
        r[header.iter().position(|h| h == name).unwrap()].to_string()
    };
    assert_eq!(rows.len(), 4);
    for r in &rows {
        assert_eq!(col(r, "indicator"), "hypervolume");
        let v = |k| col(r, k).parse::<f64>().unwrap();
        let exact = if col(r, "problem") == "zdt1" {
            0.8767
        } else {
            0.5433
        };
        assert!(
            v("best") >= v("median") && v("median") >= v("worst"),
            "{r:?}"
        );
        assert!(v("best") < exact && v("worst") > 0.5 * exact, "{r:?}");
    }
}

/// A multi-objective bench problem needs a multi-objective optimiser, no IOHprofiler
/// logs, and a reference point beyond the known front; `reference_point` is for such
/// problems only.
#[test]
fn multi_objective_bench_input_errors() {
    let dir = tempfile::tempdir().unwrap();
    let base = "runs = 1\n[budget]\nmax_evaluations = 100\n";
    for (text, needle) in [
        (
            "[[problem]]\nname = \"zdt1\"\n[[optimizer]]\nname = \"ga\"\n",
            "optimizer[0]: ga minimises one cost, but zdt1 has 2 objectives",
        ),
        (
            "ioh = true\n[[problem]]\nname = \"zdt1\"\n[[optimizer]]\nname = \"nsga2\"\n",
            "ioh: IOHprofiler logs are for one objective; problem[0] has 2",
        ),
        (
            "[[problem]]\nname = \"zdt1\"\nreference_point = [0.5, 1.1]\n[[optimizer]]\nname = \"nsga2\"\n",
            "problem[0].reference_point: [0.5, 1.1] is not dominated by the known front",
        ),
        (
            "[[problem]]\nname = \"f1\"\nreference_point = [1.0]\n[[optimizer]]\nname = \"nsga2\"\n",
            "problem[0].reference_point: only for a problem of several objectives",
        ),
    ] {
        let text = if let Some(rest) = text.strip_prefix("ioh = true\n") {
            format!("ioh = true\n{base}{rest}")
        } else {
            format!("{base}{text}")
        };
        let cfg = config(dir.path(), &text);
        let o = tmdopt(&["bench", "--config", &cfg, "--out", dir.path().join("o").to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(needle), "{stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    }
}

fn bench_summary(config: &str) -> (csv::StringRecord, Vec<csv::StringRecord>) {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("b.toml");
    std::fs::write(&cfg, config).unwrap();
    let out = dir.path().join("o");
    let o = tmdopt(&[
        "bench",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let mut rdr = csv::Reader::from_path(out.join("summary.csv")).unwrap();
    let rows = rdr.records().map(|r| r.unwrap()).collect();
    (rdr.headers().unwrap().clone(), rows)
}
