//! `tmdopt simulate`: one crossing of the bridge model from the command line.
//!
//! [`design`] reads `--design` files; [`report`] is the JSON document and its text.

pub mod building;
pub mod design;
mod files;
pub mod report;
pub mod sweep;

use std::path::PathBuf;
use std::time::Instant;

use tmdopt_problems::bridge::config::{code_limit_daf, RoadClass, SimulateConfig, TmdConfig};
use tmdopt_problems::bridge::model::beam::Modes;
use tmdopt_problems::bridge::model::system::Contact;
use tmdopt_problems::bridge::model::timestep::{auto_dt, check_time_step};
use tmdopt_problems::bridge::objective::{contact_warning, summarise, tuning};
use tmdopt_problems::bridge::speeds::SpeedRange;
use tmdopt_problems::bridge::time_step::TimeStep;

use crate::error::InputError;
use crate::output::check_writable_dir;
use crate::registry::DiskFiles;
pub use report::SimulateReport;

/// What `tmdopt simulate --help` says about `--out`: every file it writes.
pub const OUT_HELP: &str = "\
Files written with --out DIR (created if missing; checked before the crossing is computed):
  midspan.csv    time_s, dynamic_mm, static_mm, acceleration_m_s2: midspan, every time step
  envelope.csv   node, x_m, max_deflection_mm: largest downward deflection of every node
  result.json    the object --json prints (frequencies, d_max, DAF, strokes, config)
  midspan.svg    dynamic and static midspan deflection vs time
  envelope.svg   largest downward deflection along the span
With --speed-range also:
  sweep.csv      speed, dynamic_max_mm, daf, max_deck_acceleration: one row per speed
  sweep_displacement.svg   d_max vs speed
  sweep_acceleration.svg   largest deck acceleration vs speed

With a building config (a [building] section), --out DIR writes:
  floors.csv     floor, displacement_mm, drift_mm, acceleration_m_s2 (RMS, or mean peak over records)
  result.json    the object --json prints
  profile.svg    displacement and drift per floor
  history.csv    records: time_s, ground_m_s2, top_displacement_mm, top_acceleration_m_s2 and
                 tmdN_stroke_mm of the first record
  history.svg    records: roof displacement vs time (first record)";

/// Flags of `tmdopt simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Simulation config (TOML); without it, the paper case.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// The TMDs an optimisation found: a `run` result (`result.json`, or `run --json`
    /// saved to a file; also sets its crossing unless --config is given), a `study`
    /// results.json (its recommendation) or a TOML of `[[tmd]]` tables.
    #[arg(long, value_name = "FILE")]
    pub design: Option<PathBuf>,
    /// Vehicle speed (m/s).
    #[arg(long)]
    pub speed: Option<f64>,
    /// Time step (s), or `auto` (the largest step with 40 steps per period of every mode
    /// that matters); checked against the bridge's, vehicle's and TMDs' frequencies.
    #[arg(long, value_name = "SECONDS|auto", value_parser = parse_dt)]
    pub dt: Option<TimeStep>,
    /// Tyre contact: `bilateral` (the paper's: tyres may pull the road) or `unilateral`
    /// (a tyre carries no tension: it leaves the road and lands again).
    #[arg(long, value_name = "MODEL", value_parser = parse_contact)]
    pub contact: Option<Contact>,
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
    /// Overwrite the results of another simulation in --out (a folder whose result.json
    /// records another config is refused without it).
    #[arg(long, requires = "out")]
    pub force: bool,
    /// Use the dense reference integrator (slow; for cross-checking the fast path).
    #[arg(long)]
    pub dense: bool,
    /// Bridge modes of the fast path: `all` (exact) or a number N (the lowest N plus the
    /// static correction of the others); sets `bridge.modes`.
    #[arg(long, value_name = "all|N", value_parser = parse_modes)]
    pub modes: Option<Modes>,
    /// One crossing per speed FROM, FROM+STEP, … TO (m/s), in parallel: `--json` adds
    /// `sweep` and `sweep_maxima`, `--out` sweep.csv and the response against speed.
    #[arg(long, value_name = "FROM:TO:STEP", value_parser = parse_speed_range, allow_hyphen_values = true)]
    pub speed_range: Option<SpeedRange>,
}

/// `--speed-range FROM:TO:STEP` (m/s), checked.
fn parse_speed_range(s: &str) -> Result<SpeedRange, String> {
    let r: SpeedRange = s.parse()?;
    r.speeds("").map_err(|e| e.to_string())?;
    Ok(r)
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

/// `--dt`: seconds or `auto`.
fn parse_dt(s: &str) -> Result<TimeStep, String> {
    s.parse()
}

/// `--contact`: the config's values, case-insensitive.
fn parse_contact(s: &str) -> Result<Contact, String> {
    serde_json::from_value(serde_json::Value::String(s.to_ascii_lowercase()))
        .map_err(|_| format!("contact: expected bilateral or unilateral, got \"{s}\""))
}

/// `--modes`: `all` or a count (checked with the bridge).
fn parse_modes(s: &str) -> Result<Modes, String> {
    s.parse().map_err(|e| format!("bridge.modes: {e}"))
}

/// `--road-class`: smooth or A..H (case-insensitive).
fn parse_road_class(s: &str) -> Result<RoadClass, String> {
    s.parse().map_err(|e| format!("road.class: {e}"))
}

/// The config to simulate, from `--config`, `--design` and the flags (flags last); and
/// the name of the file errors in it are attributed to.
fn effective_config(
    args: &SimulateArgs,
) -> Result<(SimulateConfig, Option<String>, Option<design::DesignSource>), InputError> {
    let mut origin = args.config.as_ref().map(|p| p.display().to_string());
    let mut cfg: SimulateConfig = match &args.config {
        Some(p) => crate::assess::read(p)?.0,
        None => SimulateConfig::default(),
    };
    let mut source = None;
    if let Some(path) = &args.design {
        let d = design::read(path)?;
        match d.crossing {
            Some(c) if args.config.is_none() => {
                cfg = c;
                origin = Some(d.source.file.clone());
            }
            _ => cfg.tmd = d.tmds,
        }
        if let Some(v) = d.speed {
            cfg.speed = v;
        }
        source = Some(d.source);
    }
    if let Some(v) = args.speed {
        cfg.speed = v;
    }
    if let Some(v) = args.dt {
        cfg.dt = v;
    }
    if let Some(c) = args.contact {
        cfg.contact = c;
    }
    if let Some(m) = args.modes {
        cfg.bridge.modes = Some(m);
        cfg.bridge.mode_cutoff_hz = None;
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
    Ok((cfg, origin, source))
}

/// Runs `tmdopt simulate`.
pub fn simulate(args: SimulateArgs) -> anyhow::Result<i32> {
    // Before any work: an unwritable --out fails at once.
    if let Some(dir) = &args.out {
        check_writable_dir("--out", dir)?;
    }
    if let Some(path) = &args.config {
        let table =
            crate::config::expect_kind(path, crate::config::FileKind::Simulation, "simulate")?;
        if table.is_some_and(|t| t.contains_key("building")) {
            return building::simulate_building(&args, path);
        }
    }
    let (cfg, origin, design) = effective_config(&args)?;
    if let Some(dir) = &args.out {
        let identity = [("config", serde_json::to_value(&cfg)?)];
        crate::output::claim_out_dir(dir, "result.json", &identity, args.force)?;
    }
    let in_file = |e: tmdopt_problems::ConfigError| match &origin {
        Some(o) => InputError::new(format!("{o}: {e}")),
        None => InputError::from(e),
    };
    let (sim, tmds) = cfg.build(&DiskFiles).map_err(in_file)?;
    let mut warnings = check_time_step(&sim, &tmds).map_err(|e| in_file(e.into()))?;
    if cfg.dt.seconds().is_none() {
        let (_, why) = auto_dt(sim.beam(), sim.vehicle(), sim.acceleration_cutoff_hz());
        errln!("{why}");
    }
    // Before the crossing: a long one says so before it starts.
    for w in &warnings {
        errln!("warning: {w}");
    }
    let beam = sim.beam();
    let start = Instant::now();
    let resp = if args.dense {
        sim.simulate_dense(&tmds)
    } else {
        sim.simulate(&tmds)
    }
    .map_err(|e| in_file(e.into()))?;
    let wall_s = start.elapsed().as_secs_f64();
    let stat = sim.static_crossing().map_err(|e| in_file(e.into()))?;
    let d_static = stat.d_static();
    let stat = stat.midspan;
    let perf = summarise(&resp, d_static);
    let contact = contact_warning(sim.contact(), &perf.min_contact_force);
    if let Some(w) = &contact {
        errln!("warning: {w}");
    }
    warnings.extend(contact);
    if let Some(expected) = design.as_ref().and_then(|d| d.expected_dynamic_max_mm) {
        let got = resp.d_max() * 1e3;
        if got == expected {
            errln!(
                "design: d_max {} mm, as in the run's result",
                crate::text::number(got)
            );
        } else {
            errln!(
                "design: d_max {} mm on this crossing, {} mm in the run's result (the flags changed the crossing)",
                crate::text::number(got),
                crate::text::number(expected)
            );
        }
    }
    let deck = resp.max_deck_acceleration().unwrap_or((0.0, 1));
    let sweep_rows = match &args.speed_range {
        Some(r) => {
            let speeds = r.speeds("--speed-range").map_err(InputError::from)?;
            Some(sweep::sweep(&cfg, &tmds, &speeds, &DiskFiles).map_err(in_file)?)
        }
        None => None,
    };
    let (w, _) = beam.modes();
    let (f, zeta) = tuning(&tmds, beam.omega1())
        .into_iter()
        .map(|t| (t.frequency_ratio, t.damping_ratio))
        .unzip();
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
        daf: perf.daf,
        code_limit_daf: code_limit_daf(beam.span()),
        max_acceleration: perf.max_acceleration,
        max_acceleration_m_s2: perf.max_acceleration,
        max_deck_acceleration: deck.0,
        max_deck_acceleration_node: deck.1,
        acceleration_cutoff_hz: sim.acceleration_cutoff_hz(),
        spans_m: beam.spans().to_vec(),
        support_nodes: beam.support_nodes().to_vec(),
        tmd_max_stroke_mm: perf.tmd_max_stroke.iter().map(|s| s * 1e3).collect(),
        tmd_frequency_ratio: f,
        tmd_damping_ratio: zeta,
        contact_lost: perf.contact_lost(),
        min_contact_force_n: perf.min_contact_force,
        warnings,
        design,
        steps: sim.steps(),
        dt_s: sim.dt(),
        dofs: sim.dofs(tmds.len()),
        bridge_modes: if args.dense {
            beam.free_dofs()
        } else {
            sim.modes()
        },
        wall_s,
        sweep_maxima: sweep_rows.as_deref().map(sweep::maxima),
        sweep: sweep_rows,
        config: cfg,
        on_tyres: sim.vehicle().axles.iter().any(|a| a.tyre.is_some()),
    };
    if let Some(dir) = &args.out {
        let node_x: Vec<f64> = (1..=beam.nodes()).map(|n| beam.node_x(n)).collect();
        files::write_files(dir, &report, &resp, &stat, &node_x)?;
    }
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&report)?)?;
    } else {
        outln!("{}", report.text())?;
    }
    Ok(0)
}
