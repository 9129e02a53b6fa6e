//! COCO's performance measures from a set of runs: the average runtime aRT and runtime
//! ECDFs.
//!
//! A run is its evaluations and its trace of the best `f − f_opt` at each improvement
//! (for problems without a known optimum, the relative excess `(f − f_best)/|f_best|`
//! over the best value any optimiser found). For a target `t`, a run reaches it at the
//! first evaluation whose best is `≤ t`; aRT (Hansen et al., "COCO: performance
//! assessment", 2016, and cocopp's `DataSet.detERT`) is the sum over all runs of the
//! evaluations until the target was reached or the run ended, divided by the number of
//! runs that reached it; infinite when none did. The ECDF at a budget `b` is the fraction
//! of (run, target) pairs reached within `b` evaluations. No simulated restarts
//! (cocopp's bootstrap) are drawn: each run counts once, so a curve ends at the
//! longest run's budget instead of being extended by restarts of the unsuccessful runs.

/// COCO's standard aRT targets `f − f_opt`: 10², 10¹, …, 10⁻⁸.
pub fn standard_targets() -> Vec<f64> {
    (0..=10).map(|i| 10f64.powi(2 - i)).collect()
}

/// COCO's 51 log-spaced ECDF targets from 10² down to 10⁻⁸ (five per decade).
pub fn ecdf_targets() -> Vec<f64> {
    log_spaced(1e2, 1e-8, 51)
}

/// `n` targets log-spaced from `hi` down to `lo` (both included).
pub fn log_spaced(hi: f64, lo: f64, n: usize) -> Vec<f64> {
    if n < 2 {
        return vec![hi];
    }
    let (a, b) = (hi.log10(), lo.log10());
    (0..n)
        .map(|i| 10f64.powf(a + (b - a) * i as f64 / (n - 1) as f64))
        .collect()
}

/// One run for the measures: `(evaluations, best)` at each improvement, in order, and
/// the run's evaluations.
#[derive(Debug, Clone, PartialEq)]
pub struct Runtime {
    /// The trace of the best value (a gap or relative excess).
    pub trace: Vec<(u64, f64)>,
    /// Evaluations of the whole run.
    pub evaluations: u64,
}

impl Runtime {
    /// Evaluations when the run first reached `target`, `None` if it never did.
    pub fn hit(&self, target: f64) -> Option<u64> {
        self.trace
            .iter()
            .find(|(_, v)| *v <= target)
            .map(|(e, _)| *e)
    }
}

/// aRT of `runs` for `target`, and the runs that reached it.
pub fn art(runs: &[Runtime], target: f64) -> (f64, usize) {
    let mut spent = 0u64;
    let mut successes = 0;
    for r in runs {
        match r.hit(target) {
            Some(e) => {
                spent += e;
                successes += 1;
            }
            None => spent += r.evaluations,
        }
    }
    if successes == 0 {
        (f64::INFINITY, 0)
    } else {
        (spent as f64 / successes as f64, successes)
    }
}

/// The ECDF of `runs` × `targets` as a step curve: `(evaluations, fraction reached)` at
/// every evaluation count where the fraction rises, starting from `(1, fraction at 1)`
/// and ending at the longest run's budget.
pub fn ecdf(runs: &[Runtime], targets: &[f64]) -> Vec<(f64, f64)> {
    let total = runs.len() * targets.len();
    if total == 0 {
        return Vec::new();
    }
    let mut hits: Vec<u64> = runs
        .iter()
        .flat_map(|r| targets.iter().filter_map(move |t| r.hit(*t)))
        .collect();
    hits.sort_unstable();
    let end = runs.iter().map(|r| r.evaluations).max().unwrap_or(1).max(1);
    let mut out = vec![(1.0, 0.0)];
    let mut reached = 0usize;
    for (i, e) in hits.iter().enumerate() {
        reached += 1;
        if hits.get(i + 1) != Some(e) {
            out.push((*e as f64, reached as f64 / total as f64));
        }
    }
    if out.len() > 1 && out[1].0 <= 1.0 {
        out.remove(0);
    }
    let last = out.last().map_or(0.0, |p| p.1);
    out.push((end as f64, last));
    out
}

/// COCO's five BBOB function groups, with their functions.
pub const BBOB_GROUPS: [(&str, std::ops::RangeInclusive<u32>); 5] = [
    ("separable", 1..=5),
    ("moderate", 6..=9),
    ("ill-conditioned", 10..=14),
    ("multimodal", 15..=19),
    ("weakly structured", 20..=24),
];

/// The group of BBOB function `f`.
pub fn bbob_group(f: u32) -> Option<&'static str> {
    BBOB_GROUPS
        .iter()
        .find(|(_, r)| r.contains(&f))
        .map(|(name, _)| *name)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn run(trace: &[(u64, f64)], evaluations: u64) -> Runtime {
        Runtime {
            trace: trace.to_vec(),
            evaluations,
        }
    }

    /// aRT by hand: two runs reach 1 at 10 and 30 evaluations, one ends at 100 without:
    /// (10 + 30 + 100) / 2 = 70.
    #[test]
    fn art_counts_unsuccessful_runs_in_full() {
        let runs = [
            run(&[(1, 50.0), (10, 0.5)], 40),
            run(&[(1, 80.0), (30, 1.0)], 60),
            run(&[(1, 90.0), (20, 5.0)], 100),
        ];
        assert_eq!(art(&runs, 1.0), (70.0, 2));
        assert_eq!(art(&runs, 1e-3), (f64::INFINITY, 0));
        // Reached at the first evaluation by all three: aRT 1.
        assert_eq!(art(&runs, 100.0), (1.0, 3));
    }

    #[test]
    fn ecdf_rises_to_the_share_of_pairs_reached() {
        let runs = [run(&[(1, 50.0), (10, 0.5)], 40), run(&[(1, 80.0)], 60)];
        // Targets 100 and 1: run 1 reaches both (at 1 and 10), run 2 the first at 1.
        let c = ecdf(&runs, &[100.0, 1.0]);
        assert_eq!(c, vec![(1.0, 0.5), (10.0, 0.75), (60.0, 0.75)]);
    }

    #[test]
    fn targets_are_cocos() {
        let t = ecdf_targets();
        assert_eq!(t.len(), 51);
        assert_relative_eq!(t[0], 100.0, max_relative = 1e-15);
        assert_relative_eq!(t[5], 10.0, max_relative = 1e-14);
        assert_relative_eq!(t[50], 1e-8, max_relative = 1e-14);
        assert_eq!(standard_targets().len(), 11);
        assert_eq!(bbob_group(8), Some("moderate"));
        assert_eq!(bbob_group(24), Some("weakly structured"));
    }
}
