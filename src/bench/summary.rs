//! Per (problem, optimiser) statistics of a bench, from its records only.

use serde::Serialize;
use tmdopt_algorithms::stats::{mann_whitney, mean_std, quantile};

use super::config::BenchPlan;
use super::runner::RunRecord;

/// Summary of one (problem, optimiser).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SummaryRow {
    /// Problem label.
    pub problem: String,
    /// Optimiser label.
    pub optimizer: String,
    /// Runs.
    pub runs: usize,
    /// Best final cost.
    pub best: f64,
    /// Median final cost.
    pub median: f64,
    /// Mean final cost.
    pub mean: f64,
    /// Standard deviation of the final cost.
    pub std: f64,
    /// Worst final cost.
    pub worst: f64,
    /// Share of runs within the tolerance of the target (when there is one); a run of a
    /// constrained problem succeeds only with a feasible point (its best cost is the best
    /// feasible one).
    pub success_rate: Option<f64>,
    /// Median evaluations to reach the target, over the successful runs.
    pub median_evals_to_target: Option<f64>,
    /// Median wall time per run (s).
    pub median_wall_s: f64,
    /// Median wall time per evaluation (µs).
    pub time_per_eval_us: f64,
    /// Wilcoxon rank-sum p-value against the reference optimiser.
    pub p_vs_reference: Option<f64>,
    /// `better`, `worse`, `no significant difference` (at 0.05), or `reference`.
    pub vs_reference: String,
    /// What `best` … `worst` are: `cost` (the final best cost, lower is better) or, for a
    /// multi-objective problem, `hypervolume` (of the final front, higher is better).
    pub indicator: &'static str,
    /// Share of runs that ended with a feasible point (a constrained problem only, empty
    /// otherwise; the finals of the others are `+inf`, ranked after every feasible one).
    /// The last column, so that earlier columns keep their places.
    pub feasible_rate: Option<f64>,
}

/// The runs of one (problem label, optimiser label), in record order.
pub(crate) fn runs_of<'r>(
    records: &'r [RunRecord],
    problem: &str,
    label: &str,
) -> Vec<&'r RunRecord> {
    records
        .iter()
        .filter(|r| r.problem == problem && r.label == label)
        .collect()
}

/// Final costs of one (problem, optimiser label), `+inf` for runs that evaluated nothing.
pub(crate) fn finals(records: &[RunRecord], problem: &str, label: &str) -> Vec<f64> {
    runs_of(records, problem, label)
        .into_iter()
        .map(RunRecord::final_cost)
        .collect()
}

/// The relative distance to a best-known value within which a run is solved: 0.1 %.
pub const BEST_KNOWN_TOLERANCE: f64 = 1e-3;

/// Per (problem, optimiser) statistics, in config order.
pub fn summarise(plan: &BenchPlan, records: &[RunRecord]) -> Vec<SummaryRow> {
    let mut rows = Vec::new();
    for (p, problem) in &plan.problems {
        // Per-run instances compare gaps f − f_opt: the target is a gap of 0. A
        // best-known value (tmdopt-rw) is reached within 0.1 % of it (rw's module doc).
        let target = if p.instances.is_empty() {
            p.target.or(problem.known_optimum()).or(problem
                .best_known()
                .map(|b| b + BEST_KNOWN_TOLERANCE * b.abs()))
        } else {
            Some(0.0)
        }
        .map(|t| t + plan.raw.success_tolerance);
        // Every final within the tolerance of the optimum is a solved run, and the rank test
        // ties solved runs instead of ranking residues below the tolerance (1e-15 above 0
        // on per-run instances, COCO's convention). Without a known optimum the best final
        // of any optimiser on the problem stands in for it: runs that agree with it to the
        // tolerance are tied at it, not ranked on rounding (1e-12 mm on a building). A
        // user's `target` only defines success, not ties.
        let optimum = if p.instances.is_empty() {
            problem.known_optimum()
        } else {
            Some(0.0)
        };
        let floor = optimum.unwrap_or_else(|| {
            plan.optimizers
                .iter()
                .flat_map(|o| finals(records, &p.label, &o.label))
                .fold(f64::INFINITY, f64::min)
        }) + plan.raw.success_tolerance;
        let solved = |f: &[f64]| -> Vec<f64> { f.iter().map(|v| v.max(floor)).collect() };
        let reference = solved(&finals(records, &p.label, &plan.reference));
        for o in &plan.optimizers {
            let runs = runs_of(records, &p.label, &o.label);
            if runs.is_empty() {
                continue;
            }
            let f = finals(records, &p.label, &o.label);
            let (mean, std) = mean_std(&f);
            let hits: Vec<f64> = target
                .map(|t| {
                    runs.iter()
                        .filter_map(|r| {
                            r.cost_trace()
                                .iter()
                                .find(|tp| tp.best_cost - r.offset() <= t)
                                .map(|tp| tp.evaluations as f64)
                        })
                        .collect()
                })
                .unwrap_or_default();
            let walls: Vec<f64> = runs.iter().map(|r| r.result.wall_s).collect();
            let per_eval: Vec<f64> = runs
                .iter()
                .map(|r| r.result.wall_s / r.result.evaluations.max(1) as f64 * 1e6)
                .collect();
            let (p_value, verdict) = if o.label == plan.reference {
                (None, "reference".to_string())
            } else {
                match mann_whitney(&solved(&f), &reference) {
                    Some(m) if m.p < 0.05 => {
                        let half = f.len() as f64 * reference.len() as f64 / 2.0;
                        (
                            Some(m.p),
                            if m.u < half { "better" } else { "worse" }.to_string(),
                        )
                    }
                    Some(m) => (Some(m.p), "no significant difference".to_string()),
                    None => (None, "no significant difference".to_string()),
                }
            };
            // A multi-objective problem's "costs" are minus hypervolumes: shown as
            // hypervolumes, the best being the largest.
            let multi = runs.iter().any(|r| r.is_multi());
            let s = if multi { -1.0 } else { 1.0 };
            rows.push(SummaryRow {
                problem: p.label.clone(),
                optimizer: o.label.clone(),
                runs: runs.len(),
                best: s * quantile(&f, 0.0),
                median: s * quantile(&f, 0.5),
                mean: s * mean,
                std,
                worst: s * quantile(&f, 1.0),
                success_rate: target.map(|_| hits.len() as f64 / runs.len() as f64),
                feasible_rate: runs.iter().any(|r| r.result.feasible.is_some()).then(|| {
                    runs.iter().filter(|r| r.result.is_feasible()).count() as f64
                        / runs.len() as f64
                }),
                median_evals_to_target: (!hits.is_empty()).then(|| quantile(&hits, 0.5)),
                median_wall_s: quantile(&walls, 0.5),
                time_per_eval_us: quantile(&per_eval, 0.5),
                p_vs_reference: p_value,
                vs_reference: verdict,
                indicator: if multi { "hypervolume" } else { "cost" },
            });
        }
    }
    rows
}
