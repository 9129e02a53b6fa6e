//! The multi-objective bridge problem against the single-objective one it wraps: the same
//! crossing gives the same numbers, the ratios map to the right k and c, a vanishing TMD
//! gives the bridge without TMD, and bad settings name their field.

use crate::bridge::config::BridgeTmdConfig;
use crate::build::NoFiles;
use tmdopt_algorithms::Problem;

fn config(objectives: &[&str], mass_bounds: Option<[f64; 2]>) -> BridgeTmdConfig {
    let mut v = serde_json::json!({ "objectives": objectives, "scenario": 3 });
    if let Some(m) = mass_bounds {
        v["mass_bounds"] = serde_json::json!(m);
    }
    serde_json::from_value(v).unwrap()
}

fn front(objectives: &[&str], mass_bounds: Option<[f64; 2]>) -> Box<dyn Problem> {
    config(objectives, mass_bounds)
        .build_problem(0, &NoFiles)
        .unwrap()
}

/// Scenario 3's three TMDs share the total mass in thirds; k = m (f ω₁)², c = 2 ζ m f ω₁.
#[test]
fn ratios_give_the_tmds() {
    let c = config(&["tmd-mass", "dynamic-max"], Some([0.01, 0.06]));
    let p = front(&["tmd-mass", "dynamic-max"], Some([0.01, 0.06]));
    let beam = c.bridge.check().unwrap();
    let (w1, mass) = (beam.omega1(), beam.total_mass());
    assert_eq!(p.dim(), 7);
    assert_eq!(p.bounds()[0].lower, 0.01 * mass);
    assert_eq!(p.bounds()[0].upper, 0.06 * mass);
    assert_eq!(
        p.variable_names(),
        [
            "tmd_mass",
            "tmd[0].f",
            "tmd[0].zeta",
            "tmd[1].f",
            "tmd[1].zeta",
            "tmd[2].f",
            "tmd[2].zeta"
        ]
    );
    let x = [4500.0, 0.9, 0.1, 1.0, 0.2, 1.1, 0.05];
    let d = p.details(&x);
    for (i, (f, z)) in [(0.9, 0.1), (1.0, 0.2), (1.1, 0.05)]
        .into_iter()
        .enumerate()
    {
        let m = d[&format!("tmd[{i}].mass_kg")].as_f64().unwrap();
        assert!((m - 1500.0).abs() < 1e-9);
        let k = d[&format!("tmd[{i}].k_n_m")].as_f64().unwrap();
        assert!((k - m * (f * w1) * (f * w1)).abs() <= 1e-9 * k);
        let cc = d[&format!("tmd[{i}].c_ns_m")].as_f64().unwrap();
        assert!((cc - 2.0 * z * m * f * w1).abs() <= 1e-9 * cc);
    }
}

/// The front's objectives at a design are the single-objective problem's numbers at the
/// same TMDs (d_max in mm, stroke in mm), bit for bit: one crossing, one code path.
#[test]
fn objectives_are_the_crossing_s_numbers() {
    let p = front(&["dynamic-max", "stroke", "daf"], None);
    let x = [0.97, 0.1, 1.0, 0.12, 1.03, 0.08];
    let f = p.evaluate_multi(&x).unwrap().objectives;
    let single: BridgeTmdConfig =
        serde_json::from_value(serde_json::json!({ "scenario": 3 })).unwrap();
    let single = single.build(&NoFiles).unwrap();
    let w1 = single.crossing().beam().omega1();
    let kc: Vec<f64> = x
        .chunks(2)
        .zip(single.tmd_specs())
        .flat_map(|(fz, t)| {
            let w = fz[0] * w1;
            [t.mass * w * w, 2.0 * fz[1] * t.mass * w]
        })
        .collect();
    let perf = single.performance(&kc).unwrap();
    assert_eq!(f[0], perf.d_max * 1e3);
    assert_eq!(f[1], perf.max_stroke * 1e3);
    assert_eq!(f[2], perf.daf);
}

/// A TMD of vanishing mass leaves the bridge as it is: d_max within 1e-6 relative of the
/// crossing without TMD (the TMD's force is of the order of its mass ratio, 1e-9).
#[test]
fn a_vanishing_tmd_is_no_tmd() {
    let p = front(&["tmd-mass", "dynamic-max"], Some([1e-9, 0.05]));
    let tiny = p.bounds()[0].lower;
    let f = p
        .evaluate_multi(&[tiny, 1.0, 0.1, 1.0, 0.1, 1.0, 0.1])
        .unwrap()
        .objectives;
    let single: BridgeTmdConfig =
        serde_json::from_value(serde_json::json!({ "scenario": 3 })).unwrap();
    let bare = single
        .build(&NoFiles)
        .unwrap()
        .performances(&[], false)
        .unwrap()[0]
        .d_max
        * 1e3;
    assert!((f[1] - bare).abs() < 1e-6 * bare, "{} vs {bare}", f[1]);
}

/// Bad settings: one-line errors naming the field.
#[test]
fn bad_settings_name_the_field() {
    let err = |v: serde_json::Value| -> String {
        match serde_json::from_value::<BridgeTmdConfig>(v) {
            Ok(c) => c
                .build_problem(0, &NoFiles)
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default(),
            Err(e) => e.to_string(),
        }
    };
    use serde_json::json;
    assert_eq!(
        err(json!({"objectives": []})),
        "objectives: needs at least 2 objectives, got 0 (one goes in `objective`)"
    );
    assert_eq!(
        err(json!({"objectives": ["tmd-mass", "daf"]})),
        "mass_bounds: required by objective \"tmd-mass\": [min, max] total TMD mass as fractions of the bridge's mass (e.g. [0.005, 0.10])"
    );
    assert_eq!(
        err(json!({"objectives": ["tmd-mass", "daf"], "mass_bounds": [0.1, 0.05]})),
        "mass_bounds: min 0.1 > max 0.05"
    );
    assert_eq!(
        err(json!({"objectives": ["tmd-mass", "daf"], "mass_bounds": [0.0, 0.05]})),
        "mass_bounds: min must be > 0, got 0"
    );
    assert_eq!(
        err(json!({"objectives": ["daf", "daf"]})),
        "objectives[1]: \"daf\" is listed twice"
    );
    assert!(err(json!({"objectives": ["daf", "weight"]})).starts_with("unknown variant `weight`"));
    assert_eq!(
        err(json!({"objectives": ["daf", "stroke"], "damping_ratio_bounds": [0.3, 0.1]})),
        "damping_ratio_bounds: min 0.3 > max 0.1"
    );
    assert_eq!(
        err(json!({"objectives": ["deck-acceleration", "stroke"], "uncertainty": {"samples": 4}})),
        "objectives: \"deck-acceleration\" is not available with [problem.uncertainty]"
    );
}
