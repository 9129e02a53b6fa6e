//! `tmdopt study rail`: does train–bridge interaction change the TMD design?
//!
//! On the rail example (`configs/rail-hslm-tmd.toml`: a 20 m prestressed span, f₁ = 5 Hz,
//! ζ = 1 %, a 9 t TMD at midspan) the TMD's stiffness and damping are optimised three
//! times for the largest deck acceleration over the same HSLM trains and speeds around
//! their first resonance v = f₁·D:
//! - under **moving forces** (EN 1991-2's model);
//! - under **moving forces with Δζ**, the additional damping of EN 1991-2
//!   §6.4.6.3.1(3) that stands in for the interaction;
//! - under **interaction**: the same axles as multibody coaches (the ICE 3 coach,
//!   docs/MODEL.md §10) on smooth track.
//!
//! Each design (with Den Hartog's and the bare bridge beside them) is then evaluated
//! under interaction and under moving forces on every crossing. The report says whether
//! the moving-force design is adequate under interaction (within
//! [`ADEQUATE`] of the interaction design's deck acceleration) and by how much the
//! designs' tunings differ; `rail.json` holds every number.

mod report;

use serde::Serialize;
use tmdopt_problems::bridge::config::BridgeTmdConfig;
use tmdopt_problems::bridge::model::classical::Method;
use tmdopt_problems::bridge::objective::{tuning, BridgeTmd, Performance};

use crate::error::InputError;
use crate::output::{check_writable_dir, claim_out_dir, write_atomic};
use crate::progress::Progress;
use crate::registry::DiskFiles;
use crate::study::{optimise, StudyArgs};

/// The rail example: its bridge, TMD and optimiser are the study's.
const RAIL: &str = include_str!("../../../configs/rail-hslm-tmd.toml");

/// A design whose deck acceleration under interaction is within this share of the
/// interaction design's counts as adequate: 5 %, about the scatter of the deck
/// acceleration between neighbouring speeds of the envelope's 2.5 m/s grid.
pub const ADEQUATE: f64 = 0.05;

/// EN 1990 A2.4.4.2.1(4): the deck acceleration limit of ballasted track (m/s²).
pub const BALLASTED_LIMIT: f64 = 3.5;

/// The study's sizes: full or `--quick`.
#[derive(Debug, Clone, Serialize)]
pub struct Sizes {
    /// The envelope's trains.
    pub trains: Vec<&'static str>,
    /// Its speeds (m/s).
    pub speeds: Vec<f64>,
    /// CMA-ES population.
    pub population: usize,
    /// CMA-ES iterations.
    pub iterations: u64,
}

fn sizes(quick: bool) -> Sizes {
    if quick {
        return Sizes {
            trains: vec!["HSLM-A1"],
            speeds: vec![87.5, 90.0, 92.5],
            population: 4,
            iterations: 3,
        };
    }
    Sizes {
        // A1 … A4 resonate at f₁·D = 90, 95, 100 and 105 m/s.
        trains: vec!["HSLM-A1", "HSLM-A2", "HSLM-A3", "HSLM-A4"],
        speeds: (0..=12).map(|i| 80.0 + 2.5 * i as f64).collect(),
        population: 6,
        iterations: 20,
    }
}

/// The train model of a design's optimisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Model {
    /// Moving forces, ζ of the config.
    MovingForces,
    /// Moving forces with EN 1991-2's Δζ added.
    MovingForcesDeltaZeta,
    /// Coaches interacting with the bridge.
    Interaction,
}

impl Model {
    const ALL: [Model; 3] = [
        Model::MovingForces,
        Model::MovingForcesDeltaZeta,
        Model::Interaction,
    ];

    fn label(self) -> &'static str {
        match self {
            Model::MovingForces => "moving forces",
            Model::MovingForcesDeltaZeta => "moving forces + Δζ",
            Model::Interaction => "interaction",
        }
    }
}

/// One design evaluated on every crossing.
#[derive(Debug, Clone, Serialize)]
pub struct Evaluated {
    /// What it is: `no TMD`, `Den Hartog`, or the model it was optimised under.
    pub design: String,
    /// k (N/m), c (N·s/m) of the TMD; 0, 0 for the bare bridge.
    pub x: Vec<f64>,
    /// f_TMD / f₁ (NaN for the bare bridge).
    pub frequency_ratio: f64,
    /// The TMD's damping ratio (NaN for the bare bridge).
    pub damping_ratio: f64,
    /// The largest deck acceleration over the crossings under interaction (m/s²).
    pub interaction_deck_acceleration_m_s2: f64,
    /// Its train and speed (m/s).
    pub interaction_worst: (String, f64),
    /// The largest deck acceleration under moving forces (m/s²).
    pub moving_forces_deck_acceleration_m_s2: f64,
    /// The largest deck acceleration under moving forces with Δζ (m/s²).
    pub delta_zeta_deck_acceleration_m_s2: f64,
    /// The largest car-body acceleration under interaction (m/s²).
    pub max_car_body_acceleration_m_s2: f64,
    /// The smallest wheel-load ratio Q/Q₀ under interaction.
    pub min_wheel_load_ratio: f64,
    /// Per speed (m/s), the largest deck acceleration over the trains under interaction
    /// and under moving forces (m/s²).
    pub by_speed: Vec<(f64, f64, f64)>,
}

/// One optimisation.
#[derive(Debug, Clone, Serialize)]
pub struct Optimised {
    /// The model it ran under.
    pub model: Model,
    /// Its best cost: the largest deck acceleration under that model (m/s²).
    pub best_cost: f64,
    /// Evaluations used.
    pub evaluations: u64,
    /// Wall time (s).
    pub wall_s: f64,
}

/// Everything the study writes to `rail.json`.
#[derive(Debug, Serialize)]
pub struct RailResults {
    /// tmdopt version.
    pub tmdopt_version: &'static str,
    /// Seed of every run.
    pub seed: u64,
    /// Whether `--quick`.
    pub quick: bool,
    /// Sizes used.
    pub sizes: Sizes,
    /// EN 1991-2's Δζ for the span (%) added in the second model.
    pub delta_zeta_percent: f64,
    /// The three optimisations.
    pub optimised: Vec<Optimised>,
    /// No TMD, Den Hartog, then the three designs, each on every crossing.
    pub designs: Vec<Evaluated>,
    /// The moving-force design's deck acceleration under interaction over the
    /// interaction design's, minus one.
    pub moving_forces_excess: f64,
    /// The same for the design with Δζ.
    pub delta_zeta_excess: f64,
    /// Whether the moving-force design is within [`ADEQUATE`] of the interaction design.
    pub moving_forces_adequate: bool,
    /// Wall time of one crossing step by step on one thread (the first train at the
    /// first speed, no TMD): with interaction, as moving forces (s).
    pub crossing_s: (f64, f64),
}

/// The rail example's problem over `sizes` under `model` (deck-acceleration objective).
fn problem(sizes: &Sizes, model: Model) -> Result<BridgeTmd, InputError> {
    let raw: toml::Table = toml::from_str(RAIL).map_err(|e| InputError::new(e.to_string()))?;
    let mut p = raw["problem"].as_table().cloned().unwrap_or_default();
    p.remove("name");
    p.insert(
        "trains".into(),
        toml::Value::Array(sizes.trains.iter().map(|t| toml::Value::from(*t)).collect()),
    );
    p.insert(
        "speeds".into(),
        toml::Value::Array(sizes.speeds.iter().map(|v| toml::Value::from(*v)).collect()),
    );
    match model {
        Model::MovingForces => {}
        Model::MovingForcesDeltaZeta => {
            if let Some(b) = p.get_mut("bridge").and_then(|b| b.as_table_mut()) {
                b.insert("additional_damping".into(), "en1991-2".into());
            }
        }
        Model::Interaction => {
            let mut v = toml::Table::new();
            v.insert("type".into(), "train".into());
            v.insert("model".into(), "interaction".into());
            v.insert("coach".into(), "ice3".into());
            p.insert("vehicle".into(), toml::Value::Table(v));
        }
    }
    let cfg: BridgeTmdConfig = toml::Value::Table(p)
        .try_into()
        .map_err(|e: toml::de::Error| InputError::new(e.to_string()))?;
    cfg.build(&DiskFiles)
        .map_err(|e| InputError::new(format!("study rail: problem.{e}")))
}

/// The largest deck acceleration of every case and per speed, the largest over trains.
fn deck(p: &BridgeTmd, perf: &[Performance]) -> (f64, usize, Vec<(f64, f64)>) {
    let a: Vec<f64> = perf
        .iter()
        .map(|q| q.max_deck_acceleration.map_or(f64::NAN, |a| a.0))
        .collect();
    let worst = (0..a.len())
        .max_by(|&i, &j| a[i].total_cmp(&a[j]))
        .unwrap_or(0);
    let mut by_speed: Vec<(f64, f64)> = Vec::new();
    for (case, a) in p.cases().iter().zip(&a) {
        let v = case.crossing.speed();
        match by_speed.iter_mut().find(|(s, _)| *s == v) {
            Some((_, m)) => *m = m.max(*a),
            None => by_speed.push((v, *a)),
        }
    }
    (a[worst], worst, by_speed)
}

/// Design `x` on the three problems; `x = [0, 0]` is the bare bridge (a TMD without
/// spring or damper exerts no force on the deck, and the superposed problems keep
/// their TMD node).
fn evaluate(name: &str, x: &[f64], problems: &[BridgeTmd; 3]) -> Result<Evaluated, anyhow::Error> {
    let [mf, dz, int] = problems;
    let tmds = int.tmds_at(x);
    let (f, zeta) = match tuning(&tmds, int.crossing().beam().omega1()).first() {
        Some(t) if x.iter().any(|v| *v != 0.0) => (t.frequency_ratio, t.damping_ratio),
        _ => (f64::NAN, f64::NAN),
    };
    let on_int = int.performances(&tmds, true)?;
    let on_mf = mf.performances(&tmds, true)?;
    let on_dz = dz.performances(&tmds, true)?;
    let (a_int, worst, speeds_int) = deck(int, &on_int);
    let (a_mf, _, speeds_mf) = deck(mf, &on_mf);
    let cases = int.cases();
    let case = &cases[worst];
    let mut ratio = f64::INFINITY;
    for (c, q) in cases.iter().zip(&on_int) {
        for (axle, f) in c.crossing.vehicle().axles.iter().zip(&q.min_contact_force) {
            ratio = ratio.min(f / axle.load);
        }
    }
    Ok(Evaluated {
        design: name.into(),
        x: x.to_vec(),
        frequency_ratio: f,
        damping_ratio: zeta,
        interaction_deck_acceleration_m_s2: a_int,
        interaction_worst: (
            case.train.clone().unwrap_or_default(),
            case.crossing.speed(),
        ),
        moving_forces_deck_acceleration_m_s2: a_mf,
        delta_zeta_deck_acceleration_m_s2: deck(dz, &on_dz).0,
        max_car_body_acceleration_m_s2: on_int
            .iter()
            .map(|q| q.max_car_body_acceleration.unwrap_or(f64::NAN))
            .fold(0.0, |m, a| if a > m || a.is_nan() { a } else { m }),
        min_wheel_load_ratio: ratio,
        by_speed: speeds_int
            .iter()
            .zip(&speeds_mf)
            .map(|(i, m)| (i.0, i.1, m.1))
            .collect(),
    })
}

/// Runs the study.
pub fn run(args: &StudyArgs, progress: Progress) -> anyhow::Result<i32> {
    let out = args.out_dir();
    check_writable_dir("--out", &out)?;
    claim_out_dir(&out, "rail.json", &args.identity(), args.force)?;
    let sizes = sizes(args.quick);
    let start = std::time::Instant::now();
    let problems = Model::ALL.map(|m| problem(&sizes, m));
    let [mf, dz, int] = problems;
    let problems = [mf?, dz?, int?];
    let mut optimised = Vec::new();
    let mut designs = Vec::new();
    // One crossing (the first train at the first speed) step by step, on one thread,
    // under either model: what interaction costs.
    let bare = [0.0, 0.0];
    let time = |p: &BridgeTmd| -> anyhow::Result<f64> {
        let t0 = std::time::Instant::now();
        p.crossing().simulate_deck(&p.tmds_at(&bare))?;
        Ok(t0.elapsed().as_secs_f64())
    };
    let (t_int, t_mf) = (time(&problems[2])?, time(&problems[0])?);
    designs.push(evaluate("no TMD", &bare, &problems)?);
    let den_hartog = problems[0].classical(Method::DenHartog)?;
    designs.push(evaluate("Den Hartog", &den_hartog, &problems)?);
    for (model, p) in Model::ALL.into_iter().zip(&problems) {
        let t0 = std::time::Instant::now();
        let r = optimise(
            p,
            "cma-es",
            sizes.population,
            sizes.iterations,
            args.seed,
            &format!("rail: {}", model.label()),
            progress,
        )?;
        optimised.push(Optimised {
            model,
            best_cost: r.best_cost,
            evaluations: r.evaluations,
            wall_s: t0.elapsed().as_secs_f64(),
        });
        designs.push(evaluate(
            &format!("optimised under {}", model.label()),
            &r.best_x,
            &problems,
        )?);
    }
    let a = |i: usize| designs[i].interaction_deck_acceleration_m_s2;
    let (moving_forces_excess, delta_zeta_excess) = (a(2) / a(4) - 1.0, a(3) / a(4) - 1.0);
    let results = RailResults {
        tmdopt_version: crate::VERSION,
        seed: args.seed,
        quick: args.quick,
        delta_zeta_percent: tmdopt_problems::bridge::model::en1991::additional_damping(
            problems[0].crossing().beam().span(),
        ) * 100.0,
        sizes,
        optimised,
        designs,
        moving_forces_excess,
        delta_zeta_excess,
        moving_forces_adequate: moving_forces_excess <= ADEQUATE,
        crossing_s: (t_int, t_mf),
    };
    report::figure(&out, &results)?;
    write_atomic(
        &out.join("rail.json"),
        serde_json::to_string_pretty(&results)?.as_bytes(),
    )?;
    let text = report::report(&results, start.elapsed().as_secs_f64());
    write_atomic(&out.join("report.md"), text.as_bytes())?;
    report::html(&out, &text, args.seed, args.quick)?;
    out!("{text}")?;
    errln!(
        "study written to {} in {:.1} s",
        out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(0)
}
