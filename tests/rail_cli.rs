//! Railway bridges and continuous spans from the command line: `simulate` with trains,
//! convoys and speed sweeps, their JSON fields (a public contract), the resonance speeds
//! of a regular train, and their input errors (one line, exit code 2).

mod common;

use std::path::Path;

use common::{assert_input_error, json, write};
use serde_json::Value;

/// The span of `configs/rail-hslm-tmd.toml`: 20 m, f₁ = 5.0 Hz, 1% modal damping.
const SPAN: &str = "[bridge]
span = 20.0
elements = 40
youngs_modulus = 3.5e10
inertia = 0.695
area = 6.0
density = 2500.0
damping = \"modal\"
damping_ratio = 0.01
";

/// Two continuous spans with a convoy of two trucks: the supports, spans and deck
/// acceleration are in the JSON; the supports are the end nodes and the node between
/// the spans (`1 + elements of the first span`).
#[test]
fn a_convoy_on_two_spans_reports_its_supports() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(
        dir.path(),
        "convoy.toml",
        "speed = 20.0\n[bridge]\nspans = [15.0, 20.0]\nelements_per_span = 10\n\
         [[vehicles]]\ntype = \"truck\"\n[[vehicles]]\ntype = \"truck\"\ngap = 10.0\n",
    );
    let v = json(&["simulate", "--config", &cfg, "--json"]);
    assert_eq!(v["support_nodes"], serde_json::json!([1, 11, 21]));
    assert_eq!(v["spans_m"], serde_json::json!([15.0, 20.0]));
    assert_eq!(v["min_contact_force_n"].as_array().unwrap().len(), 6);
    assert!(v["max_deck_acceleration"].as_f64().unwrap() > 0.0);
    assert_eq!(v["acceleration_cutoff_hz"], Value::Null);
    // The midspan responses are read at the middle of the longest span (node 16).
    let node = v["max_deck_acceleration_node"].as_u64().unwrap();
    assert!((2..=20).contains(&node) && node != 11, "{node}");
}

/// A train of 20 equal axles 10 m apart excites the span's first mode in resonance at
/// v = f₁·d/i (the load repeats every d/v seconds): the sweep's deck acceleration peaks
/// within 2% of 50 m/s (i = 1) and of 25 m/s (i = 2), the theory's speeds for f₁ = 5.0
/// Hz (read from the same JSON); 2% is four sweep steps, and damping and the finite
/// train move a peak by less.
#[test]
fn a_regular_train_resonates_at_f1_d_over_i() {
    let dir = tempfile::tempdir().unwrap();
    let axles: String = (0..20).map(|i| format!("{},1.5e5\n", i * 10)).collect();
    let file = write(dir.path(), "axles.csv", &format!("position,load\n{axles}"));
    let cfg = write(
        dir.path(),
        "train.toml",
        &format!(
            "dt = 0.002\n{SPAN}[road]\nclass = \"smooth\"\n[vehicle]\ntype = \"train\"\naxles_file = \"{file}\"\n"
        ),
    );
    let v = json(&[
        "simulate",
        "--config",
        &cfg,
        "--json",
        "--speed-range",
        "20:60:0.25",
    ]);
    let f1 = v["bridge_frequencies_hz"][0].as_f64().unwrap();
    assert!((f1 - 5.0).abs() < 0.01, "{f1}");
    let rows: Vec<(f64, f64)> = v["sweep"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["speed"].as_f64().unwrap(),
                r["max_deck_acceleration"].as_f64().unwrap(),
            )
        })
        .collect();
    assert_eq!(rows.len(), 161);
    for i in [1.0, 2.0] {
        let v_res = f1 * 10.0 / i;
        let near: Vec<&(f64, f64)> = rows
            .iter()
            .filter(|(s, _)| (s / v_res - 1.0).abs() < 0.15)
            .collect();
        let peak = near.iter().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
        assert!(
            (peak.0 / v_res - 1.0).abs() < 0.02,
            "i = {i}: peak at {} m/s, theory {v_res} m/s",
            peak.0
        );
    }
    let m = &v["sweep_maxima"]["max_deck_acceleration"];
    assert!(
        (m["speed"].as_f64().unwrap() / (f1 * 10.0) - 1.0).abs() < 0.02,
        "{m}"
    );
}

#[test]
fn bad_railway_input_is_one_line_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = "[vehicle]\ntype = \"force\"\nload = 1e5\n";
    for (name, text, needles) in [
        ("empty.toml", format!("[bridge]\nspans = []\n{base}"), vec!["bridge.spans", "at least one span"]),
        ("neg.toml", format!("[bridge]\nspans = [10.0, -5.0]\n{base}"), vec!["bridge.spans[1]", "-5"]),
        (
            "train.toml",
            "[vehicle]\ntype = \"train\"\ntrain = \"HSLM-A11\"\n".to_string(),
            vec!["vehicle", "HSLM-A11"],
        ),
        (
            "gap.toml",
            "[[vehicles]]\ntype = \"force\"\nload = 1e5\n[[vehicles]]\ntype = \"force\"\nload = 1e5\ngap = -1.0\n".to_string(),
            vec!["vehicles[1].gap", "-1"],
        ),
        (
            "support.toml",
            format!("[bridge]\nspans = [10.0, 10.0]\nelements_per_span = 10\n{base}[[tmd]]\nnode = 11\nmass = 1e3\nk = 1e6\nc = 1e3\n"),
            vec!["tmd[0].node", "support"],
        ),
    ] {
        let cfg = write(d, name, &text);
        assert_input_error(&["simulate", "--config", &cfg], &needles);
    }
    for (name, csv, needle) in [
        (
            "neg.csv",
            "position,load\n0,1e5\n3,-2\n",
            "load must be positive",
        ),
        (
            "unsorted.csv",
            "position,load\n0,1e5\n5,1e5\n3,1e5\n",
            "ascending",
        ),
    ] {
        let file = write(d, name, csv);
        let cfg = write(
            d,
            &format!("{name}.toml"),
            &format!("[vehicle]\ntype = \"train\"\naxles_file = \"{file}\"\n"),
        );
        assert_input_error(
            &["simulate", "--config", &cfg],
            &["vehicle.axles_file", name, needle],
        );
    }
    for (range, needle) in [("40:120:0", "step must be positive"), ("120:40:5", "above")] {
        assert_input_error(
            &["simulate", "--speed-range", range],
            &["--speed-range", needle],
        );
    }
}

/// `assess` on a rail design (one train, a few speeds) and on a road design (two fresh
/// roads per class): the JSON's sections, the verdict against the right limit, and the
/// report's files. The TMD tuned to the span (Den Hartog) lowers the envelope's worst
/// deck acceleration near resonance; a design without TMDs is an input error.
#[test]
fn assess_judges_rail_and_road_designs() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let rail = write(
        d,
        "rail.toml",
        &format!(
            "dt = 0.002\n{SPAN}modes = 3\n[vehicle]\ntype = \"train\"\ntrain = \"HSLM-A1\"\n\
             [road]\nclass = \"smooth\"\n[[tmd]]\nnode = 21\nmass = 9000.0\nk = 7.9e6\nc = 6.8e4\n\
             [assess]\ntrains = [\"HSLM-A1\"]\nspeeds = {{ from = 85.0, to = 95.0, step = 5.0 }}\n"
        ),
    );
    let out = d.join("rail-out");
    let v = json(&[
        "assess",
        "--config",
        &rail,
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(v["kind"], "rail");
    assert_eq!(v["limit"], 3.5);
    assert_eq!(v["speeds"].as_array().unwrap().len(), 3);
    assert_eq!(v["detuning"].as_array().unwrap().len(), 9);
    let (without, with) = (
        v["worst_without"][0].as_f64().unwrap(),
        v["worst_with"][0].as_f64().unwrap(),
    );
    assert!(with < 0.5 * without, "{with} vs {without}");
    assert!(v["verdict"].as_str().unwrap().contains("deck acceleration"));
    for f in ["report.md", "assess.json", "speed.svg", "detuning.svg"] {
        assert!(out.join(f).exists(), "{f}");
    }
    assert!(v.get("single_tmd").is_none(), "one TMD has no comparison");

    // Two TMDs are set against one Den Hartog TMD of their mass, detuned alike.
    let two = write(
        d,
        "two.toml",
        &format!(
            "dt = 0.002\n{SPAN}modes = 3\n[vehicle]\ntype = \"train\"\ntrain = \"HSLM-A1\"\n\
             [road]\nclass = \"smooth\"\n[[tmd]]\nnode = 19\nmass = 4500.0\nk = 3.6e6\nc = 3.0e4\n\
             [[tmd]]\nnode = 21\nmass = 4500.0\nk = 4.3e6\nc = 3.0e4\n\
             [assess]\ntrains = [\"HSLM-A1\"]\nspeeds = {{ from = 85.0, to = 95.0, step = 5.0 }}\n"
        ),
    );
    let out = d.join("two-out");
    let v = json(&[
        "assess",
        "--config",
        &two,
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    let one = &v["single_tmd"];
    assert_eq!(
        (one["node"].as_u64(), one["mass"].as_f64()),
        (Some(21), Some(9000.0))
    );
    assert_eq!(one["tuning"], "den-hartog");
    let rows = one["detuning"].as_array().unwrap();
    assert_eq!(rows.len(), 9);
    let nominal = rows
        .iter()
        .find(|r| r["frequency_factor"] == 1.0 && r["damping_factor"] == 1.0)
        .unwrap();
    assert_eq!(nominal["response"], one["worst"][0]);
    // Den Hartog's TMD of 9 t tames the resonance as the rail design above does.
    assert!(one["worst"][0].as_f64().unwrap() < 0.5 * without);
    // Three speeds, one train: no TMDs, the design and its 8 variants, the single TMD and its 8.
    assert_eq!(v["crossings"], 3 * 19);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("## Against one TMD of the same mass"), "{md}");

    let road = write(
        d,
        "road.toml",
        "[[tmd]]\nnode = 18\nmass = 4498.2\nk = 1.696e7\nc = 8.05e4\n\
         [assess]\nroads = 2\nspeeds = [20.0, 25.0]\n",
    );
    let v = json(&["assess", "--config", &road, "--json"]);
    assert_eq!(v["kind"], "road");
    assert!((v["limit"].as_f64().unwrap() - 1.281).abs() < 1e-12);
    let roads = v["roads"].as_array().unwrap();
    assert_eq!(roads.len(), 5);
    assert_eq!(roads[0]["daf_with"].as_array().unwrap().len(), 2);

    let bare = write(d, "bare.toml", "speed = 25.0\n");
    assert_input_error(&["assess", "--config", &bare], &["tmd", "no [[tmd]]"]);
    let typo = write(
        d,
        "typo.toml",
        "[[tmd]]\nnode = 18\nmass = 1.0\nk = 1.0\nc = 1.0\n[assess]\nroad = 3\n",
    );
    assert_input_error(&["assess", "--config", &typo], &["assess", "road"]);
}

/// `configs/rail-hslm-tmd.toml` as shipped, on two trains and three speeds with 12
/// evaluations: an envelope run reports its crossings and worst case, and the design it
/// finds (seeded with Den Hartog) lowers the worst deck acceleration below the
/// no-TMD envelope's.
#[test]
fn the_rail_config_optimises_an_envelope() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/rail-hslm-tmd.toml"),
    )
    .unwrap();
    let small = text
        .replace(
            "speeds = { from = 40.0, to = 120.0, step = 2.5 }",
            "speeds = [85.0, 90.0, 95.0]",
        )
        .replace("max_evaluations = 300", "max_evaluations = 12");
    let small = first_two_trains(&small);
    let cfg = write(dir.path(), "rail.toml", &small);
    let v = json(&["run", "--config", &cfg, "--json"]);
    assert_eq!(v["crossings"], 6);
    assert!(["HSLM-A1", "HSLM-A2"].contains(&v["worst_train"].as_str().unwrap()));
    assert!([85.0, 90.0, 95.0].contains(&v["worst_speed"].as_f64().unwrap()));
    assert_eq!(v["best_cost"], v["max_deck_acceleration"]);
    // Without the TMD (k = c = 0 is a TMD that does nothing but ride along).
    let sim = write(
        dir.path(),
        "sim.toml",
        &format!("dt = 0.002\n{SPAN}modes = 3\n[vehicle]\ntype = \"train\"\ntrain = \"HSLM-A1\"\n[road]\nclass = \"smooth\"\n"),
    );
    let bare = json(&[
        "simulate",
        "--config",
        &sim,
        "--json",
        "--speed-range",
        "85:95:5",
    ]);
    let without = bare["sweep_maxima"]["max_deck_acceleration"]["value"]
        .as_f64()
        .unwrap();
    assert!(
        v["best_cost"].as_f64().unwrap() < 0.5 * without,
        "{} vs {without}",
        v["best_cost"]
    );
}

/// The config's train list cut to its first two trains.
fn first_two_trains(text: &str) -> String {
    let start = text.find("trains = [").unwrap();
    let end = start + text[start..].find(']').unwrap() + 1;
    format!(
        "{}trains = [\"HSLM-A1\", \"HSLM-A2\"]{}",
        &text[..start],
        &text[end..]
    )
}

/// Every shipped simulation config (`configs/simulate/`: bridges, buildings, the
/// oscillator, footbridges) and design (`configs/designs/`) simulates; the convoy's two trucks report
/// six axles.
#[test]
fn shipped_simulation_configs_simulate() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs");
    let mut n = 0;
    for sub in ["simulate", "designs"] {
        for e in std::fs::read_dir(root.join(sub)).unwrap() {
            let p = e.unwrap().path();
            let v = json(&["simulate", "--config", p.to_str().unwrap(), "--json"]);
            // A building reports per-floor responses, the oscillator its peak, a
            // footbridge its crowd accelerations, a bridge its d_max.
            let response = if v["domain"].is_string() {
                v["frequencies_hz"][0].as_f64().unwrap()
            } else if let Some(peak) = v["peak_amplification"].as_f64() {
                peak
            } else if let Some(a) = v["max_vertical_acceleration_m_s2"].as_f64() {
                a
            } else {
                v["dynamic_max_mm"].as_f64().unwrap()
            };
            assert!(response > 0.0, "{}", p.display());
            if p.ends_with("convoy-two-trucks.toml") {
                assert_eq!(v["min_contact_force_n"].as_array().unwrap().len(), 6);
            }
            n += 1;
        }
    }
    assert!(n >= 6, "{n}");
}

/// `additional_damping = "en1991-2"` adds EN 1991-2's Δζ (Figure 6.15) for the 15 m
/// spans of the two-span example: 0.6527 %, reported beside ζ, and the HSLM-A4 sweep's
/// resonant deck acceleration equals the one with ζ + Δζ written by hand
/// (0.0135 + 0.006527196652719662, to 1e-12 of the peak: the same ζ to rounding), and
/// is lower than without it by more than 15 %.
#[test]
fn additional_damping_is_the_hand_written_total() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("configs/simulate/two-span-hslm.toml").unwrap();
    let with = write(
        dir.path(),
        "dz.toml",
        &text.replace(
            "damping_ratio = 0.0135",
            "damping_ratio = 0.0135\nadditional_damping = \"en1991-2\"",
        ),
    );
    let by_hand = write(
        dir.path(),
        "hand.toml",
        &text.replace(
            "damping_ratio = 0.0135",
            "damping_ratio = 0.020027196652719662",
        ),
    );
    let peak = |f: &str| {
        let v = json(&[
            "simulate",
            "--json",
            "--config",
            f,
            "--speed-range",
            "50:80:2.5",
        ]);
        let a = v["sweep"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["max_deck_acceleration"].as_f64().unwrap())
            .fold(0.0, f64::max);
        (a, v)
    };
    let (a, v) = peak(&with);
    assert_eq!(v["damping_ratio_used"], 0.0135);
    let dz = v["additional_damping_ratio"].as_f64().unwrap();
    assert!((dz - 0.006527196652719662).abs() < 1e-15, "{dz}");
    let (hand, h) = peak(&by_hand);
    assert_eq!(h["additional_damping_ratio"], 0.0);
    assert!((a - hand).abs() <= 1e-12 * hand, "{a} vs {hand}");
    let (bare, _) = peak("configs/simulate/two-span-hslm.toml");
    assert!(a < 0.85 * bare, "{a} vs {bare}");
}

/// `damping_ratio = "en1991-2"` with `material` is Table 6.6's lower bound for the span:
/// on the two 15 m prestressed spans 1.0 + 0.07·(20 − 15) = 1.35 % (the value the config
/// writes by hand), reported with its rule; the sweep equals the hand-written one to
/// 1e-12 of the peak (the same ζ to rounding). A rule without its material, a material
/// without the rule and an unknown rule are one-line errors naming the field.
#[test]
fn table_6_6_damping_is_the_hand_written_ratio() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("configs/simulate/two-span-hslm.toml").unwrap();
    let rule = write(
        dir.path(),
        "t66.toml",
        &text.replace(
            "damping_ratio = 0.0135",
            "damping_ratio = \"en1991-2\"\nmaterial = \"prestressed\"",
        ),
    );
    let sweep = |f: &str| {
        json(&[
            "simulate",
            "--json",
            "--config",
            f,
            "--speed-range",
            "60:75:2.5",
        ])
    };
    let peak = |v: &Value| {
        v["sweep"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["max_deck_acceleration"].as_f64().unwrap())
            .fold(0.0, f64::max)
    };
    let v = sweep(&rule);
    let zeta = v["damping_ratio_used"].as_f64().unwrap();
    assert!((zeta - 0.0135).abs() < 1e-15, "{zeta}");
    assert_eq!(
        v["damping_rule"],
        "EN 1991-2 Table 6.6, prestressed, L = 15 m"
    );
    let hand = sweep("configs/simulate/two-span-hslm.toml");
    assert_eq!(hand["damping_rule"], Value::Null);
    let (a, b) = (peak(&v), peak(&hand));
    assert!((a - b).abs() <= 1e-12 * b, "{a} vs {b}");

    for (from, to, needles) in [
        (
            "damping_ratio = 0.0135",
            "damping_ratio = \"en1991-2\"",
            &["bridge.material", "Table 6.6"][..],
        ),
        (
            "damping_ratio = 0.0135",
            "damping_ratio = 0.0135\nmaterial = \"steel\"",
            &["bridge.material", "\"steel\""][..],
        ),
        (
            "damping_ratio = 0.0135",
            "damping_ratio = \"table\"",
            &["damping_ratio", "\"table\""][..],
        ),
        (
            "damping_ratio = 0.0135",
            "damping_ratio = \"en1991-2\"\nmaterial = \"wood\"",
            &["material", "wood"][..],
        ),
    ] {
        let f = write(dir.path(), "bad.toml", &text.replace(from, to));
        assert_input_error(&["simulate", "--config", &f], needles);
    }
}

/// A sweep by superposition (the default for a train) gives the step-by-step rows to
/// 1e-9 of each value, and says which it used; `superposition = true` with a road
/// vehicle on tyres is a one-line error naming it. `evaluate` of the HSLM envelope
/// problem gives the step-by-step cost to 1e-9 and reports `superposition`.
#[test]
fn superposition_is_the_step_by_step_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("configs/simulate/two-span-hslm.toml").unwrap();
    let off = write(
        dir.path(),
        "off.toml",
        &format!("superposition = false\n{text}"),
    );
    let sweep = |f: &str| {
        json(&[
            "simulate",
            "--json",
            "--config",
            f,
            "--speed-range",
            "55:80:5",
        ])
    };
    let (on, step) = (sweep("configs/simulate/two-span-hslm.toml"), sweep(&off));
    assert_eq!(on["superposition"], true);
    assert_eq!(step["superposition"], false);
    let (a, b) = (
        on["sweep"].as_array().unwrap(),
        step["sweep"].as_array().unwrap(),
    );
    assert_eq!(a.len(), 6);
    for (x, y) in a.iter().zip(b) {
        for key in [
            "dynamic_max_mm",
            "daf",
            "max_deck_acceleration",
            "end_rotation_rad",
            "max_moment_knm",
            "phi_prime_dyn_deflection",
            "phi_prime_dyn_end_rotation",
            "phi_prime_dyn_moment",
        ] {
            let (x, y) = (x[key].as_f64().unwrap(), y[key].as_f64().unwrap());
            assert!((x - y).abs() <= 1e-9 * y.abs(), "{key}: {x} vs {y}");
        }
    }
    let single = json(&[
        "simulate",
        "--json",
        "--config",
        "configs/simulate/two-span-hslm.toml",
    ]);
    assert_eq!(single["superposition"], false);
    let road = write(dir.path(), "road.toml", "superposition = true\n");
    assert_input_error(
        &["simulate", "--config", &road, "--speed-range", "20:25:5"],
        &["superposition", "moving forces"],
    );

    let rail = std::fs::read_to_string("configs/rail-hslm-tmd.toml").unwrap();
    let small = first_two_trains(&rail).replace(
        "speeds = { from = 40.0, to = 120.0, step = 2.5 }",
        "speeds = { from = 100.0, to = 120.0, step = 10.0 }",
    );
    let points = write(dir.path(), "x.csv", "7.9e6,6.3e4\n");
    let cost = |cfg: &str| {
        let f = write(dir.path(), "p.toml", cfg);
        json(&["evaluate", "--json", "--config", &f, "--points", &points])
    };
    let on = cost(&small);
    let off = cost(&small.replace(
        "seed_classical = true",
        "seed_classical = true\nsuperposition = false",
    ));
    let c = |v: &Value| v["costs"][0].as_f64().unwrap();
    assert_eq!(on["metrics"][0]["superposition"], true);
    assert_eq!(off["metrics"][0]["superposition"], false);
    assert!((c(&on) - c(&off)).abs() <= 1e-9 * c(&off), "{on} vs {off}");
}

/// A real train by name is its axle table: `train = "ICE2"` sweeps as the same table
/// written to an `axles_file` (bit for bit: the same loads at the same positions), and
/// an unknown name is a one-line error listing the known ones.
#[test]
fn a_real_train_by_name_is_its_axle_table() {
    use tmdopt::problems::bridge::model::train::RealTrain;
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("configs/simulate/two-span-hslm.toml").unwrap();
    let named = write(
        dir.path(),
        "ice2.toml",
        &text.replace("train = \"HSLM-A4\"", "train = \"ICE2\""),
    );
    let csv: String = std::iter::once("position,load\n".to_string())
        .chain(
            RealTrain::Ice2
                .axles()
                .iter()
                .map(|(x, p)| format!("{x:?},{p:?}\n")),
        )
        .collect();
    let table = write(dir.path(), "ice2.csv", &csv);
    let file = write(
        dir.path(),
        "file.toml",
        &text.replace("train = \"HSLM-A4\"", &format!("axles_file = {:?}", table)),
    );
    let sweep = |f: &str| {
        json(&[
            "simulate",
            "--json",
            "--config",
            f,
            "--speed-range",
            "60:70:5",
        ])["sweep"]
            .clone()
    };
    assert_eq!(sweep(&named), sweep(&file));
    let bad = write(
        dir.path(),
        "bad.toml",
        &text.replace("train = \"HSLM-A4\"", "train = \"TGV\""),
    );
    assert_input_error(
        &["simulate", "--config", &bad],
        &["TGV", "ICE2", "Talgo350"],
    );
}

/// `load_distribution` on the two-span HSLM config runs and lowers the sweep's deck
/// acceleration (observed 11 % with the rails: the deck acceleration holds the modes up
/// to 30 Hz, whose short waves the spread averages out); the
/// keys it needs or does not use are one-line errors naming them, and a vehicle on tyres
/// is refused.
#[test]
fn load_distribution_is_checked_and_applied() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("configs/simulate/two-span-hslm.toml").unwrap();
    let with = |extra: &str| {
        text.replace(
            "damping_ratio = 0.0135",
            &format!("damping_ratio = 0.0135\n{extra}"),
        )
    };
    let peak = |f: &str| {
        json(&[
            "simulate",
            "--json",
            "--config",
            f,
            "--speed-range",
            "60:70:5",
        ])["sweep_maxima"]["max_deck_acceleration"]["value"]
            .as_f64()
            .unwrap()
    };
    let point = peak("configs/simulate/two-span-hslm.toml");
    let rails = peak(&write(
        dir.path(),
        "r.toml",
        &with("load_distribution = \"rails\""),
    ));
    let ballast = peak(&write(
        dir.path(),
        "b.toml",
        &with(
            "load_distribution = \"rails-and-ballast\"\nsleeper_width = 0.3\nballast_depth = 0.35",
        ),
    ));
    assert!(rails < point && rails > 0.8 * point, "{rails} vs {point}");
    assert!(ballast < rails, "{ballast} vs {rails}");
    for (extra, needles) in [
        (
            "load_distribution = \"rails-and-ballast\"",
            &["bridge.sleeper_width"][..],
        ),
        (
            "sleeper_width = 0.3",
            &["bridge.sleeper_width", "rails-and-ballast"][..],
        ),
        (
            "load_distribution = \"rails\"\nsleeper_spacing = -0.6",
            &["bridge.sleeper_spacing"][..],
        ),
        (
            "load_distribution = \"sleepers\"",
            &["load_distribution", "sleepers"][..],
        ),
    ] {
        let f = write(dir.path(), "bad.toml", &with(extra));
        assert_input_error(&["simulate", "--config", &f], needles);
    }
    let truck = write(
        dir.path(),
        "truck.toml",
        "[bridge]\nload_distribution = \"rails\"\n",
    );
    assert_input_error(
        &["simulate", "--config", &truck],
        &["bridge.load_distribution", "tyre"],
    );
}
