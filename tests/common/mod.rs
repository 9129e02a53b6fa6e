//! Helpers shared by the end-to-end tests: running the binary from the repository root.

#![allow(dead_code)] // each test file uses the helpers it needs

use std::process::{Command, Output};

/// `tmdopt ARGS` run from the repository root (so `configs/...` resolves).
pub fn tmdopt(args: &[&str]) -> Output {
    command().args(args).output().expect("binary runs")
}

/// `tmdopt` as a command to configure further (environment, stdin), from the repository
/// root.
pub fn command() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_tmdopt"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

/// Writes `text` to `dir/name` and returns the path as a string (for an argument).
pub fn write(dir: &std::path::Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

/// The JSON `tmdopt ARGS` prints; panics with its stderr if it fails.
pub fn json(args: &[&str]) -> serde_json::Value {
    let o = tmdopt(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).unwrap()
}

/// `tmdopt ARGS` fails as bad input must: exit code 2, one line on stderr starting with
/// `error: `, no panic, every needle in it.
pub fn assert_input_error(args: &[&str], needles: &[&str]) {
    let o = tmdopt(args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.trim().lines().count(), 1, "{args:?}: one line: {err}");
    assert!(err.starts_with("error: "), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: {err:?} lacks {n:?}");
    }
}

/// A bench's summary.csv without its timing columns (`median_wall_s`,
/// `time_per_eval_us`): what two benches of the same config must agree on.
pub fn timeless_summary(dir: &std::path::Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(dir.join("summary.csv")).unwrap();
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let h = rdr.headers().unwrap().clone();
    let keep: Vec<usize> = (0..h.len())
        .filter(|&i| !["median_wall_s", "time_per_eval_us"].contains(&&h[i]))
        .collect();
    rdr.records()
        .map(|r| {
            keep.iter()
                .map(|&i| r.as_ref().unwrap()[i].to_string())
                .collect()
        })
        .collect()
}

/// Every file under `root`, by path relative to it, sorted.
pub fn files_under(root: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(root).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}
