//! Ctrl-C and `--resume` through the binary: an interrupted run saves a checkpoint, exits
//! 130, and resumes to exactly the result of an uninterrupted run.

use std::process::{Command, Stdio};
use std::time::Duration;

const CONFIG: &str = "seed = 3\n[problem]\nname = \"bridge-tmd\"\nscenario = 2\n[optimizer]\nname = \"woa\"\npopulation = 20\n[budget]\nmax_iterations = 600\n";

mod common;

use common::command as bin;

fn strip(mut v: serde_json::Value) -> serde_json::Value {
    v.as_object_mut().unwrap().remove("wall_s");
    v
}

/// The TMD mass–d_max–stroke front of the paper bridge with NSGA-II: the archive, its
/// trace and hypervolume resume exactly too.
const FRONT: &str = "seed = 3\n[problem]\nname = \"bridge-tmd\"\nobjectives = [\"tmd-mass\", \"dynamic-max\", \"stroke\"]\nmass_bounds = [0.005, 0.1]\n[optimizer]\nname = \"nsga2\"\npopulation = 20\n[budget]\nmax_iterations = 300\n";

#[test]
fn interrupt_then_resume_gives_the_uninterrupted_result() {
    interrupt_then_resume(CONFIG);
}

#[test]
fn an_interrupted_front_resumes_to_the_uninterrupted_front() {
    interrupt_then_resume(FRONT);
}

fn interrupt_then_resume(config: &str) {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("c.toml");
    std::fs::write(&cfg, config).unwrap();
    let cfg = cfg.to_str().unwrap();
    let ck = dir.path().join("ck.json");
    let ck = ck.to_str().unwrap();

    let full = bin()
        .args(["run", "--config", cfg, "--json"])
        .output()
        .unwrap();
    assert!(full.status.success());
    let full: serde_json::Value = serde_json::from_slice(&full.stdout).unwrap();

    let child = bin()
        .args([
            "run",
            "--config",
            cfg,
            "--json",
            "--checkpoint",
            ck,
            "--checkpoint-every",
            "25",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(400));
    let _ = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status();
    let cut = child.wait_with_output().unwrap();
    let cut_json: serde_json::Value = serde_json::from_slice(&cut.stdout).unwrap();
    if cut.status.code() == Some(0) {
        // The machine finished before the signal: nothing was interrupted; the periodic
        // checkpoints still resume to the same result.
        assert_eq!(strip(cut_json.clone()), strip(full.clone()));
    } else {
        assert_eq!(
            cut.status.code(),
            Some(130),
            "{}",
            String::from_utf8_lossy(&cut.stderr)
        );
        assert_eq!(cut_json["termination"], "interrupted");
        assert!(String::from_utf8_lossy(&cut.stderr).contains("--resume"));
    }
    let resumed = bin()
        .args(["run", "--config", cfg, "--json", "--resume", ck])
        .output()
        .unwrap();
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    let resumed: serde_json::Value = serde_json::from_slice(&resumed.stdout).unwrap();
    assert_eq!(strip(resumed), strip(full));
}

#[test]
fn resume_checks_its_input() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("c.toml");
    std::fs::write(&cfg, CONFIG.replace("600", "30")).unwrap();
    let cfg = cfg.to_str().unwrap();
    let ck = dir.path().join("ck.json");
    let ck = ck.to_str().unwrap();
    let o = bin()
        .args([
            "run",
            "--config",
            cfg,
            "--checkpoint",
            ck,
            "--checkpoint-every",
            "10",
        ])
        .output()
        .unwrap();
    assert!(o.status.success());
    let o = bin()
        .args(["run", "--config", cfg, "--seed", "4", "--resume", ck])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("another config or seed"));
    let o = bin()
        .args(["run", "--config", cfg, "--resume", "no/such/ck.json"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let pso = dir.path().join("p.toml");
    std::fs::write(
        &pso,
        CONFIG.replace("\"woa\"", "\"pso\"").replace("600", "5"),
    )
    .unwrap();
    let o = bin()
        .args(["run", "--config", pso.to_str().unwrap(), "--checkpoint", ck])
        .output()
        .unwrap();
    // Every optimiser checkpoints now, the argmin-based ones too.
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::path::Path::new(ck).exists());
}

/// `--checkpoint-every 0` would never save: refused on one line before the run, with or
/// without `--checkpoint`.
#[test]
fn checkpoint_every_zero_is_an_input_error() {
    let dir = tempfile::tempdir().unwrap();
    let ck = dir.path().join("ck.json");
    let ck = ck.to_str().unwrap();
    let with = ["--checkpoint", ck, "--checkpoint-every", "0"];
    for flags in [&with[..], &with[2..]] {
        let mut args = vec!["run", "--config", "configs/woa-f1.toml"];
        args.extend_from_slice(flags);
        let o = bin().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flags:?}: {err}");
        assert_eq!(
            err.trim(),
            "error: --checkpoint-every: must be at least 1 (iterations between checkpoints), got 0"
        );
        assert!(o.stdout.is_empty());
    }
    assert!(!dir.path().join("ck.json").exists());
}
