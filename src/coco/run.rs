//! One run's COCO logger: COCO's target and evaluation triggers, and the lines they write.

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};
use tmdopt_algorithms::EvaluationLog;

use super::{
    c_exp, BASE_EVALUATIONS, EVALUATIONS_PER_DECADE, INFINITY_FOR_LOGGING, LIN_PRECISION,
    LOG_PRECISION, MAX_DIM_WITH_X, TARGETS_PER_DECADE,
};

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

    /// One data line at the current evaluation.
    fn line(&self, x: &[f64], current: f64) -> String {
        let d = &self.data;
        let mut out = String::new();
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
        out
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
    pub(super) fn evaluation_trigger(&mut self, n: u64) -> bool {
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
        let last = self.line(&self.best_x, self.best);
        if n != self.last_dat {
            self.data.dat.push_str(&last);
        }
        if n != self.last_tdat {
            self.data.tdat.push_str(&last);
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
                let l = self.line(x, y);
                self.data.dat.push_str(&l);
                self.last_dat = evaluation;
            }
        }
        if self.evaluation_trigger(evaluation) {
            let l = self.line(x, y);
            self.data.tdat.push_str(&l);
            self.last_tdat = evaluation;
        }
    }
}
