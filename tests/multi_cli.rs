//! Multi-objective runs from the command line: the JSON fields of a front (a public
//! contract), the files of `--out`, the same front on any thread count, the TMD
//! mass–response–stroke front of the paper bridge, and bad input (one line, exit 2).

mod common;

use common::{assert_input_error, command, json, write};
use serde_json::Value;

const ZDT1: &str = "seed = 3
[problem]
name = \"zdt1\"
dim = 10
[optimizer]
name = \"nsga2\"
population = 40
[budget]
max_evaluations = 4000
";

/// `run --json` of NSGA-II on ZDT1: `front` of {x, objectives}, `hypervolume` with its
/// `reference_point` (ZDT's conventional (1.1, 1.1)), `objective_names`, `evaluations`,
/// `wall_s`, `termination`; no single best cost. Every front point is ZDT1 at its x and
/// none dominates another.
#[test]
fn a_front_in_json() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(dir.path(), "zdt1.toml", ZDT1);
    let v = json(&["run", "--config", &cfg, "--json"]);
    assert_eq!(v["objective_names"], serde_json::json!(["f1", "f2"]));
    assert_eq!(v["reference_point"], serde_json::json!([1.1, 1.1]));
    assert_eq!(v["reference_point_source"], "problem");
    assert_eq!(v["evaluations"], 4000);
    assert_eq!(v["termination"], "max-evaluations");
    assert!(v["wall_s"].as_f64().unwrap() > 0.0);
    assert!(v["best_cost"].is_null());
    let hv = v["hypervolume"].as_f64().unwrap();
    // 4 000 evaluations get within 3% of the true front's 0.8767 (tests of the
    // algorithm itself are in algorithms/src/solver/nsga2/tests.rs).
    assert!(hv > 0.85 && hv < 0.8767, "{hv}");
    let front = v["front"].as_array().unwrap();
    assert!(front.len() > 30);
    let pts: Vec<(Vec<f64>, Vec<f64>)> = front
        .iter()
        .map(|p| {
            let f = |k: &str| -> Vec<f64> {
                p[k].as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect()
            };
            (f("x"), f("objectives"))
        })
        .collect();
    for (x, f) in &pts {
        let g = 1.0 + 9.0 * x[1..].iter().sum::<f64>() / 9.0;
        assert_eq!(f[0], x[0]);
        assert!((f[1] - g * (1.0 - (x[0] / g).sqrt())).abs() < 1e-12);
        assert!(pts
            .iter()
            .all(|(_, o)| !(o[0] <= f[0] && o[1] <= f[1] && o != f)));
    }
}

/// `--out` writes result.json, front.csv (variables, objectives, violation; sorted by
/// f1), front_trace.csv and front.svg; three objectives give one plot per pair.
#[test]
fn front_files() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(dir.path(), "zdt1.toml", ZDT1);
    let out = dir.path().join("out");
    let o = command()
        .args(["run", "--config", &cfg, "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("hypervolume  0.8"), "{text}");
    let csv = std::fs::read_to_string(out.join("front.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("x[0],x[1],") && header.ends_with(",x[9],f1,f2,violation"));
    let f1: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(10).unwrap().parse().unwrap())
        .collect();
    assert!(f1.windows(2).all(|w| w[0] <= w[1]));
    let trace = std::fs::read_to_string(out.join("front_trace.csv")).unwrap();
    assert!(trace.starts_with("evaluations,front_size,hypervolume\n"));
    assert!(std::fs::read_to_string(out.join("front.svg"))
        .unwrap()
        .contains("<svg"));
    let three = write(
        dir.path(),
        "dtlz2.toml",
        "[problem]\nname = \"dtlz2\"\n[optimizer]\nname = \"nsga2\"\npopulation = 20\n[budget]\nmax_evaluations = 400\n",
    );
    let out3 = dir.path().join("out3");
    let o = command()
        .args(["run", "--config", &three, "--out", out3.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for pair in ["f1_f2", "f1_f3", "f2_f3"] {
        assert!(out3.join(format!("front_{pair}.svg")).exists(), "{pair}");
    }
}

/// The same seed gives the same front on 1 and 2 threads.
#[test]
fn same_front_on_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(dir.path(), "zdt1.toml", ZDT1);
    let front = |threads: &str| -> Value {
        let o = command()
            .env("RAYON_NUM_THREADS", threads)
            .args(["run", "--config", &cfg, "--json"])
            .output()
            .unwrap();
        let v: Value = serde_json::from_slice(&o.stdout).unwrap();
        v["front"].clone()
    };
    assert_eq!(front("1"), front("2"));
}

/// A shipped TMD front config cut to `evaluations` with a population of 20, run with
/// `--json --out`: the JSON, front.csv, and the lightest and heaviest designs' objectives.
fn shortened_front(config: &str, evaluations: u32) -> (Value, String, [Vec<f64>; 2]) {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(config)
        .unwrap()
        .replace(
            "max_evaluations = 2000",
            &format!("max_evaluations = {evaluations}"),
        )
        .replace("population = 40", "population = 20");
    let cfg = write(dir.path(), "front.toml", &text);
    let out = dir.path().join("out");
    let v = json(&[
        "run",
        "--config",
        &cfg,
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    let csv = std::fs::read_to_string(out.join("front.csv")).unwrap();
    let mut f: Vec<Vec<f64>> = v["front"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            p["objectives"]
                .as_array()
                .unwrap()
                .iter()
                .map(|o| o.as_f64().unwrap())
                .collect()
        })
        .collect();
    f.sort_by(|a, b| a[0].total_cmp(&b[0]));
    let ends = [f[0].clone(), f[f.len() - 1].clone()];
    (v, csv, ends)
}

/// The paper bridge's mass–d_max–stroke front (`configs/paper-pareto.toml`, shortened):
/// masses inside `mass_bounds` (fractions of the bridge's 149 940 kg), the heaviest TMD
/// of the front deflects the bridge less than the lightest, and front.csv gives every
/// point's k and c, and no constraint is violated (`violation` 0, not -0).
#[test]
fn the_paper_bridge_front() {
    let (v, csv, [lightest, heaviest]) = shortened_front("configs/paper-pareto.toml", 400);
    assert_eq!(
        v["objective_names"],
        serde_json::json!(["tmd_mass_kg", "dynamic_max_mm", "max_stroke_mm"])
    );
    assert_eq!(v["reference_point_source"], "front");
    assert!(lightest[0] >= 0.005 * 149_940.0 * 0.999 && heaviest[0] <= 0.10 * 149_940.0 * 1.001);
    assert!(heaviest[1] < lightest[1]);
    assert!(csv.lines().nth(1).unwrap().contains(",0e0,"));
    assert!(csv.lines().next().unwrap().ends_with(
        "tmd_mass_kg,dynamic_max_mm,max_stroke_mm,violation,tmd[0].c_ns_m,tmd[0].k_n_m,tmd[0].mass_kg"
    ));
}

/// The building's mass–displacement–stroke front (`configs/building-pareto.toml`,
/// shortened): the heaviest TMD of the front moves the roof less than the lightest, and
/// front.csv names each column once.
#[test]
fn the_building_front() {
    let (v, csv, [lightest, heaviest]) = shortened_front("configs/building-pareto.toml", 300);
    assert_eq!(
        v["objective_names"],
        serde_json::json!(["tmd_mass_kg", "rms_top_displacement_mm", "max_stroke_mm"])
    );
    assert!(heaviest[1] < lightest[1]);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let unique: std::collections::HashSet<&&str> = header.iter().collect();
    assert_eq!(unique.len(), header.len(), "{header:?}");
}

/// Bad input: one line naming the field, exit code 2.
#[test]
fn bad_multi_objective_input() {
    let dir = tempfile::tempdir().unwrap();
    let with = |name: &str, text: String| write(dir.path(), name, &text);
    let cfg = with("ref.toml", format!("reference_point = [1.0, 0.5]\n{ZDT1}"));
    assert_input_error(
        &["run", "--config", &cfg],
        &["reference_point: [1.0, 0.5] is not dominated by the known front (its nadir is [1.0, 1.0])"],
    );
    let cfg = with("ga.toml", ZDT1.replace("nsga2", "ga"));
    assert_input_error(
        &["run", "--config", &cfg],
        &["optimizer: ga minimises one cost, but zdt1 has 2 objectives"],
    );
    let cfg = with("zdt.toml", ZDT1.to_string());
    assert_input_error(
        &[
            "run",
            "--config",
            &cfg,
            "--ioh",
            dir.path().join("ioh").to_str().unwrap(),
        ],
        &["--ioh: IOHprofiler logs are for one objective; zdt1 has 2"],
    );
    let bridge = |extra: &str| {
        format!(
            "[problem]\nname = \"bridge-tmd\"\n{extra}\n[optimizer]\nname = \"nsga2\"\n[budget]\nmax_evaluations = 100\n"
        )
    };
    for (extra, needle) in [
        (
            "objectives = []",
            "problem.objectives: needs at least 2 objectives, got 0",
        ),
        (
            "objectives = [\"tmd-mass\", \"weight\"]",
            "problem.objectives",
        ),
        (
            "objectives = [\"tmd-mass\", \"daf\"]\nmass_bounds = [0.1, 0.05]",
            "problem.mass_bounds: min 0.1 > max 0.05",
        ),
        (
            "objectives = [\"tmd-mass\", \"daf\"]\nmass_bounds = [-0.01, 0.05]",
            "problem.mass_bounds: min must be > 0, got -0.01",
        ),
        (
            "mass_bounds = [0.01, 0.05]",
            "problem.mass_bounds: only with `objectives`",
        ),
    ] {
        let cfg = with("bridge.toml", bridge(extra));
        assert_input_error(&["run", "--config", &cfg], &[needle]);
    }
}
