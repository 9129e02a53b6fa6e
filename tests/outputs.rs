//! Output places are checked before the work, and every I/O error names its path.

mod common;

use std::time::{Duration, Instant};

use common::tmdopt;

const BENCH: &str = "runs = 2\n[budget]\nmax_evaluations = 200\n[[problem]]\nname = \"f1\"\ndim = 2\n[[optimizer]]\nname = \"random\"\n";

/// `tmdopt ARGS`: exit code, stderr and how long it took.
fn timed(args: &[&str]) -> (Option<i32>, String, Duration) {
    let start = Instant::now();
    let o = tmdopt(args);
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        start.elapsed(),
    )
}

/// The five commands that write into a place, each given `place` (a folder for `--out`,
/// a file for `--checkpoint`). The run is the minutes-long robust case, so only a check
/// made before the work can fail within seconds.
fn writers<'a>(bench: &'a str, place: &'a str) -> Vec<Vec<&'a str>> {
    vec![
        vec![
            "run",
            "--config",
            "configs/paper-robust.toml",
            "--out",
            place,
        ],
        vec![
            "run",
            "--config",
            "configs/paper-robust.toml",
            "--checkpoint",
            place,
        ],
        vec!["study", "--out", place],
        vec!["bench", "--config", bench, "--out", place],
        vec!["simulate", "--out", place],
    ]
}

fn assert_fails_at_once(args: &[&str], needles: &[&str]) {
    let (code, err, took) = timed(args);
    assert_eq!(code, Some(2), "{args:?}: {err}");
    assert_eq!(err.trim().lines().count(), 1, "{args:?}: one line: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: {err:?} lacks {n:?}");
    }
    assert!(!err.contains("os error"), "{args:?}: {err}");
    // Within a second on an idle machine; generous here for a loaded one.
    assert!(took < Duration::from_secs(5), "{args:?} took {took:?}");
}

/// A place under a regular file cannot be created, even by root.
#[test]
fn a_place_under_a_file_fails_at_once_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("plain");
    std::fs::write(&file, "x").unwrap();
    let bench = dir.path().join("bench.toml");
    std::fs::write(&bench, BENCH).unwrap();
    let place = file.join("sub");
    let place = place.to_str().unwrap();
    for args in writers(bench.to_str().unwrap(), place) {
        let flag = if args.contains(&"--checkpoint") {
            "--checkpoint:"
        } else {
            "--out:"
        };
        assert_fails_at_once(&args, &[flag, place, "is a file"]);
    }
}

/// A read-only folder. Root writes into one regardless of its mode; there, the place is
/// a folder under a regular file instead, which nobody can create.
#[test]
fn a_read_only_folder_fails_at_once_naming_it() {
    use std::os::unix::fs::PermissionsExt as _;
    let dir = tempfile::tempdir().unwrap();
    let bench = dir.path().join("bench.toml");
    std::fs::write(&bench, BENCH).unwrap();
    let ro = dir.path().join("ro");
    std::fs::create_dir(&ro).unwrap();
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
    let (place, reason) = if std::fs::write(ro.join("probe"), "x").is_ok() {
        // Running as root: permissions do not stop this user.
        let file = dir.path().join("plain");
        std::fs::write(&file, "x").unwrap();
        (file.join("out"), "is a file")
    } else {
        (ro.clone(), "permission denied")
    };
    let ck = place.join("ck.json");
    let p = place.to_str().unwrap();
    for mut args in writers(bench.to_str().unwrap(), p) {
        if args.contains(&"--checkpoint") {
            *args.last_mut().unwrap() = ck.to_str().unwrap();
        }
        assert_fails_at_once(&args, &[p, reason]);
    }
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o755)).unwrap();
}

#[test]
fn simulate_out_onto_a_file_is_an_input_error() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("result.txt");
    std::fs::write(&file, "keep me").unwrap();
    let f = file.to_str().unwrap();
    assert_fails_at_once(
        &["simulate", "--out", f],
        &["--out:", f, "is a file, not a folder"],
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep me");
}

#[test]
fn checkpoint_onto_a_folder_is_an_input_error() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    assert_fails_at_once(
        &["run", "--config", "configs/woa-f1.toml", "--checkpoint", d],
        &["--checkpoint:", d, "is a folder, not a file"],
    );
}

/// The probe file does not stay behind, and a missing folder is created.
#[test]
fn the_check_leaves_only_the_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a/b/sim");
    let o = tmdopt(&["simulate", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "envelope.csv",
            "envelope.svg",
            "midspan.csv",
            "midspan.svg",
            "report.html",
            "result.json"
        ]
    );
}

/// A write that fails after the check (here: a folder where a file goes) names the file,
/// in lower case and without "(os error N)".
#[test]
fn a_failed_write_names_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sim");
    std::fs::create_dir_all(out.join("midspan.csv")).unwrap();
    let o = tmdopt(&["simulate", "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    let target = out.join("midspan.csv");
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains(&format!(
            "cannot write {}: is a directory",
            target.display()
        )),
        "{err}"
    );
    // No temporary file is left behind.
    assert_eq!(std::fs::read_dir(&out).unwrap().count(), 1);
}

#[test]
fn read_errors_name_the_path() {
    let cases: [(&[&str], &str); 3] = [
        (
            &["run", "--config", "configs"],
            "configs: cannot read config: is a directory",
        ),
        (
            &["simulate", "--config", "no/such.toml"],
            "no/such.toml: cannot read config: no such file or directory",
        ),
        (
            &[
                "run",
                "--config",
                "configs/woa-f1.toml",
                "--resume",
                "no/such.json",
            ],
            "--resume: cannot read no/such.json: no such file or directory",
        ),
    ];
    for (args, needle) in cases {
        assert_fails_at_once(args, &[needle]);
    }
}

#[test]
fn io_messages_are_lower_case_without_the_os_error_number() {
    use tmdopt::error::io_message;
    let m = |code| io_message(&std::io::Error::from_raw_os_error(code));
    assert_eq!(m(30), "read-only file system");
    assert_eq!(m(13), "permission denied");
    assert_eq!(m(2), "no such file or directory");
    assert_eq!(io_message(&std::io::Error::other("CSV row 3")), "CSV row 3");
}
