//! `tmdopt run --coco DIR`: runs appended to one COCO folder, their `.info` entries
//! agreeing with the runs' own results, and the refusals. (The files' format is checked
//! against `cocoex` itself in `python/tests/test_coco.py`.)

mod common;
use common::{assert_input_error, json, tmdopt, write};

fn config(dir: &std::path::Path, name: &str, instance: u64, optimizer: &str) -> String {
    write(
        dir,
        name,
        &format!(
            "seed = 3\n[problem]\nname = \"bbob-f8\"\ndim = 2\ninstance = {instance}\n[optimizer]\nname = \"{optimizer}\"\n[budget]\nmax_evaluations = 500\n"
        ),
    )
}

#[test]
fn runs_append_to_one_folder_as_cocos_observer_writes_them() {
    let dir = tempfile::tempdir().unwrap();
    let coco = dir.path().join("coco");
    let coco = coco.to_str().unwrap();
    let mut results = Vec::new();
    for instance in [1, 2] {
        let c = config(dir.path(), &format!("c{instance}.toml"), instance, "cma-es");
        let r = json(&["run", "--config", &c, "--json", "--coco", coco]);
        results.push(r);
    }
    let info = std::fs::read_to_string(dir.path().join("coco/bbobexp_f8.info")).unwrap();
    let lines: Vec<&str> = info.lines().collect();
    assert_eq!(lines.len(), 3, "{info}");
    assert!(lines[0].starts_with(
        "suite = 'bbob', funcId = 8, DIM = 2, Precision = 1.000e-08, algId = 'cma-es'"
    ));
    assert!(lines[1].starts_with("% tmdopt "), "{info}");
    // `data_f8/bbobexp_f8_DIM2.dat, 1:500|gap, 2:500|gap`, the gaps of the runs' results.
    let entries: Vec<&str> = lines[2].split(", ").collect();
    assert_eq!(entries[0], "data_f8/bbobexp_f8_DIM2.dat");
    for (k, r) in results.iter().enumerate() {
        let gap = r["best_cost"].as_f64().unwrap() - r["known_optimum"].as_f64().unwrap();
        let (head, g) = entries[k + 1].split_once('|').unwrap();
        assert_eq!(head, format!("{}:{}", k + 1, r["evaluations"]));
        let printed: f64 = g.parse().unwrap();
        // Printed with two significant digits (%.1e).
        assert!(
            (printed - gap).abs() <= 0.05 * gap.abs() + 1e-300,
            "{printed} vs {gap}"
        );
    }
    let dat = std::fs::read_to_string(dir.path().join("coco/data_f8/bbobexp_f8_DIM2.dat")).unwrap();
    assert_eq!(dat.lines().filter(|l| l.starts_with('%')).count(), 2);
    let last = dat.lines().last().unwrap();
    assert!(last.starts_with("500 0 "), "{last}");
    for ext in ["tdat", "rdat", "mdat"] {
        assert!(dir
            .path()
            .join(format!("coco/data_f8/bbobexp_f8_DIM2.{ext}"))
            .exists());
    }
}

#[test]
fn a_folder_of_another_optimiser_and_problems_without_an_optimum_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let coco = dir.path().join("coco");
    let coco = coco.to_str().unwrap();
    let c = config(dir.path(), "a.toml", 1, "cma-es");
    assert!(tmdopt(&["run", "--config", &c, "--coco", coco])
        .status
        .success());
    let other = config(dir.path(), "b.toml", 1, "de");
    assert_input_error(
        &["run", "--config", &other, "--coco", coco],
        &[
            "--coco:",
            "holds the runs of cma-es",
            "one folder per algorithm",
        ],
    );
    let tmd = write(
        dir.path(),
        "t.toml",
        "[problem]\nname = \"sdof-tmd\"\n[optimizer]\nname = \"random\"\n[budget]\nmax_evaluations = 100\n",
    );
    assert_input_error(
        &["run", "--config", &tmd, "--coco", coco],
        &["--coco:", "sdof-tmd has no known optimum"],
    );
    assert_input_error(
        &["run", "--config", &c, "--coco", coco, "--resume", "x.ck"],
        &["--coco", "--resume"],
    );
}
