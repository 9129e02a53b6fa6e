//! tmdopt's IOHprofiler logs against a log written by the `ioh` package itself
//! (`tests/data/ioh/replay`, made by `scripts/ioh_sample.py` with ioh 0.4.2): the same
//! points, evaluated in the same order on BBOB f1 and f8 (instances 1, 2; 2-D and 5-D),
//! must give the same files, the same JSON layout and the same rows and values. Then
//! `run --ioh` and a bench with `ioh = true` write that layout on disk.

mod common;

use std::collections::BTreeSet;
use std::path::Path;

use common::tmdopt;
use tmdopt::ioh::{IohFunction, IohLog, IohRun};
use tmdopt_algorithms::{Budget, Context, Executor, Optimizer, StepStatus, Stop};
use tmdopt_problems::catalogue::{self, BuildContext, NoFiles};

const SAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/ioh");

/// Evaluates a fixed list of points, one per iteration (what the sample's algorithm did).
struct Replay(Vec<Vec<f64>>, usize);

impl Optimizer for Replay {
    fn name(&self) -> &str {
        "replay"
    }
    fn init(&mut self, _: &mut Context<'_, '_>) -> Result<(), Stop> {
        Ok(())
    }
    fn step(&mut self, ctx: &mut Context<'_, '_>) -> Result<StepStatus, Stop> {
        ctx.eval.evaluate(&self.0[self.1])?;
        self.1 += 1;
        Ok(StepStatus::Continue)
    }
}

fn points(dim: usize) -> Vec<Vec<f64>> {
    std::fs::read_to_string(format!("{SAMPLE}/points_{dim}.csv"))
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

fn files(root: &Path) -> BTreeSet<String> {
    common::files_under(root)
        .iter()
        .map(|p| p.display().to_string())
        .collect()
}

/// Same keys at every level (objects), same lengths (arrays); numbers to `rel`
/// relative (absolute 1e-12 near zero); strings and booleans equal, except the keys
/// that differ by design (`version`: the writer's; `suite`: `ioh` writes
/// `unknown_suite` for a problem outside a suite object, tmdopt `BBOB`).
fn same_layout(a: &serde_json::Value, b: &serde_json::Value, path: &str) {
    use serde_json::Value::*;
    match (a, b) {
        (Object(x), Object(y)) => {
            let kx: Vec<&std::string::String> = x.keys().collect();
            let ky: Vec<&std::string::String> = y.keys().collect();
            assert_eq!(kx, ky, "{path}: keys");
            for k in x.keys() {
                if k == "version" || k == "suite" {
                    continue;
                }
                same_layout(&x[k], &y[k], &format!("{path}.{k}"));
            }
        }
        (Array(x), Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}: length");
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                same_layout(u, v, &format!("{path}[{i}]"));
            }
        }
        (Number(x), Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() <= 1e-9 * y.abs().max(1e-3),
                "{path}: {x} vs {y}"
            );
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

/// The tolerance: the sample's `best.y` is printed exactly, its `raw_y` rows with 10
/// decimals (so 5e-11 absolute); tmdopt's BBOB values equal COCO's to 1e-9 relative
/// (problems/src/bbob), hence 1e-9 relative plus the sample's rounding.
#[test]
fn the_log_matches_the_ioh_packages_own() {
    let out = tempfile::tempdir().unwrap();
    let mut log = IohLog::new("replay", "fixed points");
    let ctx = BuildContext {
        seed: 0,
        files: &NoFiles,
    };
    for fid in [1, 8] {
        for dim in [2, 5] {
            for instance in [1u64, 2] {
                let name = format!("bbob-f{fid}");
                let p = catalogue::find(&name)
                    .unwrap()
                    .build(&serde_json::json!({"dim": dim, "instance": instance}), &ctx)
                    .unwrap();
                let pts = points(dim);
                let budget = Budget {
                    max_evaluations: Some(pts.len() as u64),
                    ..Default::default()
                };
                let r = Executor::new(p.as_ref(), budget.check().unwrap(), 0)
                    .run(&mut Replay(pts, 0))
                    .unwrap();
                let run = IohRun::from_result(&r, &p.variable_types(), p.known_optimum(), instance)
                    .unwrap();
                log.add(&IohFunction::of_problem(&name), dim, run);
            }
        }
    }
    log.write(out.path()).unwrap();
    let sample = Path::new(SAMPLE).join("replay");
    assert_eq!(files(out.path()), files(&sample));
    for f in files(&sample) {
        let ours = std::fs::read_to_string(out.path().join(&f)).unwrap();
        let theirs = std::fs::read_to_string(sample.join(&f)).unwrap();
        if f.ends_with(".json") {
            let a: serde_json::Value = serde_json::from_str(&ours).unwrap();
            let b: serde_json::Value = serde_json::from_str(&theirs).unwrap();
            same_layout(&a, &b, &f);
            assert_eq!(a["suite"], "BBOB");
        } else {
            let rows = |t: &str| -> Vec<(String, f64)> {
                t.lines()
                    .map(|l| {
                        let (e, y) = l.split_once(' ').unwrap();
                        (e.to_string(), y.parse().unwrap_or(f64::NAN))
                    })
                    .collect()
            };
            let (a, b) = (rows(&ours), rows(&theirs));
            assert_eq!(a.len(), b.len(), "{f}: rows");
            for ((ea, ya), (eb, yb)) in a.iter().zip(&b) {
                assert_eq!(ea, eb, "{f}");
                if ea == "evaluations" {
                    continue;
                }
                assert!(
                    (ya - yb).abs() <= 1e-9 * yb.abs() + 5e-11,
                    "{f}: evaluation {ea}: {ya} vs {yb}"
                );
            }
        }
    }
}

/// `run --ioh DIR` twice (two seeds) builds one log of two runs; a bench with
/// `ioh = true` writes one folder per optimiser with the BBOB layout and a run per
/// instance.
#[test]
fn run_and_bench_write_ioh_logs() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("r.toml");
    std::fs::write(
        &cfg,
        "[problem]\nname = \"bbob-f2\"\ndim = 3\ninstance = 4\n[optimizer]\nname = \"random\"\npopulation = 10\n[budget]\nmax_evaluations = 50\n",
    )
    .unwrap();
    let ioh = dir.path().join("ioh");
    for seed in ["1", "2"] {
        let o = tmdopt(&[
            "run",
            "--config",
            cfg.to_str().unwrap(),
            "--seed",
            seed,
            "--ioh",
            ioh.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{o:?}");
    }
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(ioh.join("IOHprofiler_f2_Ellipsoid.json")).unwrap(),
    )
    .unwrap();
    let runs = json["scenarios"][0]["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    assert_eq!(runs[0]["instance"], 4);
    assert_eq!(runs[0]["evals"], 50);
    let dat =
        std::fs::read_to_string(ioh.join("data_f2_Ellipsoid/IOHprofiler_f2_DIM3.dat")).unwrap();
    assert_eq!(dat.matches("evaluations raw_y").count(), 2);

    let bench = dir.path().join("b.toml");
    std::fs::write(
        &bench,
        "runs = 3\nioh = true\n[budget]\nmax_evaluations_per_dim = 20\n[[problem]]\nnames = [\"bbob-f1\", \"f1\"]\ndims = [2, 3]\ninstances = [1, 2, 3]\n[[optimizer]]\nname = \"random\"\npopulation = 10\n[[optimizer]]\nname = \"de\"\n",
    )
    .unwrap();
    let o = tmdopt(&[
        "bench",
        "--config",
        bench.to_str().unwrap(),
        "--out",
        dir.path().join("b").to_str().unwrap(),
        "-q",
    ]);
    // f1 has no instances: the bench refuses it with the reason.
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    assert!(String::from_utf8_lossy(&o.stderr).contains("instance"));
    std::fs::write(
        &bench,
        "runs = 3\nioh = true\n[budget]\nmax_evaluations_per_dim = 20\n[[problem]]\nnames = [\"bbob-f1\"]\ndims = [2, 3]\ninstances = [1, 2, 3]\n[[problem]]\nname = \"f1\"\ndim = 2\n[[optimizer]]\nname = \"random\"\npopulation = 10\n[[optimizer]]\nname = \"de\"\n",
    )
    .unwrap();
    let out = dir.path().join("b");
    let o = tmdopt(&[
        "bench",
        "--config",
        bench.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let got = files(&out.join("ioh"));
    for f in [
        "random/IOHprofiler_f1_Sphere.json",
        "random/data_f1_Sphere/IOHprofiler_f1_DIM2.dat",
        "random/data_f1_Sphere/IOHprofiler_f1_DIM3.dat",
        "random/IOHprofiler_f1003_f1.json",
        "de/IOHprofiler_f1_Sphere.json",
    ] {
        assert!(got.contains(f), "{f} missing in {got:?}");
    }
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("ioh/de/IOHprofiler_f1_Sphere.json")).unwrap(),
    )
    .unwrap();
    let s = &json["scenarios"];
    assert_eq!(s.as_array().unwrap().len(), 2);
    let instances: Vec<u64> = s[1]["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["instance"].as_u64().unwrap())
        .collect();
    assert_eq!(instances, vec![1, 2, 3]);
    assert_eq!(s[1]["runs"][0]["evals"], 60);
    // Records carry the instance and its optimum; the gap is what the summary ranks.
    let rec: serde_json::Value = serde_json::from_str(
        std::fs::read_to_string(out.join("runs.jsonl"))
            .unwrap()
            .lines()
            .next()
            .unwrap(),
    )
    .unwrap();
    assert_eq!(rec["instance"], 1);
    assert!(rec["known_optimum"].is_number());
}
