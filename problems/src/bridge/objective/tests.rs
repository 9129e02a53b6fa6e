//! `bridge-tmd` end to end: scenarios, objectives, classical seeding, a short optimisation.

use super::*;
use crate::bridge::model::road::IsoProfile;
use crate::bridge::model::system::Contact;
use approx::assert_relative_eq;
use tmdopt_algorithms::solver::woa::{Woa, WoaConfig};
use tmdopt_algorithms::OptimizerConfig;
use tmdopt_algorithms::Problem as _;
use tmdopt_algorithms::{Budget, Executor, Optimizer};
use tmdopt_algorithms::{Report, SingleObjective};

fn paper(scen: u32, objective: Objective, seed_classical: bool) -> BridgeTmd {
    let road = IsoProfile::class('C', 0).unwrap().generate().unwrap();
    BridgeTmd::new(
        Crossing::paper(road, 25.0).unwrap(),
        scenario(scen).unwrap(),
        objective,
        seed_classical,
    )
    .unwrap()
}

/// The batch (lanes of designs through each crossing) is bit for bit the one-design
/// evaluation, for the d_max objectives, on one crossing and on an envelope of three
/// speeds where different designs have their worst case on different crossings; the
/// other objectives keep the default batch.
#[test]
fn batch_costs_are_the_evaluations_bit_for_bit() {
    let road = IsoProfile::class('C', 0).unwrap().generate().unwrap();
    let envelope = |objective| {
        let crossings = [25.0, 13.89, 19.0]
            .iter()
            .map(|&v| (Crossing::paper(road.clone(), v).unwrap(), None))
            .collect();
        BridgeTmd::envelope(crossings, scenario(3).unwrap(), objective, false).unwrap()
    };
    let xs: Vec<Vec<f64>> = (0..11)
        .map(|i| {
            let f = 0.6 + 0.08 * i as f64;
            vec![1.8e7 * f, 3e4 / f, 1.6e7 * f * f, 2e4, 1.5e7 / f, 4e4 * f]
        })
        .collect();
    let stroke = Objective::StrokeLimited {
        limit: 0.01,
        weight: 1.0,
    };
    for p in [
        paper(3, Objective::MaxDeflection, false),
        paper(3, Objective::Daf, false),
        envelope(Objective::MaxDeflection),
        envelope(Objective::Daf),
        paper(3, stroke, false),
    ] {
        let mut out = vec![Ok(0.0); xs.len()];
        p.evaluate_batch(&xs, &mut out);
        let mut worst_cases = std::collections::BTreeSet::new();
        for (x, got) in xs.iter().zip(&out) {
            let want = p.evaluate(x).unwrap();
            assert_eq!(got.as_ref().unwrap().to_bits(), want.to_bits(), "{x:?}");
            worst_cases.insert(p.worst(x, false).unwrap().0);
        }
        if !p.others.is_empty() {
            assert!(
                worst_cases.len() > 1,
                "every design's worst case is the same"
            );
        }
    }
}

/// `run` records the basis the crossing resolved (the default: the lowest 8 modes).
#[test]
fn details_record_the_resolved_basis() {
    let p = paper(1, Objective::MaxDeflection, false);
    let d = p.details(&[1.7e7, 8e4]);
    assert_eq!(d["bridge_modes"], serde_json::json!(8));
    assert_eq!(p.crossing.modes(), 8);
}

#[test]
fn scenarios_follow_the_spec() {
    for (n, count, mass, kmax) in [
        (1, 1, 4498.2, 3e8),
        (2, 2, 2249.1, 1.5e8),
        (3, 3, 1499.4, 1e8),
    ] {
        let s = scenario(n).unwrap();
        assert_eq!(s.len(), count);
        assert_relative_eq!(
            s.iter().map(|t| t.mass).sum::<f64>(),
            4498.2,
            max_relative = 1e-12
        );
        assert!(s.iter().all(|t| t.mass == mass
            && t.k_bounds == [0.0, kmax]
            && t.c_bounds == [0.0, kmax / 1e3]));
    }
    assert_eq!(
        scenario(4).unwrap_err().to_string(),
        "scenario: must be 1, 2 or 3, got 4"
    );
}

/// The objectives are the documented functions of one crossing's performance.
#[test]
fn objectives() {
    let x = [1.7e7, 8e4];
    let d = paper(1, Objective::MaxDeflection, false);
    let p = d.performance(&x).unwrap();
    assert_relative_eq!(d.evaluate(&x).unwrap(), p.d_max * 1e3, max_relative = 1e-15);
    assert_relative_eq!(
        paper(1, Objective::Daf, false).evaluate(&x).unwrap(),
        p.d_max / d.d_static(),
        max_relative = 1e-15
    );
    let loose = paper(
        1,
        Objective::StrokeLimited {
            limit: 1.0,
            weight: 100.0,
        },
        false,
    );
    assert_relative_eq!(
        loose.evaluate(&x).unwrap(),
        p.d_max * 1e3,
        max_relative = 1e-15
    );
    let tight = paper(
        1,
        Objective::StrokeLimited {
            limit: p.max_stroke / 1.1,
            weight: 100.0,
        },
        false,
    );
    assert_relative_eq!(
        tight.evaluate(&x).unwrap(),
        p.d_max * 1e3 * (1.0 + 100.0 * 0.01),
        max_relative = 1e-9
    );
    let names: Vec<String> = d.metrics(&x).into_iter().map(|(n, _)| n).collect();
    for n in ["dynamic_max_mm", "static_max_mm", "daf"] {
        assert!(names.iter().any(|m| m == n));
    }
}

/// Seeded with the classical designs, a short WOA run ends strictly below both on the
/// optimisation profile (the classical designs are not optimal for one crossing).
#[test]
fn optimised_tmd_beats_the_classical_designs() {
    let p = paper(1, Objective::MaxDeflection, true);
    let dh = p
        .evaluate(&p.classical(Method::DenHartog).unwrap())
        .unwrap();
    let wb = p
        .evaluate(&p.classical(Method::Warburton).unwrap())
        .unwrap();
    assert_eq!(p.initial_points().len(), 2);
    let mut woa = Woa::new(
        WoaConfig {
            population: 16,
            ..Default::default()
        }
        .check()
        .unwrap(),
    );
    woa.set_initial_points(p.initial_points());
    let budget = Budget {
        max_iterations: Some(25),
        ..Default::default()
    }
    .check()
    .unwrap();
    let r = Executor::new(&p, budget, 1).run(&mut woa).unwrap();
    assert!(
        r.best_cost < dh.min(wb) - 1e-4,
        "woa {} vs den hartog {dh}, warburton {wb}",
        r.best_cost
    );
}

/// On class D every bilateral tyre pulls the road and every unilateral one leaves it:
/// both report `contact_lost` and the per-axle minimum (negative, exactly 0), and only
/// the bilateral result, which is not physical, carries the warning.
#[test]
fn lost_contact_is_reported_and_warned_only_when_bilateral() {
    let road = IsoProfile::class('D', 0).unwrap().generate().unwrap();
    for contact in [Contact::Bilateral, Contact::Unilateral] {
        let c = Crossing::paper(road.clone(), 25.0)
            .unwrap()
            .with_contact(contact);
        let p = BridgeTmd::new(c, scenario(1).unwrap(), Objective::MaxDeflection, false).unwrap();
        let d = p.details(&[1.7e7, 8e4]);
        assert_eq!(d["contact_lost"], true, "{contact:?}");
        let min: Vec<f64> = d["min_contact_force_n"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f.as_f64().unwrap())
            .collect();
        let warned = d
            .get("warnings")
            .is_some_and(|w| w.to_string().contains("lost contact"));
        match contact {
            Contact::Bilateral => assert!(min.iter().all(|f| *f < 0.0) && warned),
            Contact::Unilateral => assert!(min.iter().all(|f| *f == 0.0) && !warned),
        }
    }
    assert_eq!(contact_warning(Contact::Bilateral, &[1.0, 2.0]), None);
}

#[test]
fn bad_tmds_name_the_field() {
    let road = IsoProfile::class('C', 0).unwrap().generate().unwrap();
    let c = Crossing::paper(road, 25.0).unwrap();
    let mk = |t: TmdSpec| {
        BridgeTmd::new(c.clone(), vec![t], Objective::MaxDeflection, false)
            .unwrap_err()
            .to_string()
    };
    let t = TmdSpec {
        node: 18,
        mass: 100.0,
        k_bounds: [0.0, 1e7],
        c_bounds: [0.0, 1e4],
    };
    assert_eq!(
        mk(TmdSpec {
            k_bounds: [5e7, 1e7],
            ..t
        }),
        "tmd[0].k_bounds: min 5e7 > max 1e7"
    );
    assert!(mk(TmdSpec { node: 40, ..t }).starts_with("tmd[0].node: node 40 does not exist"));
    assert!(mk(TmdSpec { node: 35, ..t }).contains("support"));
    assert!(mk(TmdSpec { mass: -1.0, ..t }).starts_with("tmd[0].mass"));
    assert!(mk(TmdSpec {
        c_bounds: [-1.0, 1.0],
        ..t
    })
    .starts_with("tmd[0].c_bounds: min must be >= 0"));
    assert!(mk(TmdSpec {
        c_bounds: [0.0, f64::INFINITY],
        ..t
    })
    .contains("finite"));
}
