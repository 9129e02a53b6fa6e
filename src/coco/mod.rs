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

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};
use tmdopt_algorithms::EvaluationLog;

use crate::output::{path_error, write_atomic};

/// The COCO version whose output this writer reproduces (the `.info` files' `coco_version`).
pub const COCO_VERSION: &str = "2.8.2";

/// Values COCO writes for an infinite or NaN cost (`INFINITY_FOR_LOGGING`,
/// `NAN_FOR_LOGGING`).
const INFINITY_FOR_LOGGING: f64 = 3e21;

/// Log-spaced target triggers per decade of `f − f_opt`, and the smallest target.
const TARGETS_PER_DECADE: f64 = 20.0;
const LOG_PRECISION: f64 = 1e-8;
/// The linear targets' spacing (COCO's `lin_target_precision`).
const LIN_PRECISION: f64 = 1e5;
/// Evaluation triggers per decade, and the base evaluations (times the dimension).
const EVALUATIONS_PER_DECADE: f64 = 20.0;
const BASE_EVALUATIONS: [u64; 3] = [1, 2, 5];
/// Points are written only below this dimension.
const MAX_DIM_WITH_X: usize = 7;

const INDEX_FILE: &str = "tmdopt-coco.json";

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

/// One run's COCO data: what the `.info` line says of it and its `.dat`/`.tdat` lines
/// (without the headers). Stored in `tmdopt-coco.json` and in a bench's records.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CocoRunData {
    /// COCO's suite name: `bbob`, or `tmdopt` for other problems with a known optimum.
    pub suite: String,
    /// COCO's `funcId` (BBOB's function number; a tmdopt problem's IOH id).
    pub function: u32,
    /// Dimension.
    pub dim: usize,
    /// Instance.
    pub instance: u64,
    /// The optimum `f_opt`.
    pub fopt: f64,
    /// Evaluations of the run.
    pub evaluations: u64,
    /// Best `f − f_opt`.
    pub best_gap: f64,
    /// `.dat` lines.
    pub dat: String,
    /// `.tdat` lines.
    pub tdat: String,
}

/// COCO's logger for one run: an [`EvaluationLog`] that keeps the lines COCO would
/// write. [`CocoRun::finish`] adds the final lines.
#[derive(Debug, Clone)]
pub struct CocoRun {
    data: CocoRunData,
    best: f64,
    best_x: Vec<f64>,
    last_dat: u64,
    last_tdat: u64,
    log_exponent: i32,
    lin_value: f64,
    value1: u64,
    exponent1: u64,
    value2: u64,
    exponent2: u32,
    base_index: usize,
}

impl CocoRun {
    /// A logger for a run on function `function` (dimension `dim`, `instance`) whose
    /// optimum is `fopt`.
    pub fn new(suite: &str, function: u32, dim: usize, instance: u64, fopt: f64) -> Self {
        Self {
            data: CocoRunData {
                suite: suite.into(),
                function,
                dim,
                instance,
                fopt,
                evaluations: 0,
                best_gap: f64::INFINITY,
                dat: String::new(),
                tdat: String::new(),
            },
            best: f64::MAX,
            best_x: Vec::new(),
            last_dat: 0,
            last_tdat: 0,
            log_exponent: i32::MAX,
            lin_value: f64::MAX,
            value1: 1,
            exponent1: 0,
            value2: dim as u64 * BASE_EVALUATIONS[0],
            exponent2: 0,
            base_index: 0,
        }
    }

    fn line(&self, out: &mut String, x: &[f64], current: f64) {
        let d = &self.data;
        let _ = write!(
            out,
            "{} 0 {} {} {}",
            d.evaluations,
            c_exp(self.best - d.fopt, 9, true),
            c_exp(current, 9, true),
            c_exp(self.best, 9, true)
        );
        if d.dim < MAX_DIM_WITH_X {
            for v in x {
                let _ = write!(out, " {}", c_exp(*v, 4, true));
            }
        }
        out.push('\n');
    }

    /// COCO's log-spaced target trigger (`coco_observer_log_targets_trigger`).
    fn log_trigger(&mut self, gap: f64) -> bool {
        let adjusted = if gap >= 0.0 {
            let v = if gap == 0.0 {
                LOG_PRECISION / 10.0
            } else {
                gap.max(LOG_PRECISION)
            };
            (v.log10() * TARGETS_PER_DECADE).ceil() as i32
        } else {
            // Below the optimum (only when f_opt is not a true lower bound): exponents
            // that keep decreasing as the gap grows more negative, as COCO counts them.
            let v = (-gap).max(LOG_PRECISION);
            let e = (v.log10() * TARGETS_PER_DECADE).floor() as i32;
            let floor = ((LOG_PRECISION / 10.0).log10() * TARGETS_PER_DECADE).ceil() as i32;
            2 * floor - e - 1
        };
        if adjusted < self.log_exponent {
            self.log_exponent = adjusted;
            return true;
        }
        false
    }

    /// COCO's linear target trigger (`coco_observer_lin_targets_trigger`).
    fn lin_trigger(&mut self, gap: f64) -> bool {
        let up = (gap / LIN_PRECISION).ceil() * LIN_PRECISION;
        let nearest = (gap / LIN_PRECISION + 0.5).floor() * LIN_PRECISION;
        let target = if (nearest - up).abs() < LIN_PRECISION || (gap - nearest).abs() >= 1e-12 {
            up
        } else {
            nearest
        };
        if target < self.lin_value {
            self.lin_value = target;
            return true;
        }
        false
    }

    /// COCO's evaluation triggers (`coco_observer_evaluations_trigger`): both are
    /// advanced.
    fn evaluation_trigger(&mut self, n: u64) -> bool {
        let step = |e: u64| 10f64.powf(e as f64 / EVALUATIONS_PER_DECADE).floor() as u64;
        let first = n >= self.value1;
        if first {
            while step(self.exponent1) <= self.value1 {
                self.exponent1 += 1;
            }
            self.value1 = step(self.exponent1);
        }
        let second = n >= self.value2;
        if second {
            if self.base_index + 1 < BASE_EVALUATIONS.len() {
                self.base_index += 1;
            } else {
                self.base_index = 0;
                self.exponent2 += 1;
            }
            self.value2 = (10f64.powi(self.exponent2 as i32)
                * self.data.dim as f64
                * BASE_EVALUATIONS[self.base_index] as f64) as u64;
        }
        first || second
    }

    /// The run's data, with the final lines COCO writes when the problem is freed;
    /// `None` when nothing was evaluated (COCO writes nothing then).
    pub fn finish(mut self) -> Option<CocoRunData> {
        let n = self.data.evaluations;
        if n == 0 {
            return None;
        }
        let x = std::mem::take(&mut self.best_x);
        if n != self.last_dat {
            let mut s = std::mem::take(&mut self.data.dat);
            self.line(&mut s, &x, self.best);
            self.data.dat = s;
        }
        if n != self.last_tdat {
            let mut s = std::mem::take(&mut self.data.tdat);
            self.line(&mut s, &x, self.best);
            self.data.tdat = s;
        }
        self.data.best_gap = self.best - self.data.fopt;
        Some(self.data)
    }
}

impl EvaluationLog for CocoRun {
    fn evaluated(&mut self, evaluation: u64, x: &[f64], cost: f64) {
        self.data.evaluations = evaluation;
        let y = if cost.is_infinite() {
            INFINITY_FOR_LOGGING
        } else {
            cost
        };
        let value = y.max(self.data.fopt);
        if evaluation == 1 || value < self.best {
            self.best = value;
            self.best_x.clear();
            self.best_x.extend_from_slice(x);
            let gap = self.best - self.data.fopt;
            // COCO evaluates the target triggers only after the first evaluation.
            let hit = evaluation == 1 || {
                let log = self.log_trigger(gap);
                let lin = self.lin_trigger(gap);
                log || lin
            };
            if hit {
                let mut s = std::mem::take(&mut self.data.dat);
                self.line(&mut s, x, y);
                self.data.dat = s;
                self.last_dat = evaluation;
            }
        }
        if self.evaluation_trigger(evaluation) {
            let mut s = std::mem::take(&mut self.data.tdat);
            self.line(&mut s, x, y);
            self.data.tdat = s;
            self.last_tdat = evaluation;
        }
    }
}

/// An algorithm's COCO folder: its name, info line and runs, in the order they were
/// added (`tmdopt-coco.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CocoExperiment {
    /// tmdopt's version that wrote the folder.
    pub tmdopt_version: String,
    /// COCO's `algId` (no spaces: cocopp's legends).
    pub algorithm: String,
    /// The `.info` files' comment line.
    pub info: String,
    /// The runs.
    pub runs: Vec<CocoRunData>,
}

fn header(fopt: f64) -> String {
    format!(
        "% f evaluations | g evaluations | best noise-free fitness - Fopt ({}) + sum g_i+ | measured fitness | best measured fitness or single-digit g-values | x1 | x2...\n",
        c_exp(fopt, 12, false)
    )
}

impl CocoExperiment {
    /// An empty experiment.
    pub fn new(algorithm: &str, info: &str) -> Self {
        Self {
            tmdopt_version: crate::VERSION.into(),
            algorithm: algorithm
                .chars()
                .map(|c| if c == ' ' { '_' } else { c })
                .collect(),
            info: info.into(),
            runs: Vec::new(),
        }
    }

    /// The folder's files (relative path → content), as one COCO observer session that
    /// saw the runs in order writes them.
    pub fn files(&self) -> BTreeMap<String, String> {
        let mut files: BTreeMap<String, String> = BTreeMap::new();
        let mut last: Option<(u32, usize)> = None;
        let mut rel = String::new();
        for run in &self.runs {
            let f = run.function;
            let info_name = format!("bbobexp_f{f}.info");
            let new_line = last != Some((f, run.dim));
            if new_line {
                let stem = format!("data_f{f}/bbobexp_f{f}_DIM{}", run.dim);
                rel = stem.clone();
                let mut k = 0;
                while files.contains_key(&format!("{rel}.dat")) {
                    k += 1;
                    rel = format!("{stem}-{k:04}");
                }
                last = Some((f, run.dim));
                let exists = files.contains_key(&info_name);
                let info = files.entry(info_name.clone()).or_default();
                if exists {
                    info.push('\n');
                }
                let _ = write!(
                    info,
                    "suite = '{}', funcId = {f}, DIM = {}, Precision = {}, algId = '{}', coco_version = '{COCO_VERSION}', logger = 'bbob', data_format = 'bbob-new2', settings = ''\n% {}\n{rel}.dat",
                    run.suite,
                    run.dim,
                    c_exp(1e-8, 3, false),
                    self.algorithm,
                    self.info
                );
            }
            let info = files.entry(info_name).or_default();
            let _ = write!(
                info,
                ", {}:{}|{}",
                run.instance,
                run.evaluations,
                c_exp(run.best_gap, 1, false)
            );
            let h = header(run.fopt);
            for (ext, body) in [
                ("dat", run.dat.as_str()),
                ("tdat", run.tdat.as_str()),
                ("rdat", ""),
                ("mdat", ""),
            ] {
                let s = files.entry(format!("{rel}.{ext}")).or_default();
                s.push_str(&h);
                s.push_str(body);
            }
        }
        files
    }

    /// Writes the folder `dir` (created if needed): every file atomically, the index last.
    pub fn write(&self, dir: &Path) -> std::io::Result<()> {
        for (rel, text) in self.files() {
            let path = dir.join(&rel);
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent)
                    .map_err(|e| path_error("cannot create", parent, &e))?;
            }
            write_atomic(&path, text.as_bytes())?;
        }
        let index = serde_json::to_string(self).map_err(std::io::Error::other)?;
        write_atomic(&dir.join(INDEX_FILE), index.as_bytes())
    }

    /// Appends `runs` to the experiment of the folder `dir` (a new one when the folder
    /// holds none) and rewrites it. A folder of another algorithm is refused: COCO keeps
    /// one folder per algorithm.
    pub fn append(dir: &Path, fresh: CocoExperiment) -> anyhow::Result<()> {
        let path = dir.join(INDEX_FILE);
        let mut exp = match std::fs::read_to_string(&path) {
            Ok(text) => {
                let old: CocoExperiment = serde_json::from_str(&text).map_err(|e| {
                    anyhow::anyhow!("{}: not a tmdopt COCO index: {e}", path.display())
                })?;
                if old.algorithm != fresh.algorithm || old.info != fresh.info {
                    return Err(crate::error::InputError::new(format!(
                        "--coco: {} holds the runs of {} ({}); COCO keeps one folder per algorithm: use another folder",
                        dir.display(),
                        old.algorithm,
                        old.info
                    ))
                    .into());
                }
                old
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => CocoExperiment {
                runs: Vec::new(),
                ..fresh.clone()
            },
            Err(e) => return Err(path_error("cannot read", &path, &e).into()),
        };
        exp.runs.extend(fresh.runs);
        exp.write(dir)?;
        Ok(())
    }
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

#[cfg(test)]
mod tests;
