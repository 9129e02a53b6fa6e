//! Sharded benches (`tmdopt bench --shard I/N`, `tmdopt bench merge`): three shards run as
//! three processes at once and merged give the unsharded bench's records, summary and
//! IOHprofiler logs; shards that do not make one bench are refused with one line.

use std::path::Path;
mod common;

use common::{assert_input_error, command, files_under, timeless_summary, tmdopt, write};

const CONFIG: &str = r#"
master_seed = 11
runs = 4
reference = "woa"
ioh = true
[budget]
max_evaluations = 400
[[problem]]
names = ["f1", "f9"]
dim = 4
[[optimizer]]
name = "woa"
population = 10
[[optimizer]]
name = "random"
"#;

fn ok(args: &[&str]) {
    let o = tmdopt(args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// runs.jsonl as JSON values in file order, wall times removed.
fn timeless_records(dir: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(dir.join("runs.jsonl"))
        .unwrap()
        .lines()
        .map(|l| {
            let mut v: serde_json::Value = serde_json::from_str(l).unwrap();
            v.as_object_mut().unwrap().remove("wall_s");
            v
        })
        .collect()
}

/// Every file under `dir`, by relative path, with its text.
fn tree(dir: &Path) -> Vec<(std::path::PathBuf, String)> {
    files_under(dir)
        .into_iter()
        .map(|f| {
            let text = std::fs::read_to_string(dir.join(&f)).unwrap();
            (f, text)
        })
        .collect()
}

fn run_shards(cfg: &str, out: &Path, count: usize) {
    let children: Vec<_> = (0..count)
        .map(|i| {
            command()
                .args(["bench", "--config", cfg, "--out", out.to_str().unwrap()])
                .args(["--shard", &format!("{i}/{count}")])
                .output()
        })
        .collect();
    for c in children {
        let o = c.unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
}

#[test]
fn three_shards_merged_equal_the_unsharded_bench() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(dir.path(), "bench.toml", CONFIG);
    let full = dir.path().join("full");
    ok(&["bench", "--config", &cfg, "--out", full.to_str().unwrap()]);

    // Three processes at once into one folder, as a job array on a shared filesystem.
    let sharded = dir.path().join("sharded");
    let spawned: Vec<_> = (0..3)
        .map(|i| {
            command()
                .args([
                    "bench",
                    "--config",
                    &cfg,
                    "--out",
                    sharded.to_str().unwrap(),
                ])
                .args(["--shard", &format!("{i}/3")])
                .spawn()
                .unwrap()
        })
        .collect();
    for mut c in spawned {
        assert!(c.wait().unwrap().success());
    }
    // Cells 0, 3, 6, ... are shard 0's: 16 cells give 6, 5 and 5.
    let sizes: Vec<usize> = (0..3)
        .map(|i| timeless_records(&sharded.join(format!("shard-{i}-of-3"))).len())
        .collect();
    assert_eq!(sizes, [6, 5, 5]);
    assert!(
        !sharded.join("runs.jsonl").exists(),
        "a shard wrote outside its folder"
    );

    ok(&["bench", "merge", "--out", sharded.to_str().unwrap()]);
    let mut want = timeless_records(&full);
    let key = |v: &serde_json::Value| {
        (
            v["problem"].as_str().unwrap().to_string(),
            v["label"].as_str().unwrap().to_string(),
            v["run"].as_u64().unwrap(),
        )
    };
    want.sort_by_key(key);
    let got = timeless_records(&sharded);
    assert_eq!(got.len(), 16);
    // The merged records are in config order, the unsharded bench's in finishing order.
    let mut sorted = got.clone();
    sorted.sort_by_key(key);
    assert!(
        sorted == want,
        "the merged records differ from the unsharded bench's"
    );
    // ... in config order: problems, then optimisers, then runs, as the config lists them.
    let order: Vec<(String, String, u64)> = got.iter().map(key).collect();
    let mut config_order = Vec::new();
    for p in ["f1", "f9"] {
        for o in ["woa", "random"] {
            for run in 0..4 {
                config_order.push((p.to_string(), o.to_string(), run));
            }
        }
    }
    assert_eq!(order, config_order);
    assert_eq!(timeless_summary(&sharded), timeless_summary(&full));
    assert_eq!(tree(&sharded.join("ioh")), tree(&full.join("ioh")));
    for f in [
        "runs.csv",
        "summary.md",
        "convergence_f9.svg",
        "final_f1.svg",
    ] {
        assert!(sharded.join(f).is_file(), "{f}");
    }
    // Merging again, from the shard folders named one by one, gives the same.
    let merged2 = dir.path().join("merged2");
    let shards: Vec<String> = (0..3)
        .map(|i| {
            sharded
                .join(format!("shard-{i}-of-3"))
                .display()
                .to_string()
        })
        .collect();
    let mut args = vec!["bench", "merge", "--out", merged2.to_str().unwrap()];
    args.extend(shards.iter().map(String::as_str));
    ok(&args);
    assert!(timeless_records(&merged2) == got);
    // Merging into the same folder again (it now holds the merged bench, its figures and
    // IOH logs) gives the same; folders that only look like shards are not read.
    std::fs::create_dir(sharded.join("shard-old")).unwrap();
    std::fs::create_dir(sharded.join("notes-of-runs")).unwrap();
    ok(&["bench", "merge", "--out", sharded.to_str().unwrap()]);
    assert!(timeless_records(&sharded) == got);
}

#[test]
fn a_shard_resumes_on_its_own() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(dir.path(), "bench.toml", CONFIG);
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    ok(&["bench", "--config", &cfg, "--out", o, "--shard", "1/2"]);
    let shard = out.join("shard-1-of-2");
    let lines: Vec<String> = std::fs::read_to_string(shard.join("runs.jsonl"))
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    std::fs::write(shard.join("runs.jsonl"), lines[..3].join("\n") + "\n").unwrap();
    // Without --resume the shard's runs are protected; a merge names what is missing.
    assert_input_error(
        &["bench", "--config", &cfg, "--out", o, "--shard", "1/2"],
        &["--resume"],
    );
    ok(&["bench", "--config", &cfg, "--out", o, "--shard", "0/2"]);
    assert_input_error(
        &["bench", "merge", "--out", o],
        &[
            "5 of 16 cells are missing",
            "f1 / random run 3",
            "unfinished shards: 1/2",
        ],
    );
    ok(&[
        "bench", "--config", &cfg, "--out", o, "--shard", "1/2", "--resume",
    ]);
    let after = std::fs::read_to_string(shard.join("runs.jsonl")).unwrap();
    assert_eq!(after.lines().count(), lines.len());
    assert_eq!(after.lines().take(3).collect::<Vec<_>>(), lines[..3]);
    ok(&["bench", "merge", "--out", o]);
}

/// `bench merge --out OUT DIRS...` fails as bad input must, saying every needle.
fn refused_merge(out: &Path, dirs: &[&Path], needles: &[&str]) {
    let mut args = vec!["bench".to_string(), "merge".into(), "--out".into()];
    args.push(out.display().to_string());
    args.extend(dirs.iter().map(|d| d.display().to_string()));
    assert_input_error(
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        needles,
    );
}

#[test]
fn shards_that_are_not_one_bench_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(dir.path(), "bench.toml", CONFIG);
    let other = write(
        dir.path(),
        "other.toml",
        &CONFIG.replace("runs = 4", "runs = 2"),
    );
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    for bad in ["3/3", "0/0", "1", "x/2"] {
        assert_input_error(
            &["bench", "--config", &cfg, "--out", o, "--shard", bad],
            &["--shard", bad],
        );
    }
    run_shards(&cfg, &out, 3);
    std::fs::remove_dir_all(out.join("shard-1-of-3")).unwrap();
    assert_input_error(&["bench", "merge", "--out", o], &["missing shard 1/3"]);

    // A shard of another config.
    let mixed = dir.path().join("mixed");
    run_shards(&other, &mixed, 3);
    let a = out.join("shard-0-of-3");
    let b = mixed.join("shard-1-of-3");
    let c = out.join("shard-2-of-3");
    let m = dir.path().join("m");
    refused_merge(
        &m,
        &[&a, &b, &c],
        &["shard 1/3 is of another config", "hash"],
    );
    // The same shard twice: its cells are doubled.
    refused_merge(
        &m,
        &[&a, &a, &c],
        &["held more than once", "f1 / woa run 0"],
    );
    // Not a shard at all.
    refused_merge(&m, &[dir.path()], &["holds no shard"]);
    // A merge into a folder holding another bench.
    let full = dir.path().join("full");
    ok(&["bench", "--config", &other, "--out", full.to_str().unwrap()]);
    let whole = dir.path().join("whole");
    run_shards(&cfg, &whole, 3);
    refused_merge(&full, &[&whole], &["another bench"]);
}

/// A stand-in for `sbatch` that runs what it is given at once, in submission order: the
/// array's tasks one by one with `SLURM_ARRAY_TASK_ID` set, a `--wrap` command through
/// the shell. It refuses a merge that does not depend on the array job.
const FAKE_SBATCH: &str = r#"#!/bin/bash
set -eu
array= wrap= dep=
while [ $# -gt 0 ]; do
    case $1 in
        --array=*) array=${1#--array=} ;;
        --wrap=*) wrap=${1#--wrap=} ;;
        --dependency=*) dep=${1#--dependency=} ;;
        --*) ;;
        *) break ;;
    esac
    shift
done
id=$(( $(cat "$FAKE_DIR/jobs" 2>/dev/null || echo 100) + 1 ))
echo $id > "$FAKE_DIR/jobs"
if [ -n "$array" ]; then
    for i in $(seq ${array%-*} ${array#*-}); do
        SLURM_ARRAY_TASK_ID=$i SLURM_CPUS_PER_TASK=1 bash "$@" > "$FAKE_DIR/task-$i.log" 2>&1
    done
    echo $id > "$FAKE_DIR/array"
else
    [ "$dep" = "afterok:$(cat "$FAKE_DIR/array")" ] || { echo "merge without the array dependency: $dep" >&2; exit 1; }
    bash -c "$wrap" > "$FAKE_DIR/merge.log" 2>&1
fi
echo "$id;cluster"
"#;

#[test]
fn the_slurm_script_submits_an_array_and_a_merge_that_match_the_unsharded_bench() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(dir.path(), "bench.toml", CONFIG);
    let bin = dir.path().join("bin");
    std::fs::create_dir(&bin).unwrap();
    let sbatch = write(&bin, "sbatch", FAKE_SBATCH);
    std::process::Command::new("chmod")
        .args(["+x", &sbatch])
        .status()
        .unwrap();
    let out = dir.path().join("out");
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap());
    let o = std::process::Command::new("bash")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .arg("examples/slurm/bench-array.sh")
        .args([&cfg, out.to_str().unwrap(), "3"])
        .env("PATH", path)
        .env("TMDOPT", env!("CARGO_BIN_EXE_tmdopt"))
        .env("FAKE_DIR", dir.path())
        .output()
        .unwrap();
    let logs: String = ["task-0.log", "task-2.log", "merge.log"]
        .iter()
        .map(|f| std::fs::read_to_string(dir.path().join(f)).unwrap_or_default())
        .collect();
    assert!(
        o.status.success(),
        "{}{logs}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stdout)
        .contains("submitted array job 101 (3 shards) and merge job 102"));
    let full = dir.path().join("full");
    ok(&["bench", "--config", &cfg, "--out", full.to_str().unwrap()]);
    assert_eq!(timeless_summary(&out), timeless_summary(&full));
    // Bad input is refused before anything is submitted.
    let o = std::process::Command::new("bash")
        .arg(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/examples/slurm/bench-array.sh"
        ))
        .args([&cfg, out.to_str().unwrap(), "0"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

/// HTCondor's part, read as DAGMan would: bench.dag's VARS substituted into bench.sub's
/// `arguments` for every `$(Process)` of its `queue`, then merge.sub's.
#[test]
fn the_htcondor_files_run_every_shard_then_the_merge() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(dir.path(), "bench.toml", CONFIG);
    let out = dir.path().join("out");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/htcondor");
    let read = |f: &str| std::fs::read_to_string(root.join(f)).unwrap();
    let dag = read("bench.dag");
    assert!(dag.contains("PARENT shards CHILD merge"));
    let mut vars = std::collections::HashMap::new();
    vars.insert("config", cfg.clone());
    vars.insert("out", out.display().to_string());
    vars.insert("shards", "3".to_string());
    assert!(dag.contains("VARS shards config=") && dag.contains(" shards=\""));
    let value = |sub: &str, key: &str| -> String {
        sub.lines()
            .find_map(|l| {
                let (k, v) = l.split_once('=')?;
                (k.trim() == key).then(|| v.trim().trim_matches('"').to_string())
            })
            .unwrap()
    };
    let expand = |s: &str, process: usize| {
        let mut s = s.replace("$(Process)", &process.to_string());
        for (k, v) in &vars {
            s = s.replace(&format!("$({k})"), v);
        }
        s
    };
    let bench = read("bench.sub");
    assert_eq!(expand(bench.lines().last().unwrap(), 0), "queue 3");
    for process in 0..3 {
        let args = expand(&value(&bench, "arguments"), process);
        ok(&args.split(' ').collect::<Vec<_>>());
    }
    let merge = read("merge.sub");
    ok(&expand(&value(&merge, "arguments"), 0)
        .split(' ')
        .collect::<Vec<_>>());
    let full = dir.path().join("full");
    ok(&["bench", "--config", &cfg, "--out", full.to_str().unwrap()]);
    assert_eq!(timeless_summary(&out), timeless_summary(&full));
}
