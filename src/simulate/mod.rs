//! `tmdopt simulate`: one crossing of the bridge model from the command line.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;
use tmdopt_problems::bridge::config::{code_limit_daf, RoadClass, SimulateConfig, TmdConfig};
use tmdopt_problems::bridge::model::system::Response;

use crate::config::read_toml;
use crate::error::InputError;
use crate::output::{check_writable_dir, csv_bytes, write_atomic};
use crate::plots::{line_chart, Chart, Series};
use crate::registry::DiskFiles;

/// What `tmdopt simulate --help` says about `--out`: every file it writes.
pub const OUT_HELP: &str = "\
Files written with --out DIR (created if missing; checked before the crossing is computed):
  midspan.csv    time_s, dynamic_mm, static_mm, acceleration_m_s2: midspan, every time step
  envelope.csv   node, x_m, max_deflection_mm: largest downward deflection of every node
  result.json    the object --json prints (frequencies, d_max, DAF, strokes, config)
  midspan.svg    dynamic and static midspan deflection vs time
  envelope.svg   largest downward deflection along the span";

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
    /// `smooth` or an ISO 8608 class A..H (case-insensitive).
    #[arg(long, value_name = "CLASS", value_parser = parse_road_class)]
    pub road_class: Option<RoadClass>,
    /// Seed of the road's phases.
    #[arg(long)]
    pub road_seed: Option<u64>,
    /// Road from a harmonics table (CSV `n,amplitude,phase`).
    #[arg(long)]
    pub road_harmonics: Option<PathBuf>,
    /// A TMD as NODE:MASS:K:C (kg, N/m, N·s/m); repeatable.
    #[arg(long, value_name = "NODE:MASS:K:C", value_parser = parse_tmd, allow_hyphen_values = true)]
    pub tmd: Vec<TmdConfig>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Write midspan.csv, envelope.csv, result.json, midspan.svg and envelope.svg into
    /// this folder (see below).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Use the dense reference integrator (slow; for cross-checking the fast path).
    #[arg(long)]
    pub dense: bool,
}

/// `--tmd NODE:MASS:K:C` (kg, N/m, N·s/m).
fn parse_tmd(s: &str) -> Result<TmdConfig, String> {
    let bad = || format!("expected NODE:MASS:K:C, got \"{s}\"");
    let parts: Vec<&str> = s.split(':').collect();
    if parts.len() != 4 {
        return Err(bad());
    }
    let num = |p: &str| p.parse::<f64>().map_err(|_| bad());
    Ok(TmdConfig {
        node: parts[0].parse().map_err(|_| bad())?,
        mass: num(parts[1])?,
        k: num(parts[2])?,
        c: num(parts[3])?,
    })
}

/// `--road-class`: smooth or A..H (case-insensitive).
fn parse_road_class(s: &str) -> Result<RoadClass, String> {
    s.parse().map_err(|e| format!("road.class: {e}"))
}

/// A row of `midspan.csv`.
#[derive(Serialize)]
struct MidspanRow {
    time_s: f64,
    dynamic_mm: f64,
    static_mm: f64,
    acceleration_m_s2: f64,
}

/// A row of `envelope.csv`.
#[derive(Serialize)]
struct EnvelopeRow {
    node: usize,
    x_m: f64,
    max_deflection_mm: f64,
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
    if let Some(dir) = &args.out {
        check_writable_dir("--out", dir)?;
    }
    let origin = args.config.as_ref().map(|p| p.display().to_string());
    // Every error of the crossing starts with the config file's name, as `run`'s do.
    let at_origin = |e: tmdopt_problems::ConfigError| match &origin {
        Some(o) => InputError::new(format!("{o}: {e}")),
        None => InputError::from(e),
    };
    let mut cfg: SimulateConfig = match &args.config {
        Some(p) => read_toml(p)?,
        None => SimulateConfig::default(),
    };
    if let Some(v) = args.speed {
        cfg.speed = v;
    }
    if args.smooth {
        cfg.road.class = RoadClass::Smooth;
    }
    if let Some(c) = args.road_class {
        cfg.road.class = c;
    }
    if let Some(s) = args.road_seed {
        cfg.road.seed = s;
    }
    if let Some(h) = &args.road_harmonics {
        cfg.road.harmonics_file = Some(h.clone());
    }
    cfg.tmd.extend(args.tmd.iter().copied());
    let (sim, tmds) = cfg.build(&DiskFiles).map_err(at_origin)?;
    let beam = sim.beam();
    let start = Instant::now();
    let resp = if args.dense {
        sim.simulate_dense(&tmds)
    } else {
        sim.simulate(&tmds)
    }
    .map_err(at_origin)?;
    let wall_s = start.elapsed().as_secs_f64();
    let stat = sim.static_crossing().map_err(at_origin)?;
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
        vehicle_frequencies_hz: sim.vehicle().frequencies_hz(),
        static_max_mm: d_static * 1e3,
        dynamic_max_mm: resp.d_max() * 1e3,
        daf: resp.d_max() / d_static,
        code_limit_daf: code_limit_daf(beam.span()),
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
        let hist: Vec<MidspanRow> = resp
            .time
            .iter()
            .zip(&resp.midspan)
            .zip(&stat)
            .zip(&resp.midspan_acceleration)
            .map(|(((&time_s, d), st), &acceleration_m_s2)| MidspanRow {
                time_s,
                dynamic_mm: d * 1e3,
                static_mm: st * 1e3,
                acceleration_m_s2,
            })
            .collect();
        write_atomic(&dir.join("midspan.csv"), &csv_bytes(&hist)?)?;
        let le = beam.element_length();
        let env: Vec<EnvelopeRow> = resp
            .node_max
            .iter()
            .enumerate()
            .map(|(i, d)| EnvelopeRow {
                node: i + 1,
                x_m: i as f64 * le,
                max_deflection_mm: d * 1e3,
            })
            .collect();
        write_atomic(&dir.join("envelope.csv"), &csv_bytes(&env)?)?;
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
