//! Multi-objective evaluations: objective vectors, constraints, dominance and the
//! non-dominated archive the [`crate::Evaluator`] keeps.
//!
//! A multi-objective problem is a [`crate::Problem`] whose
//! [`crate::MultiObjective::objectives`] is more than one: it implements
//! [`crate::MultiObjective::evaluate_multi`], which returns every objective (all minimised) and
//! the values `g_i(x)` of its inequality constraints, feasible when `g_i(x) <= 0`.
//!
//! Comparisons follow Deb's constraint domination (Deb 2000; Deb et al. 2002, §V): a
//! feasible point beats an infeasible one, of two infeasible points the one with the
//! smaller total violation `Σ max(0, g_i)` wins, and two feasible points compare by Pareto
//! dominance.
//!
//! ```
//! use tmdopt_algorithms::core::multi::{dominates, Archive, MultiValue};
//! assert!(dominates(&[1.0, 2.0], &[1.0, 3.0]));
//! assert!(!dominates(&[1.0, 2.0], &[1.0, 2.0]));
//! let mut archive = Archive::default();
//! archive.insert(&[0.0], &MultiValue::new(vec![1.0, 2.0]));
//! archive.insert(&[1.0], &MultiValue::new(vec![2.0, 1.0]));
//! archive.insert(&[2.0], &MultiValue::new(vec![2.0, 2.0])); // dominated: not kept
//! assert_eq!(archive.len(), 2);
//! ```

use std::cmp::Ordering;

use serde::{Deserialize, Serialize};

/// What a multi-objective evaluation returns: every objective (minimised) and every
/// constraint value (feasible when `<= 0`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MultiValue {
    /// Objective values, in the order of [`crate::MultiObjective::objective_names`].
    pub objectives: Vec<f64>,
    /// Constraint values `g_i(x)`; the point is feasible when all are `<= 0`.
    pub constraints: Vec<f64>,
}

impl MultiValue {
    /// An unconstrained evaluation.
    pub fn new(objectives: Vec<f64>) -> Self {
        Self {
            objectives,
            constraints: Vec::new(),
        }
    }

    /// Total constraint violation `Σ max(0, g_i)` (0 when feasible; a NaN constraint counts
    /// as infinitely violated).
    pub fn violation(&self) -> f64 {
        total_violation(&self.constraints)
    }

    /// The value with NaN objectives mapped to `+inf` (the framework's rule for costs).
    pub(crate) fn sanitised(mut self) -> Self {
        for f in &mut self.objectives {
            if f.is_nan() {
                *f = f64::INFINITY;
            }
        }
        self
    }
}

/// Total violation `Σ max(0, g_i)` of constraint values (0 when feasible; a NaN counts as
/// infinitely violated).
pub fn total_violation(g: &[f64]) -> f64 {
    // A fold from +0: an empty `sum` of f64 is -0, which would print as "-0".
    g.iter().fold(0.0, |acc, &g| {
        acc + if g.is_nan() {
            f64::INFINITY
        } else {
            g.max(0.0)
        }
    })
}

/// Whether `a` Pareto-dominates `b`: no worse in every objective and better in one.
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    let mut better = false;
    for (x, y) in a.iter().zip(b) {
        if x > y {
            return false;
        }
        if x < y {
            better = true;
        }
    }
    better
}

/// Deb's constraint domination between two evaluated points given as
/// (objectives, violation): `Less` when `a` dominates `b`, `Greater` when `b` dominates
/// `a`, `Equal` when neither does.
pub fn constrained_compare(a: (&[f64], f64), b: (&[f64], f64)) -> Ordering {
    match (a.1 > 0.0, b.1 > 0.0) {
        (false, true) => Ordering::Less,
        (true, false) => Ordering::Greater,
        (true, true) => a.1.partial_cmp(&b.1).unwrap_or(Ordering::Equal),
        (false, false) => {
            if dominates(a.0, b.0) {
                Ordering::Less
            } else if dominates(b.0, a.0) {
                Ordering::Greater
            } else {
                Ordering::Equal
            }
        }
    }
}

/// One point of a front: the design, its objectives and its constraint violation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrontPoint {
    /// The design.
    pub x: Vec<f64>,
    /// Its objectives.
    pub objectives: Vec<f64>,
    /// Its total constraint violation (0: feasible).
    #[serde(default)]
    pub violation: f64,
}

/// The non-dominated set of every point evaluated so far, by constraint domination.
///
/// While no feasible point has been seen it holds the least-violating points; the first
/// feasible point replaces them. Points with an objective equal to an archived point's
/// in every objective are not added (the first one found stays). Order: insertion order,
/// so the archive is the same on any thread count.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Archive {
    points: Vec<FrontPoint>,
}

impl Archive {
    /// Offers a point; returns whether it entered the archive.
    pub fn insert(&mut self, x: &[f64], value: &MultiValue) -> bool {
        let v = value.violation();
        let f = &value.objectives;
        if f.iter().any(|o| o.is_infinite()) && v == 0.0 {
            // An objective that could not be computed (NaN or inf) is no trade-off.
            return false;
        }
        for p in &self.points {
            match constrained_compare((&p.objectives, p.violation), (f, v)) {
                Ordering::Less => return false,
                Ordering::Equal if p.violation == v && p.objectives == *f => return false,
                _ => {}
            }
        }
        self.points.retain(|p| {
            constrained_compare((f, v), (&p.objectives, p.violation)) != Ordering::Less
        });
        self.points.push(FrontPoint {
            x: x.to_vec(),
            objectives: f.clone(),
            violation: v,
        });
        true
    }

    /// The archived points.
    pub fn points(&self) -> &[FrontPoint] {
        &self.points
    }

    /// Number of archived points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether nothing is archived.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Whether the archive holds feasible points (then every point is feasible).
    pub fn feasible(&self) -> bool {
        self.points.first().is_some_and(|p| p.violation == 0.0)
    }

    /// The archive from saved points (a checkpoint).
    pub fn from_points(points: Vec<FrontPoint>) -> Self {
        Self { points }
    }
}

/// Deb's fast non-dominated sort (Deb et al. 2002, §III-A) by constraint domination:
/// the rank of every point (0 for the first front) and the fronts as index lists, each in
/// index order. `points[i]` is (objectives, violation). O(M N²).
pub fn non_dominated_sort(points: &[(&[f64], f64)]) -> (Vec<usize>, Vec<Vec<usize>>) {
    let n = points.len();
    let mut dominated_by: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut count = vec![0usize; n];
    for i in 0..n {
        for j in i + 1..n {
            match constrained_compare(points[i], points[j]) {
                Ordering::Less => {
                    dominated_by[i].push(j);
                    count[j] += 1;
                }
                Ordering::Greater => {
                    dominated_by[j].push(i);
                    count[i] += 1;
                }
                Ordering::Equal => {}
            }
        }
    }
    let mut rank = vec![0usize; n];
    let mut fronts = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&i| count[i] == 0).collect();
    while !current.is_empty() {
        let mut next = Vec::new();
        for &i in &current {
            for &j in &dominated_by[i] {
                count[j] -= 1;
                if count[j] == 0 {
                    rank[j] = fronts.len() + 1;
                    next.push(j);
                }
            }
        }
        next.sort_unstable();
        fronts.push(current);
        current = next;
    }
    (rank, fronts)
}

/// Crowding distance of the points of one front (Deb et al. 2002, §III-B): per
/// objective, the extreme points get `+inf` and every other point the normalised gap
/// between its two neighbours, summed over the objectives. Ties in an objective are
/// ordered by index, so the result does not depend on the sort algorithm.
pub fn crowding_distance(front: &[&[f64]]) -> Vec<f64> {
    let n = front.len();
    let mut d = vec![0.0; n];
    if n <= 2 {
        return vec![f64::INFINITY; n];
    }
    let m = front[0].len();
    let mut order: Vec<usize> = (0..n).collect();
    // `j` is the objective, an index into every point (clippy takes it for one into
    // `front`).
    #[allow(clippy::needless_range_loop)]
    for j in 0..m {
        order.sort_by(|&a, &b| front[a][j].total_cmp(&front[b][j]).then(a.cmp(&b)));
        let (lo, hi) = (front[order[0]][j], front[order[n - 1]][j]);
        d[order[0]] = f64::INFINITY;
        d[order[n - 1]] = f64::INFINITY;
        let range = hi - lo;
        if !(range > 0.0 && range.is_finite()) {
            continue;
        }
        for w in order.windows(3) {
            d[w[1]] += (front[w[2]][j] - front[w[0]][j]) / range;
        }
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mv(f: &[f64], g: &[f64]) -> MultiValue {
        MultiValue {
            objectives: f.to_vec(),
            constraints: g.to_vec(),
        }
    }

    #[test]
    fn dominance_is_strict_in_one_objective() {
        assert!(dominates(&[0.0, 0.0], &[0.0, 1.0]));
        assert!(!dominates(&[0.0, 1.0], &[1.0, 0.0]));
        assert!(!dominates(&[1.0, 0.0], &[0.0, 1.0]));
        assert!(!dominates(&[0.0, 0.0], &[0.0, 0.0]));
    }

    /// Feasible beats infeasible whatever the objectives; less violation beats more.
    #[test]
    fn constraint_domination_follows_deb() {
        use Ordering::*;
        assert_eq!(constrained_compare((&[9.0], 0.0), (&[0.0], 0.1)), Less);
        assert_eq!(constrained_compare((&[0.0], 0.2), (&[9.0], 0.1)), Greater);
        assert_eq!(
            constrained_compare((&[0.0, 1.0], 0.0), (&[1.0, 0.0], 0.0)),
            Equal
        );
        assert_eq!(
            constrained_compare((&[0.0, 0.0], 0.0), (&[1.0, 0.0], 0.0)),
            Less
        );
        assert_eq!(mv(&[0.0], &[-1.0, 0.5, 0.25]).violation(), 0.75);
        assert_eq!(mv(&[0.0], &[f64::NAN]).violation(), f64::INFINITY);
    }

    /// The archive keeps exactly the non-dominated points, in insertion order; infeasible
    /// points only until the first feasible one arrives.
    #[test]
    fn archive_keeps_the_non_dominated_set() {
        let mut a = Archive::default();
        assert!(a.insert(&[0.0], &mv(&[5.0, 5.0], &[1.0])));
        assert!(a.insert(&[1.0], &mv(&[6.0, 6.0], &[0.5])));
        assert_eq!(a.len(), 1, "the less violating point replaces the other");
        assert!(!a.feasible());
        assert!(a.insert(&[2.0], &mv(&[3.0, 1.0], &[0.0])));
        assert!(a.insert(&[3.0], &mv(&[1.0, 3.0], &[])));
        assert!(!a.insert(&[4.0], &mv(&[3.0, 3.0], &[])));
        assert!(
            !a.insert(&[5.0], &mv(&[1.0, 3.0], &[])),
            "duplicates are not added"
        );
        assert!(a.insert(&[6.0], &mv(&[2.0, 2.0], &[])));
        assert!(a.insert(&[7.0], &mv(&[0.5, 2.5], &[])));
        let xs: Vec<f64> = a.points().iter().map(|p| p.x[0]).collect();
        assert_eq!(xs, vec![2.0, 6.0, 7.0]);
        assert!(a.feasible());
        assert!(!a.insert(&[8.0], &mv(&[f64::INFINITY, 0.0], &[])));
    }

    /// Fronts of a small set worked out by hand, with an infeasible point ranked last
    /// and a duplicate sharing its twin's rank.
    #[test]
    fn fronts_by_hand() {
        let f: Vec<Vec<f64>> = vec![
            vec![1.0, 4.0], // 0: front 0
            vec![2.0, 2.0], // 1: front 0
            vec![4.0, 1.0], // 2: front 0
            vec![3.0, 3.0], // 3: dominated by 1 -> front 1
            vec![2.0, 2.0], // 4: twin of 1 -> front 0
            vec![5.0, 5.0], // 5: dominated by 3 -> front 2
            vec![0.0, 0.0], // 6: infeasible, best objectives -> last
        ];
        let v = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.3];
        let pts: Vec<(&[f64], f64)> = f.iter().zip(v).map(|(a, b)| (a.as_slice(), b)).collect();
        let (rank, fronts) = non_dominated_sort(&pts);
        assert_eq!(rank, vec![0, 0, 0, 1, 0, 2, 3]);
        assert_eq!(fronts, vec![vec![0, 1, 2, 4], vec![3], vec![5], vec![6]]);
    }

    /// Crowding of four points on a line: extremes infinite, interior the normalised gap
    /// of their neighbours summed over both objectives.
    #[test]
    fn crowding_by_hand() {
        let f: Vec<Vec<f64>> = vec![
            vec![0.0, 3.0],
            vec![1.0, 2.0],
            vec![3.0, 1.0],
            vec![4.0, 0.0],
        ];
        let refs: Vec<&[f64]> = f.iter().map(Vec::as_slice).collect();
        let d = crowding_distance(&refs);
        assert_eq!(d[0], f64::INFINITY);
        assert_eq!(d[3], f64::INFINITY);
        // point 1: (3 - 0)/4 + (3 - 1)/3; point 2: (4 - 1)/4 + (2 - 0)/3
        assert!((d[1] - (0.75 + 2.0 / 3.0)).abs() < 1e-15);
        assert!((d[2] - (0.75 + 2.0 / 3.0)).abs() < 1e-15);
    }
}
