//! `tmdopt design`: the classical TMD designs (Den Hartog, Warburton) of a bridge.

use serde::Serialize;
use tmdopt_problems::bridge::model::beam::BeamConfig;
use tmdopt_problems::bridge::model::classical::{design, Method};

use crate::config::{parse_toml, read_toml};
use crate::error::InputError;

/// A classical tuning rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
#[value(rename_all = "kebab-case")]
pub enum DesignMethod {
    /// Den Hartog (1956): undamped structure, harmonic force.
    DenHartog,
    /// Warburton (1982): undamped structure, harmonic force, minimum displacement.
    Warburton,
}

impl DesignMethod {
    fn name(self) -> &'static str {
        match self {
            DesignMethod::DenHartog => "den-hartog",
            DesignMethod::Warburton => "warburton",
        }
    }
}

/// Flags of `tmdopt design`.
#[derive(Debug, clap::Args)]
pub struct DesignArgs {
    /// The tuning rule.
    #[arg(long, value_enum, ignore_case = true, default_value = "den-hartog")]
    pub method: DesignMethod,
    /// TMD mass (kg). Defaults to 3% of the bridge mass.
    #[arg(long)]
    pub mass: Option<f64>,
    /// 1-based node. Defaults to midspan.
    #[arg(long)]
    pub node: Option<usize>,
    /// The bridge: a `simulate` config (its `[bridge]`) or a `run` config of
    /// `bridge-tmd` (its `[problem.bridge]`). Defaults to the paper's bridge.
    #[arg(long, value_name = "FILE")]
    pub config: Option<std::path::PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// The JSON of `tmdopt design`. Field names are a public contract.
#[derive(Debug, Serialize)]
struct DesignReport {
    method: &'static str,
    /// 1-based node.
    node: usize,
    /// Mass (kg).
    mass: f64,
    /// Stiffness (N/m).
    k: f64,
    /// Damping (N·s/m).
    c: f64,
    /// Mass ratio to the first mode's modal mass.
    mu: f64,
    /// Frequency ratio f_TMD / f_1.
    f: f64,
    /// Damping ratio of the TMD.
    zeta: f64,
    /// Modal mass of the first mode at the node (kg).
    modal_mass: f64,
    /// First circular frequency (rad/s).
    omega: f64,
    tmdopt_version: &'static str,
}

/// The `[bridge]` of a simulate config or the `[problem.bridge]` of a run config; errors
/// name the file and the key.
fn bridge_of(path: &std::path::Path) -> Result<(BeamConfig, &'static str), InputError> {
    let file = path.display();
    let v: toml::Table = read_toml(path)?;
    let (section, field) = match v.get("problem") {
        Some(p) => (p.get("bridge"), "problem.bridge"),
        None => (v.get("bridge"), "bridge"),
    };
    let Some(section) = section else {
        return Ok((BeamConfig::default(), field));
    };
    let text = toml::to_string(section).map_err(|e| InputError::new(format!("{file}: {e}")))?;
    let beam = parse_toml(&text, &format!("{file}: {field}"))?;
    Ok((beam, field))
}

/// Runs `tmdopt design` on the paper's bridge or the bridge of `--config`.
pub fn design_cmd(args: DesignArgs) -> anyhow::Result<i32> {
    let method = match args.method {
        DesignMethod::DenHartog => Method::DenHartog,
        DesignMethod::Warburton => Method::Warburton,
    };
    let beam = match &args.config {
        None => BeamConfig::default().check().map_err(InputError::from)?,
        Some(path) => {
            let (cfg, field) = bridge_of(path)?;
            // BeamConfig's errors name `bridge.…`; a run config nests it in `problem`.
            let parent = field
                .strip_suffix("bridge")
                .unwrap_or("")
                .trim_end_matches('.');
            cfg.check().map_err(|e| {
                let e = if parent.is_empty() {
                    e
                } else {
                    e.under(parent)
                };
                InputError::new(format!("{}: {e}", path.display()))
            })?
        }
    };
    let mass = args.mass.unwrap_or(0.03 * beam.total_mass());
    let node = args.node.unwrap_or(beam.nodes() / 2 + 1);
    let d = design(&beam, method, mass, node).map_err(|e| InputError::new(format!("--{e}")))?;
    let name = args.method.name();
    if args.json {
        let r = DesignReport {
            method: name,
            node: d.node,
            mass: d.mass,
            k: d.k,
            c: d.c,
            mu: d.mu,
            f: d.f,
            zeta: d.zeta,
            modal_mass: d.modal_mass,
            omega: d.omega,
            tmdopt_version: crate::VERSION,
        };
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        println!(
            "{name} TMD at node {}: m = {:.1} kg, k = {:.6e} N/m, c = {:.6e} N s/m (mu = {:.5}, f = {:.5}, zeta = {:.5})",
            d.node, d.mass, d.k, d.c, d.mu, d.f, d.zeta
        );
    }
    Ok(0)
}
