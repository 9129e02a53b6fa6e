//! `tmdopt simulate` and `tmdopt design`: the bridge model from the command line.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::{Deserialize, Serialize};
use tmdopt_problems::bridge::model::beam::BeamConfig;
use tmdopt_problems::bridge::model::classical::{design, Method};
use tmdopt_problems::bridge::model::road::{IsoProfile, Road};
use tmdopt_problems::bridge::model::system::{Crossing, Response, Tmd};
use tmdopt_problems::bridge::model::vehicle::VehicleConfig;
use tmdopt_problems::bridge::objective::{scenario, BridgeTmd, Objective, TmdSpec};
use tmdopt_problems::bridge::robust::{
    Distribution, Nominal, Parameter, RobustBridgeTmd, Statistic, Variable,
};

use crate::config::read_toml;
use crate::error::InputError;
use crate::output::write_atomic;
use crate::plots::{line_chart, Chart, Series};

/// `[road]` of a simulation config. Defaults: ISO class C, seed 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RoadConfig {
    /// `smooth`, or an ISO 8608 class `A`..`H`. Defaults to `C`.
    pub class: String,
    /// Seed of the random phases. Defaults to 0.
    pub seed: u64,
    /// A harmonics table (CSV `n,amplitude,phase`), replacing the generated profile.
    pub harmonics_file: Option<PathBuf>,
    /// A samples table (CSV `x,elevation`), replacing the generated profile.
    pub samples_file: Option<PathBuf>,
}

impl Default for RoadConfig {
    fn default() -> Self {
        Self {
            class: "C".into(),
            seed: 0,
            harmonics_file: None,
            samples_file: None,
        }
    }
}

/// One `[[tmd]]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TmdConfig {
    /// 1-based node.
    pub node: usize,
    /// Mass (kg).
    pub mass: f64,
    /// Stiffness (N/m).
    pub k: f64,
    /// Damping (N·s/m).
    pub c: f64,
}

/// A simulation config; an empty file is the paper case without TMD.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulateConfig {
    /// Vehicle speed (m/s). Defaults to 25.
    pub speed: f64,
    /// Time step (s). Defaults to 0.002.
    pub dt: f64,
    /// `[bridge]`. Defaults to the paper's bridge.
    pub bridge: BeamConfig,
    /// `[vehicle]`. Defaults to the paper's truck.
    pub vehicle: VehicleConfig,
    /// `[road]`.
    pub road: RoadConfig,
    /// `[[tmd]]`. Defaults to none.
    pub tmd: Vec<TmdConfig>,
}

impl Default for SimulateConfig {
    fn default() -> Self {
        Self {
            speed: 25.0,
            dt: 2e-3,
            bridge: BeamConfig::default(),
            vehicle: VehicleConfig::default(),
            road: RoadConfig::default(),
            tmd: Vec::new(),
        }
    }
}

/// Flags of `tmdopt simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Simulation config (TOML); without it, the paper case.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Vehicle speed (m/s).
    #[arg(long)]
    pub speed: Option<f64>,
    /// Smooth road.
    #[arg(long, conflicts_with_all = ["road_class", "road_harmonics"])]
    pub smooth: bool,
    /// ISO 8608 class A..H.
    #[arg(long)]
    pub road_class: Option<String>,
    /// Seed of the road's phases.
    #[arg(long)]
    pub road_seed: Option<u64>,
    /// Road from a harmonics table (CSV `n,amplitude,phase`).
    #[arg(long)]
    pub road_harmonics: Option<PathBuf>,
    /// A TMD as NODE:MASS:K:C (kg, N/m, N·s/m); repeatable.
    #[arg(long, value_name = "NODE:MASS:K:C")]
    pub tmd: Vec<String>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Write midspan.csv and envelope.csv into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Use the dense reference integrator (slow; for cross-checking the fast path).
    #[arg(long)]
    pub dense: bool,
}

fn parse_tmd(s: &str) -> Result<TmdConfig, InputError> {
    let parts: Vec<&str> = s.split(':').collect();
    let bad = || InputError::new(format!("--tmd: expected NODE:MASS:K:C, got \"{s}\""));
    if parts.len() != 4 {
        return Err(bad());
    }
    let node = parts[0].parse().map_err(|_| bad())?;
    let num = |p: &str| p.parse::<f64>().map_err(|_| bad());
    Ok(TmdConfig {
        node,
        mass: num(parts[1])?,
        k: num(parts[2])?,
        c: num(parts[3])?,
    })
}

fn read_text(path: &Path, what: &str) -> Result<String, InputError> {
    std::fs::read_to_string(path)
        .map_err(|e| InputError::new(format!("{what}: {}: cannot read: {e}", path.display())))
}

/// Builds the road a config asks for (reading tables is I/O, so it happens here).
pub fn build_road(r: &RoadConfig) -> Result<Road, InputError> {
    if let Some(p) = &r.harmonics_file {
        return Ok(Road::parse_harmonics_csv(
            &read_text(p, "road.harmonics_file")?,
            &p.display().to_string(),
        )?);
    }
    if let Some(p) = &r.samples_file {
        return Ok(Road::parse_samples_csv(
            &read_text(p, "road.samples_file")?,
            &p.display().to_string(),
        )?);
    }
    if r.class.eq_ignore_ascii_case("smooth") {
        return Ok(Road::Smooth);
    }
    let mut chars = r.class.chars();
    match (chars.next(), chars.next()) {
        (Some(c), None) => Ok(IsoProfile::class(c, r.seed)?.generate()?),
        _ => Err(InputError::new(format!(
            "road.class: unknown class \"{}\"; known: smooth, A, B, C, D, E, F, G, H",
            r.class
        ))),
    }
}

/// The JSON of `tmdopt simulate`. Field names are a public contract.
#[derive(Debug, Serialize)]
pub struct SimulateReport {
    /// tmdopt version.
    pub tmdopt_version: &'static str,
    /// First five bridge frequencies (Hz).
    pub bridge_frequencies_hz: Vec<f64>,
    /// Vehicle frequencies on a rigid road (Hz).
    pub vehicle_frequencies_hz: Vec<f64>,
    /// Static crossing: max midspan deflection (mm).
    pub static_max_mm: f64,
    /// Dynamic crossing: max downward midspan deflection d_max (mm).
    pub dynamic_max_mm: f64,
    /// d_max / d_static.
    pub daf: f64,
    /// NBR 7187 limit 1.4 − 0.007·L.
    pub code_limit_daf: f64,
    /// Largest |midspan acceleration| (m/s²).
    pub max_acceleration: f64,
    /// Largest |stroke| of each TMD (mm).
    pub tmd_max_stroke_mm: Vec<f64>,
    /// Time steps.
    pub steps: usize,
    /// Coupled DOFs.
    pub dofs: usize,
    /// Wall time of the dynamic simulation (s).
    pub wall_s: f64,
    /// The config as simulated.
    pub config: SimulateConfig,
}

/// Runs `tmdopt simulate`.
pub fn simulate(args: SimulateArgs) -> anyhow::Result<i32> {
    let mut cfg: SimulateConfig = match &args.config {
        Some(p) => read_toml(p)?,
        None => SimulateConfig::default(),
    };
    if let Some(v) = args.speed {
        cfg.speed = v;
    }
    if args.smooth {
        cfg.road.class = "smooth".into();
    }
    if let Some(c) = &args.road_class {
        cfg.road.class = c.clone();
    }
    if let Some(s) = args.road_seed {
        cfg.road.seed = s;
    }
    if let Some(h) = &args.road_harmonics {
        cfg.road.harmonics_file = Some(h.clone());
    }
    for t in &args.tmd {
        cfg.tmd.push(parse_tmd(t)?);
    }
    let beam = cfg.bridge.check().map_err(InputError::from)?;
    let vehicle = cfg.vehicle.check().map_err(InputError::from)?;
    let road = build_road(&cfg.road)?;
    let sim = Crossing::new(beam.clone(), vehicle.clone(), road, cfg.speed, cfg.dt)
        .map_err(InputError::from)?;
    let tmds: Vec<Tmd> = cfg
        .tmd
        .iter()
        .map(|t| Tmd {
            node: t.node,
            mass: t.mass,
            k: t.k,
            c: t.c,
        })
        .collect();
    let start = Instant::now();
    let resp = if args.dense {
        sim.simulate_dense(&tmds)
    } else {
        sim.simulate(&tmds)
    }
    .map_err(InputError::from)?;
    let wall_s = start.elapsed().as_secs_f64();
    let stat = sim.static_crossing().map_err(InputError::from)?;
    let d_static = stat.d_static();
    let stat = stat.midspan;
    let (w, _) = beam.modes();
    let report = SimulateReport {
        tmdopt_version: crate::VERSION,
        bridge_frequencies_hz: w
            .iter()
            .take(5)
            .map(|w| w / (2.0 * std::f64::consts::PI))
            .collect(),
        vehicle_frequencies_hz: vehicle.frequencies_hz(),
        static_max_mm: d_static * 1e3,
        dynamic_max_mm: resp.d_max() * 1e3,
        daf: resp.d_max() / d_static,
        code_limit_daf: 1.4 - 0.007 * beam.span(),
        max_acceleration: resp
            .midspan_acceleration
            .iter()
            .fold(0.0, |m, a| f64::max(m, a.abs())),
        tmd_max_stroke_mm: resp
            .stroke
            .iter()
            .map(|s| s.iter().fold(0.0, |m, v| f64::max(m, v.abs())) * 1e3)
            .collect(),
        steps: sim.steps(),
        dofs: sim.dofs(tmds.len()),
        wall_s,
        config: cfg,
    };
    if let Some(dir) = &args.out {
        let mut hist = String::from("time_s,dynamic_mm,static_mm,acceleration_m_s2\n");
        let rows = resp
            .time
            .iter()
            .zip(&resp.midspan)
            .zip(&stat)
            .zip(&resp.midspan_acceleration);
        for (((t, d), st), acc) in rows {
            hist.push_str(&format!("{t},{},{},{acc}\n", d * 1e3, st * 1e3));
        }
        write_atomic(&dir.join("midspan.csv"), hist.as_bytes())?;
        let mut env = String::from("node,x_m,max_deflection_mm\n");
        let le = beam.element_length();
        for (i, d) in resp.node_max.iter().enumerate() {
            env.push_str(&format!("{},{},{}\n", i + 1, i as f64 * le, d * 1e3));
        }
        write_atomic(&dir.join("envelope.csv"), env.as_bytes())?;
        write_atomic(
            &dir.join("result.json"),
            serde_json::to_string_pretty(&report)?.as_bytes(),
        )?;
        write_figures(dir, &resp, &stat, beam.element_length())?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!(
            "bridge frequencies  {:.3?} Hz",
            report.bridge_frequencies_hz
        );
        println!(
            "vehicle frequencies {:.3?} Hz",
            report.vehicle_frequencies_hz
        );
        println!("static max          {:.4} mm", report.static_max_mm);
        println!("dynamic max         {:.4} mm", report.dynamic_max_mm);
        println!(
            "DAF                 {:.3} (NBR 7187 limit {:.3})",
            report.daf, report.code_limit_daf
        );
        println!("steps / dofs        {} / {}", report.steps, report.dofs);
        println!("wall time           {:.2} ms", wall_s * 1e3);
    }
    Ok(0)
}

/// Flags of `tmdopt design`.
#[derive(Debug, clap::Args)]
pub struct DesignArgs {
    /// `den-hartog` or `warburton`.
    #[arg(long, default_value = "den-hartog")]
    pub method: String,
    /// TMD mass (kg). Defaults to 3% of the bridge mass.
    #[arg(long)]
    pub mass: Option<f64>,
    /// 1-based node. Defaults to midspan.
    #[arg(long)]
    pub node: Option<usize>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `tmdopt design` on the paper's bridge.
pub fn design_cmd(args: DesignArgs) -> anyhow::Result<i32> {
    let method = match args.method.as_str() {
        "den-hartog" => Method::DenHartog,
        "warburton" => Method::Warburton,
        m => {
            return Err(InputError::new(format!(
                "--method: unknown method \"{m}\"; known: den-hartog, warburton"
            ))
            .into())
        }
    };
    let beam = BeamConfig::default().check().map_err(InputError::from)?;
    let mass = args.mass.unwrap_or(0.03 * beam.total_mass());
    let node = args.node.unwrap_or(beam.nodes() / 2 + 1);
    let d = design(&beam, method, mass, node).map_err(|e| InputError::new(format!("--{e}")))?;
    if args.json {
        let v = serde_json::json!({
            "method": args.method, "node": d.node, "mass": d.mass, "k": d.k, "c": d.c,
            "mu": d.mu, "f": d.f, "zeta": d.zeta, "modal_mass": d.modal_mass,
            "omega": d.omega, "tmdopt_version": crate::VERSION,
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!("{} TMD at node {}: m = {:.1} kg, k = {:.6e} N/m, c = {:.6e} N s/m (mu = {:.5}, f = {:.5}, zeta = {:.5})", args.method, d.node, d.mass, d.k, d.c, d.mu, d.f, d.zeta);
    }
    Ok(0)
}

/// `midspan.svg` (dynamic and static midspan deflection vs time) and `envelope.svg`
/// (largest deflection of every node).
fn write_figures(
    dir: &Path,
    resp: &Response,
    stat: &[f64],
    element_length: f64,
) -> std::io::Result<()> {
    let hist = |v: &[f64]| -> Vec<(f64, f64)> {
        resp.time
            .iter()
            .zip(v)
            .map(|(t, d)| (*t, d * 1e3))
            .collect()
    };
    line_chart(
        &dir.join("midspan.svg"),
        &Chart {
            title: "Midspan deflection",
            x_label: "time (s)",
            y_label: "downward deflection (mm)",
            log_y: false,
        },
        &[
            Series {
                name: "dynamic",
                points: hist(&resp.midspan),
            },
            Series {
                name: "static",
                points: hist(stat),
            },
        ],
        &[],
    )?;
    let nodes: Vec<(f64, f64)> = resp
        .node_max
        .iter()
        .enumerate()
        .map(|(i, d)| (i as f64 * element_length, d * 1e3))
        .collect();
    line_chart(
        &dir.join("envelope.svg"),
        &Chart {
            title: "Maximum deflection per node",
            x_label: "position along the span (m)",
            y_label: "max downward deflection (mm)",
            log_y: false,
        },
        &[Series {
            name: "dynamic",
            points: nodes,
        }],
        &[],
    )
}

/// One `[[problem.tmd]]` of a `bridge-tmd` problem.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TmdDesignConfig {
    /// 1-based node.
    pub node: usize,
    /// Mass (kg).
    pub mass: f64,
    /// `[min, max]` stiffness (N/m).
    pub k_bounds: [f64; 2],
    /// `[min, max]` damping (N·s/m).
    pub c_bounds: [f64; 2],
}

/// `[problem]` of `name = "bridge-tmd"`. Defaults: the paper case, scenario 1, class C,
/// road seed 0, 25 m/s, objective `d_max`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BridgeTmdConfig {
    /// SPEC §4 layout 1, 2 or 3; unset with `[[problem.tmd]]`, else 1.
    pub scenario: Option<u32>,
    /// An explicit TMD list instead of a scenario.
    pub tmd: Vec<TmdDesignConfig>,
    /// Vehicle speed (m/s). Defaults to 25.
    pub speed: f64,
    /// Time step (s). Defaults to 0.002.
    pub dt: f64,
    /// `d_max` (mm, default), `daf`, `acceleration` (m/s²) or `stroke-limited`.
    pub objective: String,
    /// Stroke limit for `stroke-limited` (m).
    pub stroke_limit: Option<f64>,
    /// Penalty weight for `stroke-limited`. Defaults to 100.
    pub stroke_penalty: f64,
    /// Put the Den Hartog and Warburton designs in the initial population. Defaults to false.
    pub seed_classical: bool,
    /// `[problem.road]`.
    pub road: RoadConfig,
    /// `[problem.bridge]`.
    pub bridge: BeamConfig,
    /// `[problem.vehicle]`.
    pub vehicle: VehicleConfig,
    /// `[problem.uncertainty]`: makes the problem robust (a statistic over a random
    /// sample). Defaults to none (deterministic).
    pub uncertainty: Option<UncertaintyConfig>,
}

/// `[problem.uncertainty]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UncertaintyConfig {
    /// Sample size S. Defaults to 50.
    pub samples: usize,
    /// `mean` (default), `mean+std`, `quantile` or `exceedance`.
    pub statistic: String,
    /// κ of `mean+std`. Defaults to 2.
    pub kappa: f64,
    /// q of `quantile`. Defaults to 0.95.
    pub quantile: f64,
    /// DAF limit of `exceedance`. Defaults to the NBR 7187 limit 1.4 − 0.007·L.
    pub daf_limit: Option<f64>,
    /// Seed of the sample. Defaults to the run's seed.
    pub seed: Option<u64>,
    /// Draw a fresh sample before every iteration. Defaults to false (one sample per run).
    pub refresh: bool,
    /// `[[problem.uncertainty.variable]]`.
    pub variable: Vec<VariableConfig>,
}

impl Default for UncertaintyConfig {
    fn default() -> Self {
        Self {
            samples: 50,
            statistic: "mean".into(),
            kappa: 2.0,
            quantile: 0.95,
            daf_limit: None,
            seed: None,
            refresh: false,
            variable: Vec::new(),
        }
    }
}

/// One random parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariableConfig {
    /// Parameter name (`youngs_modulus`, `density`, `damping_ratio`, `speed` (m/s), `gd0`
    /// (m³), `sprung_mass`, `unsprung_mass`, `suspension_k`, `tyre_k`, `tmd_detuning`).
    pub parameter: String,
    /// `normal` (truncated to positive values), `lognormal` or `uniform`.
    pub distribution: String,
    /// Mean of a normal (defaults to the nominal value).
    pub mean: Option<f64>,
    /// Coefficient of variation (normal, lognormal).
    pub cov: Option<f64>,
    /// Lower end (uniform).
    pub min: Option<f64>,
    /// Upper end (uniform).
    pub max: Option<f64>,
}

impl VariableConfig {
    fn check(&self, i: usize) -> Result<Variable, InputError> {
        let field = format!("problem.uncertainty.variable[{i}]");
        let parameter =
            Parameter::parse(&self.parameter, &format!("{field}.parameter")).map_err(prefixed)?;
        let need = |v: Option<f64>, key: &str| {
            v.ok_or_else(|| {
                InputError::new(format!(
                    "{field}.{key}: required by distribution \"{}\"",
                    self.distribution
                ))
            })
        };
        let distribution = match self.distribution.as_str() {
            "normal" => Distribution::Normal { mean: self.mean, cov: need(self.cov, "cov")? },
            "lognormal" => Distribution::LogNormal { cov: need(self.cov, "cov")? },
            "uniform" => Distribution::Uniform { min: need(self.min, "min")?, max: need(self.max, "max")? },
            d => return Err(InputError::new(format!("{field}.distribution: unknown distribution \"{d}\"; known: normal, lognormal, uniform"))),
        };
        let v = Variable {
            parameter,
            distribution,
        };
        v.check(&field).map_err(prefixed)?;
        Ok(v)
    }
}

impl Default for BridgeTmdConfig {
    fn default() -> Self {
        Self {
            scenario: None,
            tmd: Vec::new(),
            speed: 25.0,
            dt: 2e-3,
            objective: "d_max".into(),
            stroke_limit: None,
            stroke_penalty: 100.0,
            seed_classical: false,
            road: RoadConfig::default(),
            bridge: BeamConfig::default(),
            vehicle: VehicleConfig::default(),
            uncertainty: None,
        }
    }
}

fn prefixed(e: tmdopt_problems::ProblemsError) -> InputError {
    let s = e.to_string();
    if s.starts_with("problem.") {
        InputError::new(s)
    } else {
        InputError::new(format!("problem.{s}"))
    }
}

impl BridgeTmdConfig {
    /// The problem the config asks for: robust when `[problem.uncertainty]` is given
    /// (its sample drawn from `uncertainty.seed`, else `run_seed`), else deterministic.
    pub fn build_problem(
        &self,
        run_seed: u64,
    ) -> Result<Box<dyn tmdopt_algorithms::Problem>, InputError> {
        match &self.uncertainty {
            None => Ok(Box::new(self.build()?)),
            Some(u) => Ok(Box::new(self.build_robust(u, run_seed)?)),
        }
    }

    /// Validates and builds the robust problem.
    pub fn build_robust(
        &self,
        u: &UncertaintyConfig,
        run_seed: u64,
    ) -> Result<RobustBridgeTmd, InputError> {
        if self.road.harmonics_file.is_some() || self.road.samples_file.is_some() {
            return Err(InputError::new("problem.road: a robust problem draws its own ISO 8608 profiles; remove harmonics_file / samples_file"));
        }
        let road = if self.road.class.eq_ignore_ascii_case("smooth") {
            IsoProfile {
                gd0: 0.0,
                ..IsoProfile::class('A', 0).map_err(prefixed)?
            }
        } else {
            let mut chars = self.road.class.chars();
            match (chars.next(), chars.next()) {
                (Some(c), None) => IsoProfile::class(c, self.road.seed).map_err(prefixed)?,
                _ => return Err(InputError::new(format!("problem.road.class: unknown class \"{}\"; known: smooth, A, B, C, D, E, F, G, H", self.road.class))),
            }
        };
        let variables: Vec<Variable> = u
            .variable
            .iter()
            .enumerate()
            .map(|(i, v)| v.check(i))
            .collect::<Result<_, _>>()?;
        let limit = u.daf_limit.unwrap_or(1.4 - 0.007 * self.bridge.span);
        let statistic = match u.statistic.as_str() {
            "mean" => Statistic::Mean,
            "mean+std" => Statistic::MeanPlusStd(u.kappa),
            "quantile" => Statistic::Quantile(u.quantile),
            "exceedance" => Statistic::Exceedance(limit),
            s => return Err(InputError::new(format!("problem.uncertainty.statistic: unknown statistic \"{s}\"; known: mean, mean+std, quantile, exceedance"))),
        };
        let nominal = Nominal {
            bridge: self.bridge.clone(),
            vehicle: self.vehicle.clone(),
            road,
            speed: self.speed,
            dt: self.dt,
        };
        let seed = u.seed.unwrap_or(run_seed);
        let p = RobustBridgeTmd::new(
            &nominal,
            self.specs()?,
            &variables,
            u.samples,
            statistic,
            seed,
        )
        .map_err(prefixed)?;
        Ok(if u.refresh {
            p.with_refresh(&nominal, &variables, seed)
        } else {
            p
        })
    }

    fn specs(&self) -> Result<Vec<TmdSpec>, InputError> {
        Ok(match (self.scenario, self.tmd.is_empty()) {
            (Some(_), false) => {
                return Err(InputError::new(
                    "problem.scenario: give either a scenario or a [[problem.tmd]] list, not both",
                ))
            }
            (s, true) => scenario(s.unwrap_or(1)).map_err(prefixed)?,
            (None, false) => self
                .tmd
                .iter()
                .map(|t| TmdSpec {
                    node: t.node,
                    mass: t.mass,
                    k_bounds: t.k_bounds,
                    c_bounds: t.c_bounds,
                })
                .collect(),
        })
    }

    /// Validates and builds the problem (reads road tables).
    pub fn build(&self) -> Result<BridgeTmd, InputError> {
        let specs = self.specs()?;
        let beam = self.bridge.check().map_err(prefixed)?;
        let vehicle = self.vehicle.check().map_err(prefixed)?;
        let road = build_road(&self.road).map_err(|e| InputError::new(format!("problem.{e}")))?;
        let crossing = Crossing::new(beam, vehicle, road, self.speed, self.dt).map_err(prefixed)?;
        let objective = Objective::parse(&self.objective, self.stroke_limit, self.stroke_penalty)
            .map_err(prefixed)?;
        BridgeTmd::new(crossing, specs, objective, self.seed_classical).map_err(prefixed)
    }
}
