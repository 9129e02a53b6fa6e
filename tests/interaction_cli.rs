//! Trains of interacting coaches from the command line, beyond one crossing: `assess`
//! of an interaction design runs its envelope as coaches (the numbers are `simulate`'s
//! at the same speed, not the moving forces'), and `run` of a `bridge-tmd` envelope of
//! interacting trains reports its worst train with the car bodies and wheels.

mod common;

use common::{json, write};

/// The rail example's span (`configs/rail-hslm-tmd.toml`) with a 9 t TMD near Den
/// Hartog's tuning, HSLM-A1 as ICE 3 coaches on smooth track.
const DESIGN: &str = "dt = \"auto\"
[bridge]
span = 20.0
elements = 40
youngs_modulus = 3.5e10
inertia = 0.695
area = 6.0
density = 2500.0
damping = \"modal\"
damping_ratio = 0.01
modes = 3
[vehicle]
type = \"train\"
train = \"HSLM-A1\"
model = \"interaction\"
[[tmd]]
node = 21
mass = 9000.0
k = 8.36e6
c = 5.57e4
";

/// `assess` of an interaction design: every speed's deck acceleration with the TMD is
/// `simulate`'s of the same config at that speed to the last digit printed (the same
/// crossing), which is not the moving forces' (they differ by 2–25 % near resonance);
/// the passengers' and wheels' columns are there, in the JSON and in report.md.
#[test]
fn assess_runs_the_envelope_as_coaches() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cfg = write(
        d,
        "design.toml",
        &format!("{DESIGN}[assess]\ntrains = [\"HSLM-A1\"]\nspeeds = [88.0, 90.0]\n"),
    );
    let out = d.join("out");
    let v = json(&[
        "assess",
        "--config",
        &cfg,
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    let forces = write(
        d,
        "forces.toml",
        &DESIGN.replace("model = \"interaction\"\n", ""),
    );
    for row in v["speeds"].as_array().unwrap() {
        let speed = row["speed"].as_f64().unwrap();
        let s = format!("{speed}");
        let sim = json(&["simulate", "--config", &cfg, "--speed", &s, "--json"]);
        let mf = json(&["simulate", "--config", &forces, "--speed", &s, "--json"]);
        let with = &row["with"];
        assert_eq!(with["max_deck_acceleration"], sim["max_deck_acceleration"]);
        assert_eq!(
            with["max_car_body_acceleration_m_s2"],
            sim["max_car_body_acceleration_m_s2"]
        );
        assert_eq!(with["min_wheel_load_ratio"], sim["min_wheel_load_ratio"]);
        let (a, b) = (
            with["max_deck_acceleration"].as_f64().unwrap(),
            mf["max_deck_acceleration"].as_f64().unwrap(),
        );
        assert!((a / b - 1.0).abs() > 1e-3, "{a} vs moving forces {b}");
        let without = &row["without"];
        assert!(without["max_car_body_acceleration_m_s2"].as_f64().unwrap() > 0.0);
        assert!(without["min_wheel_load_ratio"].as_f64().unwrap() < 1.0);
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## Passengers and wheels"), "{report}");
}

/// `run` of a `bridge-tmd` envelope of two interacting trains with the car-body
/// objective: its best cost is the details' car-body acceleration of the worst crossing,
/// which names its train; the wheel loads and comfort level are reported, the road
/// bridge's DAF limit is not.
#[test]
fn run_optimises_an_envelope_of_interacting_trains() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(
        dir.path(),
        "run.toml",
        "seed = 3\n[optimizer]\nname = \"random\"\npopulation = 3\n[budget]\nmax_evaluations = 3\n\
         [problem]\nname = \"bridge-tmd\"\nobjective = \"car-body-acceleration\"\n\
         trains = [\"HSLM-A1\", \"HSLM-A2\"]\nspeeds = [70.0]\ndt = 0.001\ntail_s = 0.2\n\
         [problem.bridge]\nspan = 20.0\nelements = 20\nyoungs_modulus = 3.5e10\ninertia = 0.695\n\
         area = 6.0\ndensity = 2500.0\ndamping = \"modal\"\ndamping_ratio = 0.01\nmodes = 3\n\
         [problem.vehicle]\ntype = \"train\"\nmodel = \"interaction\"\ncoach = \"shinkansen-300\"\n\
         [[problem.tmd]]\nnode = 11\nmass = 9000.0\nk_bounds = [4e6, 1.2e7]\nc_bounds = [2e4, 1e5]\n",
    );
    let v = json(&["run", "--config", &cfg, "--json"]);
    // The problem's details are fields of the run's document.
    let details = &v;
    assert_eq!(details["crossings"], 2);
    assert!(["HSLM-A1", "HSLM-A2"].contains(&details["worst_train"].as_str().unwrap()));
    assert_eq!(v["best_cost"], details["max_car_body_acceleration_m_s2"]);
    let q = details["min_wheel_load_ratio"].as_f64().unwrap();
    assert!(q > 0.0 && q < 1.0, "{q}");
    assert_eq!(details["wheel_contact_lost"], false);
    assert!(details["car_body_comfort"].is_string());
    assert!(details["code_limit_daf"].is_null());
}
