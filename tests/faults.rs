//! Faults a program meets in real use, through the binary: a reader that closes the pipe
//! (`| head -1`), a full disk on standard output, a checkpoint edited or damaged by hand,
//! and a run killed (SIGKILL, no chance to clean up) at random moments and resumed.
//! None of them may panic (exit 101), abort (134) or leave a result that no run produced.

use std::process::{Command, Stdio};
use std::time::Duration;

mod common;

use common::command as bin;

/// Commands that print to standard output, each in well under a second.
const PRINTERS: &[&[&str]] = &[
    &["list"],
    &["simulate"],
    &["simulate", "--json"],
    &[
        "simulate",
        "--config",
        "configs/simulate/two-span-hslm.toml",
    ],
    &[
        "simulate",
        "--config",
        "configs/simulate/building-sadek10.toml",
    ],
    &[
        "simulate",
        "--config",
        "configs/simulate/building-sadek10.toml",
        "--json",
    ],
    &["run", "--config", "configs/woa-f1.toml"],
    &["run", "--config", "configs/woa-f1.toml", "--json"],
    &["run", "--config", "configs/zdt1-nsga2.toml"],
    &["design"],
    &["design", "--json"],
    &[
        "assess",
        "--config",
        "configs/designs/paper-s1-optimum.toml",
    ],
];

/// A reader that has gone before the program writes (the read end of the pipe closed at
/// once, so the first write meets a closed pipe whatever the timing): the program ends
/// quietly with 0, as ripgrep does, and says nothing on stderr but warnings.
#[test]
fn a_closed_pipe_ends_the_program_quietly() {
    for args in PRINTERS {
        let mut child = bin()
            .args(*args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {err}");
        assert!(
            err.lines()
                .all(|l| l.starts_with("warning: ") || l.starts_with("dt = auto")),
            "{args:?}: {err}"
        );
    }
}

/// Standard output on a full disk (`> /dev/full`): one line naming the cause, exit code 1,
/// no panic.
#[test]
fn a_full_disk_on_stdout_is_one_error_line() {
    if !std::path::Path::new("/dev/full").exists() {
        println!("skipped: this system has no /dev/full");
        return;
    }
    for args in PRINTERS {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let o = bin().args(*args).stdout(full).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        let last = err.lines().last().unwrap_or_default();
        assert_eq!(
            last, "error: cannot write to standard output: no space left on device",
            "{args:?}: {err}"
        );
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

const CONFIG: &str = "seed = 3\n[problem]\nname = \"bridge-tmd\"\nscenario = 2\n[optimizer]\nname = \"woa\"\npopulation = 20\n[budget]\nmax_iterations = 300\n";

fn strip(mut v: serde_json::Value) -> serde_json::Value {
    v.as_object_mut().unwrap().remove("wall_s");
    v
}

/// A checkpoint whose result was edited (`"best_cost": -1.0`, the trick that made a
/// resumed run report a cost no design has) or whose optimiser state lost a byte is
/// refused on one line naming the checkpoint, exit code 2; the untouched file resumes.
#[test]
fn an_edited_or_damaged_checkpoint_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = common::write(dir.path(), "c.toml", &CONFIG.replace("300", "20"));
    let ck = dir.path().join("ck.json");
    let ck = ck.to_str().unwrap();
    let o = bin()
        .args(["run", "--config", &cfg, "--checkpoint", ck])
        .args(["--checkpoint-every", "10"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let good = std::fs::read_to_string(ck).unwrap();
    let at = good
        .find("\"best_cost\":")
        .expect("the checkpoint holds best_cost")
        + 12;
    let end = at + good[at..].find([',', '}']).unwrap();
    let edited = format!("{}-1.0{}", &good[..at], &good[end..]);
    let at = good
        .find("\"state\":\"")
        .expect("the checkpoint holds a state")
        + 30;
    let flip = if &good[at..at + 1] == "A" { "B" } else { "A" };
    let damaged = format!("{}{flip}{}", &good[..at], &good[at + 1..]);
    for (what, text) in [("edited", edited), ("damaged", damaged)] {
        let bad = common::write(dir.path(), &format!("{what}.json"), &text);
        common::assert_input_error(
            &["run", "--config", &cfg, "--resume", &bad],
            &[&bad, "does not match its checksum"],
        );
    }
    let o = bin()
        .args(["run", "--config", &cfg, "--json", "--resume", ck])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// SIGKILL at 20 moments drawn from a fixed seed (no handler runs, no file is closed):
/// each time the run resumes from whatever checkpoint is on disk, which must always be a
/// whole one (`--resume` verifies its checksum), and the result at the end is the
/// uninterrupted run's, bit for bit. The moments (100 to 400 ms) leave a loaded machine
/// (the other fault tests run beside this one) time to write a first checkpoint, and
/// most attempts must have resumed from one.
#[test]
fn a_run_killed_at_random_moments_resumes_to_the_uninterrupted_result() {
    let dir = tempfile::tempdir().unwrap();
    // About ten seconds uninterrupted: 20 kills between 100 and 400 ms all land.
    let cfg = common::write(dir.path(), "c.toml", &CONFIG.replace("300", "4000"));
    let ck = dir.path().join("ck.json");
    let ck_s = ck.to_str().unwrap();
    let full = bin()
        .args(["run", "--config", &cfg, "--json"])
        .output()
        .unwrap();
    assert!(full.status.success());
    let full: serde_json::Value = serde_json::from_slice(&full.stdout).unwrap();
    let mut resumes = 0;
    let (kills, finished) = kill_and_resume(20, moments(0x2545_f491_4f6c_dd1d, 100, 300), || {
        let mut run = bin();
        run.args(["run", "--config", &cfg, "--json", "--checkpoint", ck_s])
            .args(["--checkpoint-every", "3"]);
        if ck.exists() {
            resumes += 1;
            run.args(["--resume", ck_s]);
        }
        run
    });
    assert!(resumes >= 10, "only {resumes} attempts found a checkpoint");
    let out = match finished {
        Some(out) => out,
        None => {
            let o = bin()
                .args(["run", "--config", &cfg, "--json", "--resume", ck_s])
                .output()
                .unwrap();
            assert_success(&o);
            o.stdout
        }
    };
    let resumed: serde_json::Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(strip(resumed), strip(full));
    assert!(
        kills >= 15,
        "only {kills} kills landed before the run ended"
    );
    println!("{kills} kills");
}

/// Seeded moments (a small LCG), `base` + 0..`span` ms: the same on every machine and
/// run.
fn moments(seed: u64, base: u64, span: u64) -> impl FnMut() -> Duration {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        Duration::from_millis(base + (state >> 33) % span)
    }
}

/// Starts `start()` up to `times` times and SIGKILLs each at the next of `moment`: the
/// kills that landed, and the standard output of an attempt that finished first. Any
/// exit but 0 (an error resuming, a panic) fails the test.
fn kill_and_resume(
    times: usize,
    mut moment: impl FnMut() -> Duration,
    mut start: impl FnMut() -> Command,
) -> (usize, Option<Vec<u8>>) {
    let mut kills = 0;
    for _ in 0..times {
        let child = start()
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(moment());
        let _ = Command::new("kill")
            .args(["-KILL", &child.id().to_string()])
            .status();
        let o = child.wait_with_output().unwrap();
        match o.status.code() {
            Some(0) => return (kills, Some(o.stdout)),
            Some(c) => panic!("exit {c}: {}", String::from_utf8_lossy(&o.stderr)),
            None => kills += 1,
        }
    }
    (kills, None)
}

/// `tmdopt bench --config CFG --out OUT` and `extra` flags, run to its end; fails the
/// test unless it succeeds.
fn bench_into(cfg: &str, out: &std::path::Path, extra: &[&str]) -> std::process::Output {
    bin()
        .args(["bench", "--config", cfg, "--out"])
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

fn assert_success(o: &std::process::Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// A tmpfs of `kib` KiB mounted on a fresh folder (as root); `None`, with the reason
/// printed, where this process may not mount.
fn small_filesystem(kib: u32) -> Option<(tempfile::TempDir, Unmount)> {
    let dir = tempfile::tempdir().unwrap();
    let ok = Command::new("mount")
        .args(["-t", "tmpfs", "-o", &format!("size={kib}k"), "tmpfs"])
        .arg(dir.path())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !ok {
        println!("skipped: cannot mount a tmpfs here (not root?); CI runs as root");
        return None;
    }
    let unmount = Unmount(dir.path().to_path_buf());
    Some((dir, unmount))
}

/// Unmounts its folder when dropped, whether the test passed or not.
struct Unmount(std::path::PathBuf);

impl Drop for Unmount {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

/// A disk that fills up under `--out`: the command fails with exit code 1 and one line
/// naming the file and the cause, and the folder's index (result.json, summary.md),
/// written last, is absent, so nothing links a file that was never written. Each
/// command writes into a fresh tmpfs of a few tens of KiB, too small for all its files.
#[test]
fn a_full_disk_under_out_leaves_no_index_to_missing_files() {
    // Sizes (KiB) at which the data files fit and a later file does not: had the index
    // been written first (as it was), it would be there.
    let cases: &[(&[&str], &str, u32)] = &[
        (&["simulate"], "result.json", 48),
        (&["simulate", "--speed-range", "20:30:5"], "result.json", 48),
        (
            &[
                "simulate",
                "--config",
                "configs/simulate/building-records.toml",
            ],
            "result.json",
            40,
        ),
        (
            &["run", "--config", "configs/woa-f1.toml"],
            "result.json",
            40,
        ),
        (
            &["run", "--config", "configs/zdt1-nsga2.toml"],
            "result.json",
            40,
        ),
        (&["study", "paper", "--quick"], "report.md", 40),
        (&["study", "pareto", "--quick"], "report.md", 40),
    ];
    for (args, index, kib) in cases {
        let Some((mnt, _unmount)) = small_filesystem(*kib) else {
            return;
        };
        let out = mnt.path().join("out");
        let o = bin().args(*args).arg("--out").arg(&out).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        let last = err.lines().last().unwrap_or_default();
        assert!(
            last.starts_with("error: cannot write ") && last.ends_with(": no space left on device"),
            "{args:?}: {err}"
        );
        assert!(!out.join(index).exists(), "{args:?}: {index} was written");
        // No temporary file is left behind either.
        for e in std::fs::read_dir(&out).unwrap() {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            assert!(!name.contains(".tmp-"), "{args:?}: {name} left");
        }
    }
}

/// A bench killed (SIGKILL) at 10 moments drawn from a fixed seed and resumed each time
/// with `--resume` (which repairs a record cut mid-line) ends with the summary and the
/// runs of the uninterrupted bench (timing columns aside).
#[test]
fn a_bench_killed_at_random_moments_resumes_to_the_uninterrupted_result() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = common::write(
        dir.path(),
        "b.toml",
        "runs = 6\nmaster_seed = 2\n[budget]\nmax_evaluations = 400000\n[[problem]]\nnames = [\"f1\", \"f9\"]\ndim = 10\n[[optimizer]]\nname = \"woa\"\npopulation = 20\n[[optimizer]]\nname = \"de\"\n",
    );
    let full = dir.path().join("full");
    assert_success(&bench_into(&cfg, &full, &[]));
    let cut = dir.path().join("cut");
    let mut attempt = 0;
    let (kills, finished) = kill_and_resume(10, moments(0x0123_4567_89ab_cdef, 30, 300), || {
        let mut b = bin();
        b.args(["bench", "--config", &cfg, "--out"]).arg(&cut);
        if attempt > 0 {
            b.arg("--resume");
        }
        attempt += 1;
        b
    });
    if finished.is_none() {
        assert_success(&bench_into(&cfg, &cut, &["--resume"]));
    }
    assert!(kills >= 3, "only {kills} kills landed");
    assert_eq!(
        common::timeless_summary(&cut),
        common::timeless_summary(&full)
    );
    let runs = |d: &std::path::Path| {
        let text = std::fs::read_to_string(d.join("runs.csv")).unwrap();
        let mut rdr = csv::Reader::from_reader(text.as_bytes());
        let h = rdr.headers().unwrap().clone();
        let keep: Vec<usize> = (0..h.len()).filter(|&i| !h[i].contains("wall")).collect();
        rdr.records()
            .map(|r| {
                let r = r.unwrap();
                keep.iter().map(|&i| r[i].to_string()).collect::<Vec<_>>()
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(runs(&cut), runs(&full));
    println!("{kills} kills");
}

/// A bench whose disk fills up while it appends its records stops with exit code 1 and
/// one line naming the file, without a summary; once there is room again (the tmpfs
/// remounted larger), `--resume` repairs the record cut mid-line and ends with the
/// summary of the bench that never failed.
#[test]
fn a_bench_on_a_full_disk_resumes_once_there_is_room() {
    let Some((mnt, _unmount)) = small_filesystem(24) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let cfg = common::write(
        dir.path(),
        "b.toml",
        "runs = 10\n[budget]\nmax_evaluations = 2000\n[[problem]]\nnames = [\"f1\", \"f9\", \"f10\"]\ndim = 5\n[[optimizer]]\nname = \"woa\"\npopulation = 20\n[[optimizer]]\nname = \"random\"\n",
    );
    let full = dir.path().join("full");
    assert_success(&bench_into(&cfg, &full, &[]));
    let out = mnt.path().join("out");
    let o = bench_into(&cfg, &out, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.lines()
            .last()
            .unwrap_or_default()
            .ends_with("no space left on device"),
        "{err}"
    );
    assert!(!out.join("summary.md").exists());
    let grown = Command::new("mount")
        .args(["-o", "remount,size=4m"])
        .arg(mnt.path())
        .status()
        .unwrap();
    assert!(grown.success());
    assert_success(&bench_into(&cfg, &out, &["--resume"]));
    assert_eq!(
        common::timeless_summary(&out),
        common::timeless_summary(&full)
    );
}
