//! `mpirun -n P tmdopt ...` (cargo feature `mpi`; `.ci/run` installs OpenMPI and runs
//! these with `cargo test --release --features mpi --test mpi`).
//!
//! The invariant under test: spreading the evaluations over ranks changes nothing. Rank
//! 0 owns every random draw and gathers results in index order, so a run on 2 or 3
//! ranks is bit-identical to the same run in one process (all of `run --json` but the
//! wall time), for a test function, for the robust bridge whose sample is redrawn every
//! iteration (design × member pairs spread over the ranks), and for a front; a bench's
//! records are the same whichever rank ran each cell. A rank killed mid-run ends the
//! job with the launcher's error and the last checkpoint intact, which resumes under
//! another number of ranks to the uninterrupted result. 3 ranks on this 2-core machine
//! are oversubscribed on purpose: the results may not depend on scheduling.
#![cfg(feature = "mpi")]

use std::path::Path;
use std::process::{Command, Output, Stdio};

mod common;

use common::{command, write};

fn mpirun(ranks: usize) -> Command {
    let mut c = Command::new("mpirun");
    c.args([
        "--allow-run-as-root",
        "--oversubscribe",
        "-n",
        &ranks.to_string(),
    ])
    .arg(env!("CARGO_BIN_EXE_tmdopt"))
    .current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

fn ok(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

fn timeless(mut v: serde_json::Value) -> serde_json::Value {
    v.as_object_mut().unwrap().remove("wall_s");
    v
}

/// `run --config CFG --json` in one process and on 2 and 3 ranks: identical.
fn same_on_every_rank_count(cfg: &str) {
    let one = timeless(ok(&command()
        .args(["run", "--config", cfg, "--json"])
        .output()
        .unwrap()));
    for ranks in [2, 3] {
        let o = mpirun(ranks)
            .args(["run", "--config", cfg, "--json"])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(err.contains(&format!("mpi: {ranks} ranks")), "{err}");
        let many = timeless(ok(&o));
        assert!(
            many == one,
            "{ranks} ranks differ from one process on {cfg}"
        );
    }
}

#[test]
fn a_test_function_run_is_bit_identical_on_2_and_3_ranks() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(
        dir.path(),
        "f9.toml",
        "seed = 5\n[problem]\nname = \"f9\"\ndim = 10\n[optimizer]\nname = \"cma-es\"\nrestarts = \"ipop\"\n[budget]\nmax_evaluations = 4000\n",
    );
    same_on_every_rank_count(&cfg);
}

#[test]
fn the_robust_bridge_with_a_redrawn_sample_is_bit_identical_on_2_and_3_ranks() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper-robust.toml"),
    )
    .unwrap()
    .replace("samples = 50", "samples = 5\nrefresh = true")
    .replace("population = 100", "population = 7")
    .replace("max_iterations = 200", "max_iterations = 3");
    same_on_every_rank_count(&write(dir.path(), "robust.toml", &text));
}

/// A constrained cost (rw-road-stroke: the stroke limit, CMA-ES's augmented Lagrangian)
/// and a placed TMD on a building (an integer floor, CMA-ES with margin): the constraint
/// values and the integer variable cross the wire, and the results are one process's.
#[test]
fn constrained_and_placed_problems_are_bit_identical_on_2_and_3_ranks() {
    let dir = tempfile::tempdir().unwrap();
    let stroke = write(
        dir.path(),
        "stroke.toml",
        "seed = 4\n[problem]\nname = \"rw-road-stroke\"\n[optimizer]\nname = \"cma-es\"\n[budget]\nmax_evaluations = 200\n",
    );
    same_on_every_rank_count(&stroke);
    let placed = write(
        dir.path(),
        "placed.toml",
        "seed = 6\n[problem]\nname = \"building-tmd\"\n[[problem.tmd]]\nfloor = { from = 5, to = 10 }\nmass = 41550.0\nk_bounds = [0.0, 2e6]\nc_bounds = [0.0, 2e5]\n[optimizer]\nname = \"cma-es\"\n[budget]\nmax_evaluations = 300\n",
    );
    same_on_every_rank_count(&placed);
}

#[test]
fn a_front_is_identical_on_2_and_3_ranks() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(
        dir.path(),
        "zdt1.toml",
        "seed = 2\n[problem]\nname = \"zdt1\"\ndim = 10\n[optimizer]\nname = \"nsga2\"\npopulation = 40\n[budget]\nmax_evaluations = 2000\n",
    );
    same_on_every_rank_count(&cfg);
}

/// runs.jsonl as values sorted by cell, wall times removed.
fn records(dir: &Path) -> Vec<serde_json::Value> {
    let mut v: Vec<serde_json::Value> = std::fs::read_to_string(dir.join("runs.jsonl"))
        .unwrap()
        .lines()
        .map(|l| timeless(serde_json::from_str(l).unwrap()))
        .collect();
    v.sort_by_key(|r| {
        (
            r["problem"].as_str().unwrap().to_string(),
            r["label"].as_str().unwrap().to_string(),
            r["run"].as_u64().unwrap(),
        )
    });
    v
}

#[test]
fn a_bench_on_3_ranks_has_the_records_of_one_process() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(
        dir.path(),
        "bench.toml",
        "master_seed = 4\nruns = 3\nioh = true\n[budget]\nmax_evaluations = 300\n[[problem]]\nnames = [\"f1\", \"f9\"]\ndim = 3\n[[optimizer]]\nname = \"woa\"\npopulation = 10\n[[optimizer]]\nname = \"de\"\n",
    );
    let one = dir.path().join("one");
    let o = command()
        .args(["bench", "--config", &cfg, "--out", one.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let many = dir.path().join("many");
    let o = mpirun(3)
        .args(["bench", "--config", &cfg, "--out", many.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{err}");
    assert!(err.contains("mpi: 3 ranks; rank 0 ran"), "{err}");
    let (a, b) = (records(&one), records(&many));
    assert_eq!(b.len(), 12);
    assert!(a == b, "the records of 3 ranks differ from one process's");
    let summary = |d: &Path| {
        let t = std::fs::read_to_string(d.join("summary.csv")).unwrap();
        t.lines()
            .map(|l| l.split(',').take(10).collect::<Vec<_>>().join(","))
            .collect::<Vec<_>>()
    };
    assert_eq!(summary(&one), summary(&many));
    // One writer: every run once in runs.jsonl.
    let lines = std::fs::read_to_string(many.join("runs.jsonl")).unwrap();
    assert_eq!(lines.lines().count(), 12);
}

/// The PID of rank `rank` of the job whose command line contains `needle`.
fn rank_pid(rank: usize, needle: &str) -> Option<u32> {
    for e in std::fs::read_dir("/proc").ok()?.flatten() {
        let Ok(pid) = e.file_name().to_string_lossy().parse::<u32>() else {
            continue;
        };
        let cmdline = std::fs::read(format!("/proc/{pid}/cmdline")).unwrap_or_default();
        let environ = std::fs::read(format!("/proc/{pid}/environ")).unwrap_or_default();
        let has = |bytes: &[u8], s: &str| {
            bytes
                .split(|b| *b == 0)
                .any(|w| String::from_utf8_lossy(w).contains(s))
        };
        if has(&cmdline, needle)
            && !has(&cmdline, "mpirun")
            && has(&environ, &format!("OMPI_COMM_WORLD_RANK={rank}"))
        {
            return Some(pid);
        }
    }
    None
}

#[test]
fn a_dead_rank_ends_the_run_and_the_checkpoint_resumes_on_another_rank_count() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(
        dir.path(),
        "ck.toml",
        "seed = 3\n[problem]\nname = \"bridge-tmd\"\nscenario = 2\n[optimizer]\nname = \"woa\"\npopulation = 20\n[budget]\nmax_iterations = 300\n",
    );
    let ck = dir.path().join("ck.json");
    let ck = ck.to_str().unwrap();
    let full = timeless(ok(&command()
        .args(["run", "--config", &cfg, "--json"])
        .output()
        .unwrap()));
    let child = mpirun(2)
        .args(["run", "--config", &cfg, "--json", "--checkpoint", ck])
        .args(["--checkpoint-every", "1"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for a checkpoint, then kill rank 1 (not rank 0, which writes them).
    let start = std::time::Instant::now();
    while !Path::new(ck).exists() && start.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let victim = rank_pid(1, ck);
    if let Some(pid) = victim {
        let _ = Command::new("kill").args(["-9", &pid.to_string()]).status();
    }
    let cut = child.wait_with_output().unwrap();
    if victim.is_some() && !cut.status.success() {
        let err = String::from_utf8_lossy(&cut.stderr);
        assert!(err.contains("rank 1"), "{err}");
    }
    // Whatever was killed when, the checkpoint on disk is whole and resumes on 3 ranks.
    let text = std::fs::read_to_string(ck).unwrap();
    let _: serde_json::Value = serde_json::from_str(&text).unwrap();
    let resumed = timeless(ok(&mpirun(3)
        .args(["run", "--config", &cfg, "--json", "--resume", ck])
        .output()
        .unwrap()));
    assert!(
        resumed == full,
        "the resumed run differs from the uninterrupted one"
    );
}

#[test]
fn bad_input_under_mpirun_is_one_error_from_rank_0() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(
        dir.path(),
        "bad.toml",
        "seed = 1\n[problem]\nname = \"f9\"\n[optimizer]\nname = \"woa\"\npopulation = 30\n[budget]\nmax_evaluations = 10\n",
    );
    let o = mpirun(2).args(["run", "--config", &cfg]).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    // The job's exit code is rank 0's: the other ranks leave with 0, so that mpirun does
    // not abort rank 0 before it has written its message (a race seen in CI).
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.matches("error: ").count(), 1, "{err}");
    assert!(err.contains("optimizer.population"), "{err}");
}
