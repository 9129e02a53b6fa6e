//! Limits as constraints on a building: the schema and its errors; each constraint is
//! the report's own measure over its limit (RMS for stationary motion, peak for
//! records); and the check the issue names, on the building: a stroke-limited design by
//! constraint meets its limit with the constraint active, where the `stroke-limited`
//! penalty at the same budget ends beyond it.

use tmdopt_algorithms::{RunResult, SingleObjective};

use crate::build::{params_from, BuildContext, NoFiles};
use crate::building::problem::BuildingTmd;
use crate::test_support::optimise;

fn run(p: &BuildingTmd) -> RunResult {
    optimise(p, "cma-es", 1500, 0)
}
use crate::building::tmd_config::BuildingTmdConfig;

/// The 10-storey building of Sadek et al. (`configs/building-sadek10.toml`) under
/// stationary Kanai–Tajimi ground motion with one 3 % roof TMD, `extra` merged into
/// `[problem]`.
fn sadek(extra: serde_json::Value) -> Result<BuildingTmd, String> {
    let mut v = serde_json::json!({
        "building": {
            "masses": [179e3, 170e3, 161e3, 152e3, 143e3, 134e3, 125e3, 116e3, 107e3, 98e3],
            "stiffnesses": [62.47e6, 59.26e6, 56.14e6, 53.02e6, 49.91e6, 46.79e6, 43.67e6, 40.55e6, 37.43e6, 34.31e6],
            "damping": "modal", "damping_ratio": 0.05
        },
        "excitation": {"type": "kanai-tajimi", "s0": 1e-3, "omega_g": 15.6, "zeta_g": 0.6},
        "tmd": [{"floor": 10, "mass": 41550.0, "k_bounds": [0.0, 2e6], "c_bounds": [0.0, 2e5]}]
    });
    for (k, x) in extra.as_object().unwrap() {
        v[k] = x.clone();
    }
    let cfg: BuildingTmdConfig = params_from(&v).map_err(|e| e.to_string())?;
    let ctx = BuildContext {
        seed: 0,
        files: &NoFiles,
    };
    BuildingTmd::new(&cfg, &ctx).map_err(|e| e.to_string())
}

#[test]
fn bad_limits_name_the_key() {
    let e = sadek(serde_json::json!({"constraints": {"max_stroke_mm": -3.0}})).unwrap_err();
    assert_eq!(
        e,
        "constraints.max_stroke_mm: must be a positive finite limit, got -3"
    );
    let e = sadek(serde_json::json!({"constraints": {"max_drift_ratio": 0.01}})).unwrap_err();
    assert_eq!(
        e,
        "constraints.max_drift_ratio: needs the storey heights: give building.heights (m)"
    );
    let e = sadek(serde_json::json!({"constraints": {"max_mass": 4e4}})).unwrap_err();
    assert!(
        e.starts_with("constraints.max_mass: limits a mass no design changes"),
        "{e}"
    );
    let e = sadek(serde_json::json!({"constraints": {"stroke": 1.0}})).unwrap_err();
    assert!(e.contains("unknown field `stroke`"), "{e}");
}

/// Each constraint is the measure the report gives of the same design (every response
/// row computed) over its limit, minus one, to 1e-12 (the same values divided): RMS
/// values under stationary motion; under records, the peaks, by the problem's statistic
/// over them (here the mean of 3). A record's evaluation computes only the rows the
/// objective and the limits read, so a limit whose rows were left out would read 0 and
/// fail by a factor, not a rounding.
#[test]
fn constraints_are_the_reports_measures() {
    let limits = serde_json::json!({
        "max_stroke_mm": 100.0, "max_top_displacement_mm": 30.0,
        "max_drift_mm": 4.0, "max_acceleration_m_s2": 2.0
    });
    let records = serde_json::json!({
        "type": "synthetic", "spectrum": "kanai-tajimi", "s0": 1e-3, "omega_g": 15.6,
        "zeta_g": 0.6, "records": 3, "duration": 10.0, "dt": 0.01, "envelope": "jennings",
        "t1": 2.0, "t2": 6.0
    });
    let x = [1.2e6, 6e4];
    for time in [false, true] {
        let mut extra = serde_json::json!({ "constraints": limits });
        if time {
            extra["excitation"] = records.clone();
            extra["objective"] = serde_json::json!("peak-drift");
        }
        let p = sadek(extra).unwrap();
        let v = p.evaluate_constrained(&x).unwrap();
        let all = p.summaries(&x);
        let mean = |f: fn(&crate::building::problem::Measures) -> f64| {
            all.iter()
                .map(|s| f(if time { &s.peak } else { &s.rms }))
                .sum::<f64>()
                / all.len() as f64
        };
        let want = [
            mean(|m| m.stroke) * 1e3 / 100.0,
            mean(|m| m.top) * 1e3 / 30.0,
            mean(|m| m.drift) * 1e3 / 4.0,
            mean(|m| m.acceleration) / 2.0,
        ];
        for (g, w) in v.constraints.iter().zip(want) {
            approx::assert_relative_eq!(*g, w - 1.0, max_relative = 1e-12);
        }
        let cost = if time {
            mean(|m| m.drift)
        } else {
            mean(|m| m.top)
        } * 1e3;
        approx::assert_relative_eq!(v.objectives[0], cost, max_relative = 1e-12);
        assert_eq!(v.objectives[0], p.evaluate(&x).unwrap());
    }
}

/// The roof TMD's RMS stroke limited to 60 mm (unconstrained its optimum strokes more):
/// by constraint, CMA-ES ends feasible with the stroke at the limit (the constraint
/// active to 1e-3); the `stroke-limited` penalty (w = 100) at the same budget ends
/// beyond the limit, its optimum infeasible by construction.
#[test]
fn a_stroke_limit_by_constraint_is_met_exactly() {
    let free = run(&sadek(serde_json::json!({})).unwrap());
    let p = sadek(serde_json::json!({})).unwrap();
    let stroke_free = p.summaries(&free.best_x)[0].rms.stroke * 1e3;
    eprintln!(
        "unconstrained: {} mm top, stroke {stroke_free} mm",
        free.best_cost
    );
    assert!(stroke_free > 60.0 * 1.1, "{stroke_free}");
    let limited = sadek(serde_json::json!({"constraints": {"max_stroke_mm": 60.0}})).unwrap();
    let c = run(&limited);
    let g = limited.evaluate_constrained(&c.best_x).unwrap().constraints[0];
    eprintln!("constrained: {} mm top, g = {g}", c.best_cost);
    assert!(g <= 0.0 && g > -1e-3, "{g}");
    assert!(c.best_cost > free.best_cost);
    let penalty = sadek(serde_json::json!({
        "objective": "stroke-limited", "stroke_limit": 0.06
    }))
    .unwrap();
    let q = run(&penalty);
    let stroke = penalty.summaries(&q.best_x)[0].rms.stroke * 1e3;
    let top = penalty.summaries(&q.best_x)[0].rms.top * 1e3;
    eprintln!("penalty: {top} mm top, stroke {stroke} mm");
    assert!(stroke > 60.0, "{stroke}");
}
