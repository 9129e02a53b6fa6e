//! The `bridge-tmd` config end to end: contact, objectives, designs, envelopes of
//! interacting trains.
use super::*;
use crate::build::{params_from, NoFiles};

/// `contact` reaches every crossing the configs build: the deterministic problem's, a
/// simulation's and the robust problem's sample (on a class E road, where tyres leave
/// the surface, the sample's d_max depends on it); it defaults to `bilateral`; an
/// unknown value is an error naming the key and the known values.
#[test]
fn contact_reaches_every_crossing() {
    let json = |v: serde_json::Value| -> BridgeTmdConfig { params_from(&v).unwrap() };
    assert_eq!(BridgeTmdConfig::default().contact, Contact::Bilateral);
    let c = json(serde_json::json!({"contact": "unilateral"}));
    assert_eq!(c.contact, Contact::Unilateral);
    let p = c.build(&NoFiles).unwrap();
    assert_eq!(p.crossing().contact(), Contact::Unilateral);
    assert_eq!(
        c.design(&[1.7e7, 8e4]).unwrap().contact,
        Contact::Unilateral
    );
    let s: SimulateConfig = params_from(&serde_json::json!({"contact": "unilateral"})).unwrap();
    assert_eq!(s.build(&NoFiles).unwrap().0.contact(), Contact::Unilateral);

    let robust = |contact: &str| {
        let c = json(serde_json::json!({
            "contact": contact,
            "road": {"class": "E"},
            "uncertainty": {"samples": 2, "seed": 1},
        }));
        let u = c.uncertainty.clone().unwrap();
        c.build_robust(&u, 0).unwrap().sample_stats(None).unwrap()
    };
    let (uni, bil) = (robust("unilateral"), robust("bilateral"));
    assert!(
        uni.d_max.iter().zip(&bil.d_max).all(|(u, b)| u != b),
        "{uni:?} vs {bil:?}"
    );

    for v in [
        serde_json::json!({"contact": "sticky"}),
        serde_json::json!({"contact": "Unilateral"}),
    ] {
        let e = params_from::<BridgeTmdConfig>(&v).unwrap_err();
        assert_eq!(e.field(), "contact", "{e}");
        assert!(e.to_string().contains("`bilateral` or `unilateral`"), "{e}");
        let e = params_from::<SimulateConfig>(&v).unwrap_err();
        assert_eq!(e.field(), "contact", "{e}");
    }
}

/// Both spellings of an objective in use are accepted and mean the same; a
/// misspelling is refused.
#[test]
fn objective_names_and_aliases() {
    let parse = |s: &str| serde_json::from_value::<ObjectiveName>(serde_json::json!(s));
    for s in ["d_max", "d-max", "dynamic-max", "dynamic_max"] {
        assert_eq!(parse(s).unwrap(), ObjectiveName::DMax, "{s}");
    }
    assert_eq!(parse("acceleration").unwrap(), ObjectiveName::Acceleration);
    for s in ["deck-acceleration", "deck_acceleration"] {
        assert_eq!(parse(s).unwrap(), ObjectiveName::DeckAcceleration, "{s}");
    }
    assert_eq!(
        parse("stroke_limited").unwrap(),
        ObjectiveName::StrokeLimited
    );
    for s in ["car-body-acceleration", "car_body_acceleration"] {
        assert_eq!(parse(s).unwrap(), ObjectiveName::CarBodyAcceleration, "{s}");
    }
    assert!(parse("dmax").is_err());
}

/// `design(x)` puts k and c of TMD i at x[2i], x[2i+1] on the scenario's nodes and
/// masses, keeps the problem's crossing, and refuses a vector of the wrong length.
#[test]
fn a_design_is_the_problems_crossing_with_its_tmds() {
    let cfg = BridgeTmdConfig {
        scenario: Some(2),
        speed: 20.0,
        dt: TimeStep::Seconds(1e-3),
        ..BridgeTmdConfig::default()
    };
    let s = cfg.design(&[1.0, 2.0, 3.0, 4.0]).unwrap();
    assert_eq!((s.speed, s.dt), (20.0, TimeStep::Seconds(1e-3)));
    assert_eq!(s.road, cfg.road);
    assert_eq!(
        s.tmd,
        vec![
            TmdConfig {
                node: 15,
                mass: 2249.1,
                k: 1.0,
                c: 2.0
            },
            TmdConfig {
                node: 21,
                mass: 2249.1,
                k: 3.0,
                c: 4.0
            },
        ]
    );
    let e = cfg.design(&[1.0, 2.0]).unwrap_err().to_string();
    assert!(e.starts_with("best_x: the layout has 2 TMDs"), "{e}");
}

/// An envelope of interacting trains: `trains` with a `[problem.vehicle]` train that
/// names none builds every train as coaches with the template's coach, each cost is
/// the crossing's own (the car-body objective is the largest car-body acceleration of
/// that train's `simulate`-equivalent crossing, the envelope's the largest over its
/// trains); a template that names a train, the car-body objective on moving forces
/// and a train the coach model cannot hold are refused with the field named.
#[test]
fn an_envelope_of_interacting_trains() {
    use tmdopt_algorithms::SingleObjective;
    let base = serde_json::json!({
        "objective": "car-body-acceleration",
        "trains": ["HSLM-A1", "HSLM-A2"],
        "speed": 60.0,
        "dt": 2e-3,
        "tail_s": 0.2,
        "vehicle": {"type": "train", "model": "interaction", "coach": "ice3"},
        "bridge": {"span": 20.0, "elements": 10, "youngs_modulus": 3.5e10,
                   "inertia": 0.695, "area": 6.0, "density": 2500.0,
                   "damping": "modal", "damping_ratio": 0.01, "modes": 3},
        "tmd": [{"node": 6, "mass": 9000.0, "k_bounds": [0.0, 2e7],
                 "c_bounds": [0.0, 2e5]}],
    });
    let cfg = |v: &serde_json::Value| -> BridgeTmdConfig { params_from(v).unwrap() };
    let p = cfg(&base).build(&NoFiles).unwrap();
    assert_eq!(p.case_count(), 2);
    let x = [8.4e6, 5.6e4];
    let cost = p.evaluate(&x).unwrap();
    let mut per_train = Vec::new();
    for (i, case) in p.cases().iter().enumerate() {
        let v = case.crossing.vehicle();
        assert_eq!(
            v.bodies.len(),
            [22, 21][i],
            "HSLM-A1 has N + 4 = 22 bodies, A2 21"
        );
        let r = case.crossing.simulate(&p.tmds_at(&x)).unwrap();
        per_train.push(r.max_body_acceleration().into_iter().fold(0.0, f64::max));
    }
    // The same crossings run again: equal to the last bit.
    assert_eq!(cost, per_train.iter().cloned().fold(0.0, f64::max));
    assert!(cost > 0.01 && cost < 2.0, "{cost} m/s²");
    let details = tmdopt_algorithms::Report::details(&p, &x);
    assert_eq!(details["max_car_body_acceleration_m_s2"], cost);
    let ratio = details["min_wheel_load_ratio"].as_f64().unwrap();
    assert!(ratio > 0.3 && ratio < 1.0, "{ratio}");
    assert_eq!(details["code_limit_daf"], serde_json::Value::Null);
    // The nominal crossing of a design is the first train, as coaches.
    assert!(cfg(&base).design(&x).unwrap().vehicle.is_interaction());

    let err = |v: serde_json::Value| cfg(&v).build(&NoFiles).err().unwrap().to_string();
    let mut named = base.clone();
    named["vehicle"]["train"] = serde_json::json!("HSLM-A3");
    assert!(err(named).starts_with("trains: each train replaces the vehicle"));
    let mut forces = base.clone();
    forces.as_object_mut().unwrap().remove("vehicle");
    assert!(
        err(forces).starts_with("objective: \"car-body-acceleration\" needs a train of coaches")
    );
    let mut talgo = base.clone();
    talgo["trains"] = serde_json::json!(["HSLM-A1", "Talgo350"]);
    let e = err(talgo);
    assert!(
        e.starts_with("trains[1]: ") && e.contains("two-axle bogies"),
        "{e}"
    );
}
