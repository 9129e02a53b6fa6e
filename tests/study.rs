//! End-to-end: `tmdopt run` on the bridge problem and `tmdopt study paper --quick`.

mod common;

use common::tmdopt;

/// `tmdopt study NAME --quick` into a fresh folder, which it returns; panics with the
/// study's stderr if it fails.
fn quick_study(name: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let out = tmdopt(&[
        "study",
        name,
        "--quick",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    dir
}

fn all_finite(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
        serde_json::Value::Array(a) => a.iter().all(all_finite),
        serde_json::Value::Object(o) => o.values().all(all_finite),
        _ => true,
    }
}

/// The quick study writes the report, every figure and the JSON; the JSON's numbers are
/// finite; the classical designs are those of `tmdopt design`; every optimised design
/// lowers the DAF below the bridge without TMD on the optimisation profile.
#[test]
fn quick_paper_study() {
    let dir = quick_study("paper");
    for f in [
        "report.md",
        "results.json",
        "envelope.svg",
        "midspan.svg",
        "convergence.svg",
        "classical.svg",
    ] {
        let len = std::fs::metadata(dir.path().join(f))
            .map(|m| m.len())
            .unwrap_or(0);
        assert!(len > 0, "{f} missing or empty");
    }
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(
        report.contains("Quick run")
            && report.contains("Out of sample")
            && report.contains("1.281")
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("results.json")).unwrap())
            .unwrap();
    assert!(all_finite(&v));
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2 + 6 + 3);
    let design: serde_json::Value =
        serde_json::from_slice(&tmdopt(&["design", "--json"]).stdout).unwrap();
    let dh = runs.iter().find(|r| r["design"] == "den-hartog").unwrap();
    assert_eq!(dh["x"][0].as_f64(), design["k"].as_f64());
    assert_eq!(dh["x"][1].as_f64(), design["c"].as_f64());
    // The recommendation names a 90 km/h design, and `simulate --design results.json`
    // simulates it on the paper case (road seed 0): its d_max exactly.
    assert!(report.contains("## Recommendation"));
    let rec = &v["recommendation"];
    let run = runs
        .iter()
        .find(|r| r["id"] == rec["id"])
        .expect("a run's id");
    assert_eq!(run["speed"], 25.0);
    assert_eq!(
        rec["tmd"].as_array().unwrap().len(),
        run["masses"].as_array().unwrap().len()
    );
    let sim = tmdopt(&[
        "simulate",
        "--design",
        dir.path().join("results.json").to_str().unwrap(),
        "--json",
    ]);
    assert!(
        sim.status.success(),
        "{}",
        String::from_utf8_lossy(&sim.stderr)
    );
    let sim: serde_json::Value = serde_json::from_slice(&sim.stdout).unwrap();
    assert_eq!(sim["dynamic_max_mm"], run["performance"]["dynamic_max_mm"]);
    assert_eq!(sim["design"]["kind"], "study");
    let no_tmd = v["baselines"]["90km/h"]["no_tmd_daf"].as_f64().unwrap();
    for r in runs.iter().filter(|r| r["speed"] == 25.0) {
        assert!(r["performance"]["daf"].as_f64().unwrap() < no_tmd, "{r}");
    }
}

#[test]
fn run_on_the_bridge_reports_its_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("c.toml");
    std::fs::write(&cfg, "[problem]\nname = \"bridge-tmd\"\nscenario = 2\n[optimizer]\nname = \"woa\"\npopulation = 8\n[budget]\nmax_iterations = 4\n").unwrap();
    let out = tmdopt(&["run", "--config", cfg.to_str().unwrap(), "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["dim"], 4);
    assert_eq!(v["evaluations"], 32);
    for k in ["dynamic_max_mm", "daf", "static_max_mm"] {
        assert!(v[k].as_f64().unwrap() > 0.0, "{k}");
    }
    assert!(
        (v["best_cost"].as_f64().unwrap() - v["dynamic_max_mm"].as_f64().unwrap()).abs() < 1e-12
    );
}

#[test]
fn bad_bridge_problems_exit_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("c.toml");
    let cases = [
        ("scenario = 4", "problem.scenario: must be 1, 2 or 3, got 4"),
        ("[[problem.tmd]]\nnode = 18\nmass = 100.0\nk_bounds = [5e7, 1e7]\nc_bounds = [0.0, 1e4]", "problem.tmd[0].k_bounds: min 5e7 > max 1e7"),
        ("[[problem.tmd]]\nnode = 99\nmass = 100.0\nk_bounds = [0.0, 1e7]\nc_bounds = [0.0, 1e4]", "problem.tmd[0].node"),
        ("scenario = 1\n[[problem.tmd]]\nnode = 18\nmass = 100.0\nk_bounds = [0.0, 1e7]\nc_bounds = [0.0, 1e4]", "not both"),
        ("objective = \"dmax\"", "problem.objective"),
        ("speed = -1.0", "problem.speed"),
        ("[problem.road]\nclass = \"X\"", "problem.road.class"),
        ("[problem.bridge]\nspan = 0.0", "problem.bridge.span"),
    ];
    for (body, needle) in cases {
        std::fs::write(&cfg, format!("[optimizer]\nname = \"woa\"\n[budget]\nmax_iterations = 2\n[problem]\nname = \"bridge-tmd\"\n{body}\n")).unwrap();
        let out = tmdopt(&["run", "--config", cfg.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{body}: {err}");
        assert!(err.contains(needle), "{body}: {err}");
    }
}

/// `study pareto --quick` writes the report, both figures and pareto.json: three fronts
/// whose masses lie in 0.5–10% of the bridge's 149 940 kg, sorted by mass with d_max
/// falling along them (each is the mass–d_max trade-off), the paper design's numbers, and
/// validation shares in [0, 1]. The default folder is `study-pareto`.
#[test]
fn quick_pareto_study() {
    let dir = quick_study("pareto");
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(report.contains("**Quick run**"));
    assert!(report.contains("The paper's scenario-1 design"));
    for f in ["front_mass_dmax.svg", "front_mass_stroke.svg"] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("pareto.json")).unwrap())
            .unwrap();
    assert!(all_finite(&v));
    let scenarios = v["scenarios"].as_array().unwrap();
    assert_eq!(scenarios.len(), 3);
    for s in scenarios {
        let front = s["front"].as_array().unwrap();
        assert!(!front.is_empty());
        let m: Vec<f64> = front
            .iter()
            .map(|p| p["tmd_mass_kg"].as_f64().unwrap())
            .collect();
        let d: Vec<f64> = front
            .iter()
            .map(|p| p["mean_dynamic_max_mm"].as_f64().unwrap())
            .collect();
        assert!(m
            .iter()
            .all(|m| *m >= 0.005 * 149_940.0 * 0.999 && *m <= 0.1 * 149_940.0 * 1.001));
        assert!(m.windows(2).all(|w| w[0] <= w[1]) && d.windows(2).all(|w| w[0] > w[1]));
        for pair in s["validation"].as_array().unwrap() {
            let share = pair[1].as_f64().unwrap();
            assert!((0.0..=1.0).contains(&share));
        }
    }
    assert!((v["paper_design"][0].as_f64().unwrap() - 4498.2).abs() < 1e-9);
}

/// `study rail --quick` writes the report, the figure and rail.json: the bare bridge, Den
/// Hartog and the three optimised designs, each on every crossing under each model. Each
/// optimisation's best cost is its design's deck acceleration under its own model (the
/// same crossings evaluated again); none is worse than Den Hartog's under its model (it
/// was in the first population); every TMD lowers the bare bridge's deck acceleration;
/// on the bare bridge at resonance the coaches take energy out of the deck (interaction
/// below moving forces, the reason for EN 1991-2's Δζ); car-body accelerations and wheel
/// loads are physical.
#[test]
fn quick_rail_study() {
    let dir = quick_study("rail");
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(report.contains("**Quick run**"));
    assert!(report.contains("under interaction**"), "{report}");
    assert!(dir.path().join("deck_acceleration_by_speed.svg").exists());
    assert!(dir.path().join("report.html").exists());
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("rail.json")).unwrap())
            .unwrap();
    assert!(all_finite(&v));
    let d = v["designs"].as_array().unwrap();
    let names: Vec<&str> = d.iter().map(|d| d["design"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        [
            "no TMD",
            "Den Hartog",
            "optimised under moving forces",
            "optimised under moving forces + Δζ",
            "optimised under interaction"
        ]
    );
    let f = |i: usize, k: &str| d[i][k].as_f64().unwrap();
    let own = [
        "moving_forces_deck_acceleration_m_s2",
        "delta_zeta_deck_acceleration_m_s2",
        "interaction_deck_acceleration_m_s2",
    ];
    for (i, key) in own.iter().enumerate() {
        let best = v["optimised"][i]["best_cost"].as_f64().unwrap();
        assert_eq!(best, f(2 + i, key), "{key}");
        assert!(
            best <= f(1, key),
            "{key}: {best} vs Den Hartog {}",
            f(1, key)
        );
    }
    for (i, name) in names.iter().enumerate().skip(1) {
        assert!(
            f(i, own[2]) < 0.5 * f(0, own[2]),
            "{name}: {} vs bare {}",
            f(i, own[2]),
            f(0, own[2])
        );
        let body = f(i, "max_car_body_acceleration_m_s2");
        assert!(body > 0.01 && body < 2.0, "{body}");
        let q = f(i, "min_wheel_load_ratio");
        assert!(q > 0.2 && q < 1.0, "{q}");
    }
    assert!(f(0, own[2]) < 0.9 * f(0, own[0]), "{:?}", d[0]);
    let excess = v["moving_forces_excess"].as_f64().unwrap();
    assert_eq!(
        excess,
        f(2, own[2]) / f(4, own[2]) - 1.0,
        "the verdict's number is the table's"
    );
}
