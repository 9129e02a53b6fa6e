//! `tmdopt design`: the classical TMD designs of a bridge (Den Hartog, Warburton) or of a
//! building (Den Hartog, Warburton, Sadek et al., Tsai–Lin).

use std::path::Path;

use serde::Serialize;
use tmdopt_problems::bridge::config::BeamConfig;
use tmdopt_problems::bridge::model::classical::{design, Method};
use tmdopt_problems::building::classical::{tune, Rule};
use tmdopt_problems::building::config::BuildingConfig;
use tmdopt_problems::ConfigError;

use crate::config::{parse_toml, read_toml, FileKind};
use crate::error::InputError;

/// A classical tuning rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
#[value(rename_all = "kebab-case")]
pub enum DesignMethod {
    /// Den Hartog (1956): undamped structure, harmonic force.
    DenHartog,
    /// Warburton (1982): undamped structure, minimum displacement; harmonic force for a
    /// bridge, white-noise base acceleration for a building.
    Warburton,
    /// Sadek et al. (1997): damped building under earthquakes (buildings only).
    Sadek,
    /// Tsai & Lin (1993): damped structure, harmonic base excitation (buildings only).
    TsaiLin,
}

impl DesignMethod {
    fn name(self) -> &'static str {
        match self {
            DesignMethod::DenHartog => "den-hartog",
            DesignMethod::Warburton => "warburton",
            DesignMethod::Sadek => "sadek",
            DesignMethod::TsaiLin => "tsai-lin",
        }
    }
}

/// Flags of `tmdopt design`.
#[derive(Debug, clap::Args)]
pub struct DesignArgs {
    /// The tuning rule.
    #[arg(long, value_enum, ignore_case = true, default_value = "den-hartog")]
    pub method: DesignMethod,
    /// TMD mass (kg). Defaults to 3% of the bridge mass. Refused above the first mode's
    /// modal mass at the node (mu > 1); a warning above a tenth of it (mu > 0.1).
    #[arg(long)]
    pub mass: Option<f64>,
    /// 1-based node. Defaults to midspan.
    #[arg(long)]
    pub node: Option<usize>,
    /// Building configs: the TMD's floor (1 = lowest). Defaults to the roof.
    #[arg(long)]
    pub floor: Option<usize>,
    /// The structure: a `simulate` config (its `[bridge]` or `[building]`) or a `run`
    /// config of `bridge-tmd` or `building-tmd` (its `[problem.bridge]` or
    /// `[problem.building]`). Defaults to the paper's bridge. For a building, --mass
    /// defaults to 3% of its mass.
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

/// The `[KEY]` of a simulate config or the `[problem.KEY]` of a run config (`table`, read
/// from `path`), parsed, with the section that holds it (`""` or `"problem"`); `None` if
/// the file has none. Errors name the file and the key.
fn section_of<T: serde::de::DeserializeOwned>(
    table: &toml::Table,
    path: &Path,
    key: &str,
) -> Result<Option<(T, &'static str)>, InputError> {
    let (section, parent) = match table.get("problem") {
        Some(p) => (p.get(key), "problem"),
        None => (table.get(key), ""),
    };
    let Some(section) = section else {
        return Ok(None);
    };
    let file = path.display();
    let field = if parent.is_empty() {
        key.to_string()
    } else {
        format!("{parent}.{key}")
    };
    let text = toml::to_string(section).map_err(|e| InputError::new(format!("{file}: {e}")))?;
    Ok(Some((
        parse_toml(&text, &format!("{file}: {field}"))?,
        parent,
    )))
}

/// A config that describes no bridge: a run config of another problem (`f1`) or a file
/// that is neither a run nor a simulate config (a bench's). A simulate config or a
/// `bridge-tmd` run config without `[bridge]` is the paper's bridge.
fn refuse_without_bridge(table: &toml::Table, path: &Path) -> Result<(), InputError> {
    let file = path.display();
    let problem = match FileKind::of(table) {
        FileKind::Simulation => return Ok(()),
        FileKind::Bench => {
            return Err(InputError::new(format!(
                "--config: {file} is a bench config; design takes a simulate config or a run config of bridge-tmd or building-tmd"
            )))
        }
        FileKind::Run => table
            .get("problem")
            .and_then(|p| p.get("name"))
            .and_then(|n| n.as_str())
            .unwrap_or("bridge-tmd"),
    };
    if problem == "bridge-tmd" {
        return Ok(());
    }
    Err(InputError::new(format!(
        "--config: {file}: problem {problem} has no bridge or building; design takes a simulate config or a run config of bridge-tmd or building-tmd"
    )))
}

/// A section's check error as an input error naming the file, with the section's parent
/// (`problem` in a run config) in front of the field path.
fn in_file<'a>(path: &'a Path, parent: &'a str) -> impl Fn(ConfigError) -> InputError + 'a {
    move |e| {
        let e = if parent.is_empty() {
            e
        } else {
            e.under(parent)
        };
        InputError::new(format!("{}: {e}", path.display()))
    }
}

/// Runs `tmdopt design` on the paper's bridge or the bridge of `--config`.
pub fn design_cmd(args: DesignArgs) -> anyhow::Result<i32> {
    let table: Option<toml::Table> = args.config.as_deref().map(read_toml).transpose()?;
    if let (Some(path), Some(t)) = (&args.config, &table) {
        if let Some((building, parent)) = section_of::<BuildingConfig>(t, path, "building")? {
            return building_design(&args, path, building, parent);
        }
    }
    if args.floor.is_some() {
        return Err(
            InputError::new("--floor: applies to building configs; a bridge takes --node").into(),
        );
    }
    let method = match args.method {
        DesignMethod::DenHartog => Method::DenHartog,
        DesignMethod::Warburton => Method::Warburton,
        m @ (DesignMethod::Sadek | DesignMethod::TsaiLin) => {
            return Err(InputError::new(format!(
            "--method: {} is a seismic rule for buildings; a bridge takes den-hartog or warburton",
            m.name()
        ))
            .into())
        }
    };
    let beam = match (&args.config, &table) {
        (Some(path), Some(t)) => {
            refuse_without_bridge(t, path)?;
            // BeamConfig's errors name `bridge.…`; a run config nests it in `problem`.
            let (cfg, parent) =
                section_of::<BeamConfig>(t, path, "bridge")?.unwrap_or((BeamConfig::default(), ""));
            cfg.check().map_err(in_file(path, parent))?
        }
        _ => BeamConfig::default().check().map_err(InputError::from)?,
    };
    let mass = args.mass.unwrap_or(0.03 * beam.total_mass());
    let node = args.node.unwrap_or(beam.reference_node());
    let d = design(&beam, method, mass, node).map_err(|e| InputError::new(format!("--{e}")))?;
    // μ = mass / modal mass. Den Hartog's and Warburton's rules are derived for a light
    // absorber; past μ = 1 the "damper" outweighs the mode it should damp (and
    // Warburton's formula turns imaginary at μ = 2).
    let light = 0.1 * d.modal_mass;
    if d.mu > 1.0 {
        return Err(InputError::new(format!(
            "--mass: {mass} kg is mu = {:.3} times the first mode's modal mass at node {} ({:.0} kg); a TMD needs mu <= 1 and the classical rules are meant for mu <= 0.1 (at most {light:.0} kg here)",
            d.mu, d.node, d.modal_mass
        ))
        .into());
    }
    if d.mu > 0.1 {
        errln!(
            "warning: --mass: {mass} kg gives mu = {:.3} > 0.1; the classical rules are meant for light TMDs (mu <= 0.1, at most {light:.0} kg here)",
            d.mu
        );
    }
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
        outln!("{}", serde_json::to_string_pretty(&r)?)?;
    } else {
        outln!(
            "{name} TMD at node {}: m = {:.1} kg, k = {:.6e} N/m, c = {:.6e} N s/m (mu = {:.5}, f = {:.5}, zeta = {:.5})",
            d.node, d.mass, d.k, d.c, d.mu, d.f, d.zeta
        )?;
    }
    Ok(0)
}

/// `tmdopt design` for a building.
fn building_design(
    args: &DesignArgs,
    path: &Path,
    cfg: BuildingConfig,
    parent: &str,
) -> anyhow::Result<i32> {
    if args.node.is_some() {
        return Err(InputError::new("--node: applies to bridges; a building takes --floor").into());
    }
    let building = cfg.check().map_err(in_file(path, parent))?;
    let rule = match args.method {
        DesignMethod::DenHartog => Rule::DenHartog,
        DesignMethod::Warburton => Rule::Warburton,
        DesignMethod::Sadek => Rule::Sadek,
        DesignMethod::TsaiLin => Rule::TsaiLin,
    };
    let mass = args.mass.unwrap_or(0.03 * building.total_mass());
    let floor = args.floor.unwrap_or(building.floors());
    let t = tune(&building, rule, mass, floor).map_err(|e| InputError::new(format!("--{e}")))?;
    if t.mu > 0.1 {
        errln!(
            "warning: --mass: {mass} kg gives mu = {:.3} > 0.1; the classical rules are meant for light TMDs",
            t.mu
        );
    }
    let name = args.method.name();
    if args.json {
        let r = BuildingDesignReport {
            method: name,
            floor: t.tmd.floor,
            mass: t.tmd.mass,
            k: t.tmd.k,
            c: t.tmd.c,
            mu: t.mu,
            f: t.f,
            zeta: t.zeta,
            modal_mass: t.modal_mass,
            omega: t.omega,
            tmdopt_version: crate::VERSION,
        };
        outln!("{}", serde_json::to_string_pretty(&r)?)?;
    } else {
        outln!(
            "{name} TMD on floor {}: m = {:.1} kg, k = {:.6e} N/m, c = {:.6e} N s/m (mu = {:.5}, f = {:.5}, zeta = {:.5})",
            t.tmd.floor, t.tmd.mass, t.tmd.k, t.tmd.c, t.mu, t.f, t.zeta
        )?;
    }
    Ok(0)
}

/// The JSON of `tmdopt design` for a building. Field names are a public contract.
#[derive(Debug, Serialize)]
struct BuildingDesignReport {
    method: &'static str,
    /// 1-based floor.
    floor: usize,
    /// Mass (kg).
    mass: f64,
    /// Stiffness (N/m).
    k: f64,
    /// Damping (N·s/m).
    c: f64,
    /// Mass ratio to the first mode's modal mass (mode = 1 at the floor).
    mu: f64,
    /// Frequency ratio f_TMD / f_1.
    f: f64,
    /// Damping ratio of the TMD.
    zeta: f64,
    /// Modal mass of the first mode at the floor (kg).
    modal_mass: f64,
    /// First circular frequency (rad/s).
    omega: f64,
    tmdopt_version: &'static str,
}
