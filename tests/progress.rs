//! Progress without a terminal (the tests' standard error is a pipe): plain lines every
//! `TMDOPT_PROGRESS_INTERVAL_S` seconds (10 by default), none with `--quiet`, never on
//! standard output.

mod common;

use std::process::Output;

/// `tmdopt ARGS` with the progress interval set to `interval` seconds (unset: `None`).
fn with_interval(args: &[&str], interval: Option<&str>) -> Output {
    let mut c = common::command();
    c.args(args).env_remove("TMDOPT_PROGRESS_INTERVAL_S");
    if let Some(s) = interval {
        c.env("TMDOPT_PROGRESS_INTERVAL_S", s);
    }
    c.output().expect("binary runs")
}

fn stderr_lines(o: &Output) -> Vec<String> {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stderr)
        .lines()
        .map(String::from)
        .collect()
}

const RUN: [&str; 4] = ["run", "--config", "configs/pso-f9.toml", "--json"];

/// Interval 0: a line after every iteration, then a last one; standard output is still
/// exactly the JSON.
#[test]
fn a_run_prints_plain_progress_lines() {
    let o = with_interval(&RUN, Some("0"));
    let lines = stderr_lines(&o);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is the JSON");
    let iterations = v["iterations"].as_u64().unwrap();
    assert!(iterations > 100, "{iterations}");
    // One line per completed iteration plus the one after the initial swarm, and the
    // last line.
    assert!(lines.len() as u64 >= iterations, "{}", lines.len());
    assert!(
        lines[0].starts_with("pso on f9: iteration ") && lines[0].contains("/10000 evaluations"),
        "{}",
        lines[0]
    );
    assert!(lines[0].contains(" elapsed"), "{}", lines[0]);
    assert!(lines[0].contains(" left"), "{}", lines[0]);
    assert!(!lines.iter().any(|l| l.contains("0 s left")), "{lines:?}");
    let last = lines.last().unwrap();
    assert!(
        last.starts_with(&format!(
            "pso on f9: done, iteration {iterations}, 10000/10000"
        )),
        "{last}"
    );
    assert!(!lines.iter().any(|l| l.contains('\r') || l.contains('\x1b')));
}

#[test]
fn quiet_silences_progress() {
    let mut args = RUN.to_vec();
    args.push("--quiet");
    assert!(stderr_lines(&with_interval(&args, Some("0"))).is_empty());
    let dir = tempfile::tempdir().unwrap();
    let (cfg, out) = small_bench(dir.path());
    let o = with_interval(&["bench", "--config", &cfg, "--out", &out, "-q"], Some("0"));
    // Only the closing summary line of the bench remains.
    let lines = stderr_lines(&o);
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(lines[0].starts_with("bench: 6 runs (6 new) written to "));
}

/// A bench config of 6 runs in `dir`, and an output folder: (config, out).
fn small_bench(dir: &std::path::Path) -> (String, String) {
    let cfg = dir.join("b.toml");
    std::fs::write(
        &cfg,
        "runs = 3\n[budget]\nmax_evaluations = 200\n[[problem]]\nname = \"f1\"\ndim = 2\n[[optimizer]]\nname = \"random\"\n[[optimizer]]\nname = \"woa\"\n",
    )
    .unwrap();
    let out = dir.join("out");
    (
        cfg.to_str().unwrap().to_string(),
        out.to_str().unwrap().to_string(),
    )
}

/// The default interval is 10 s: a run of a fraction of a second prints nothing.
#[test]
fn a_short_run_prints_no_progress_by_default() {
    assert!(stderr_lines(&with_interval(&RUN, None)).is_empty());
}

#[test]
fn a_bench_counts_its_runs() {
    let dir = tempfile::tempdir().unwrap();
    let (cfg, out) = small_bench(dir.path());
    let o = with_interval(&["bench", "--config", &cfg, "--out", &out], Some("0"));
    let lines = stderr_lines(&o);
    for k in 1..=6 {
        assert!(
            lines
                .iter()
                .any(|l| l.starts_with(&format!("bench: {k}/6 runs, "))),
            "{k}: {lines:?}"
        );
    }
    let done = format!("bench: 6 runs (6 new) written to {out}");
    assert_eq!(lines.last(), Some(&done), "{lines:?}");
}

#[test]
fn a_bad_interval_is_an_input_error() {
    let o = with_interval(&RUN, Some("soon"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(
        err.trim(),
        "error: TMDOPT_PROGRESS_INTERVAL_S: expected a number of seconds >= 0, got \"soon\""
    );
}
