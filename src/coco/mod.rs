//! COCO's experiment data, as `cocoex.Observer("bbob", …)` writes it, so that
//! `python -m cocopp DIR` post-processes a tmdopt run or bench with no edits.
//!
//! For one algorithm a folder holds per function `bbobexp_f{id}.info` and
//! `data_f{id}/bbobexp_f{id}_DIM{d}.{dat,tdat,rdat,mdat}`:
//!
//! - `.info`: per (function, dimension) group a line `suite = 'bbob', funcId = …, DIM = …,
//!   Precision = 1.000e-08, algId = '…', coco_version = '…', logger = 'bbob', data_format
//!   = 'bbob-new2', settings = ''`, a comment line `% {algorithm info}`, and the data
//!   file followed by `, {instance}:{evaluations}|{best f − f_opt, %.1e}` per run.
//! - `.dat` (target-aligned): a line at the first evaluation and whenever the best
//!   `f − f_opt` passes one of 20 log-spaced targets per decade (down to 1e-8) or a
//!   multiple of 1e5, and at the last evaluation.
//! - `.tdat` (evaluation-aligned): a line at evaluations ⌊10^(i/20)⌋ and at d·{1, 2,
//!   5}·10^k, and at the last evaluation.
//! - `.rdat` and `.mdat`: the header of each run only (tmdopt signals no restarts and
//!   recommends no solutions).
//!
//! A data line is `evals 0 {best f − f_opt} {f} {best f}` (`%+10.9e`), then the point
//! (`%+5.4e`) when the dimension is below 7 — the current point in `.tdat` and at an
//! improvement, the best point on the final line. These rules are COCO 2.8's
//! (`logger_bbob.cpp`, `coco_observer.cpp`); `python/tests/test_coco.py` feeds the same
//! points to this writer and to `cocoex` and compares the files line by line.
//!
//! A folder is rewritten whole from its runs (kept in `tmdopt-coco.json`), in the order
//! they were added, exactly as one observer session that saw those runs in that order:
//! a new (function, dimension) after another starts a new `.info` line and, when its
//! data file is taken, a new one named `…_DIM{d}-0001.dat`.

pub mod art;
mod folder;
mod run;

pub use folder::CocoExperiment;
pub use run::{CocoRun, CocoRunData};

use std::path::Path;

/// The COCO version whose output this writer reproduces (the `.info` files' `coco_version`).
pub const COCO_VERSION: &str = "2.8.2";

/// Values COCO writes for an infinite or NaN cost (`INFINITY_FOR_LOGGING`,
/// `NAN_FOR_LOGGING`).
pub(crate) const INFINITY_FOR_LOGGING: f64 = 3e21;

/// Log-spaced target triggers per decade of `f − f_opt`, and the smallest target.
pub(crate) const TARGETS_PER_DECADE: f64 = 20.0;
pub(crate) const LOG_PRECISION: f64 = 1e-8;
/// The linear targets' spacing (COCO's `lin_target_precision`).
pub(crate) const LIN_PRECISION: f64 = 1e5;
/// Evaluation triggers per decade, and the base evaluations (times the dimension).
pub(crate) const EVALUATIONS_PER_DECADE: f64 = 20.0;
pub(crate) const BASE_EVALUATIONS: [u64; 3] = [1, 2, 5];
/// Points are written only below this dimension.
pub(crate) const MAX_DIM_WITH_X: usize = 7;

pub(crate) const INDEX_FILE: &str = "tmdopt-coco.json";

/// A number as C's `printf("%{+}.{prec}e")` writes it: at least two exponent digits.
pub fn c_exp(v: f64, prec: usize, plus: bool) -> String {
    let sign = if v.is_sign_negative() {
        "-"
    } else if plus {
        "+"
    } else {
        ""
    };
    if v.is_nan() {
        return format!("{sign}nan");
    }
    if v.is_infinite() {
        return format!("{sign}inf");
    }
    let s = format!("{:.prec$e}", v.abs());
    let (mantissa, exp) = s.split_once('e').expect("`{:e}` has an exponent");
    let exp: i32 = exp.parse().expect("`{:e}`'s exponent is an integer");
    let esign = if exp < 0 { '-' } else { '+' };
    format!("{sign}{mantissa}e{esign}{:02}", exp.abs())
}

/// COCO's function id and suite of a catalogue problem with a known optimum: BBOB's
/// number in `bbob`, otherwise its IOH id in `tmdopt`; `None` without a known optimum.
pub fn function_of(
    problem_name: &str,
    ioh_id: u32,
    known_optimum: Option<f64>,
) -> Option<(u32, &'static str)> {
    known_optimum?;
    match crate::ioh::IohFunction::bbob(problem_name) {
        Some(f) => Some((f.id, "bbob")),
        None => Some((ioh_id, "tmdopt")),
    }
}

/// The logger of a run on the catalogue problem `name` (its table `params`, without
/// `name`), for `flag`'s COCO folder; an input error for a problem without a known
/// optimum.
pub fn run_logger(
    flag: &str,
    name: &str,
    params: &crate::registry::Params,
    problem: &dyn tmdopt_algorithms::Problem,
) -> Result<CocoRun, crate::error::InputError> {
    let ioh_id =
        tmdopt_problems::catalogue::find(name).map_or(crate::ioh::TMDOPT_IDS, |e| e.ioh_id);
    let (function, suite) = function_of(name, ioh_id, problem.known_optimum()).ok_or_else(|| {
        crate::error::InputError::new(format!(
            "{flag}: COCO's data are gaps f − f_opt; {name} has no known optimum (use --ioh, or a bench's ECDFs over relative targets)"
        ))
    })?;
    Ok(CocoRun::new(
        suite,
        function,
        problem.dim(),
        crate::ioh::instance_of(params),
        problem.known_optimum().expect("checked"),
    ))
}

/// Appends one finished run to the COCO folder `dir` of `algorithm`.
pub fn append_run(dir: &Path, algorithm: &str, info: &str, log: CocoRun) -> anyhow::Result<()> {
    let mut exp = CocoExperiment::new(algorithm, info);
    exp.runs.extend(log.finish());
    CocoExperiment::append(dir, exp)
}

/// The logger of `tmdopt run --coco`: `None` without the flag; an input error for a
/// problem of several objectives or without a known optimum.
pub fn for_run(
    dir: Option<&Path>,
    cfg: &crate::config::RunConfig,
) -> Result<Option<CocoRun>, crate::error::InputError> {
    if dir.is_none() {
        return Ok(None);
    }
    let m = cfg.problem.objectives();
    if m > 1 {
        return Err(crate::error::InputError::new(format!(
            "--coco: COCO's bbob data are for one objective; {} has {m}",
            cfg.problem_name
        )));
    }
    let mut params = cfg.raw.problem.clone();
    params.remove("name");
    run_logger("--coco", &cfg.problem_name, &params, cfg.problem.as_ref()).map(Some)
}

/// Appends a finished `tmdopt run --coco DIR` to DIR, under the optimiser's name.
pub fn finish_run(dir: &Path, cfg: &crate::config::RunConfig, log: CocoRun) -> anyhow::Result<()> {
    append_run(dir, &cfg.optimizer_name, &crate::ioh::run_info(cfg)?, log)
}

#[cfg(test)]
mod tests;
