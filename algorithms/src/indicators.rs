//! Quality indicators of an approximation of a Pareto front (every objective minimised):
//! the hypervolume, exact for two and three objectives, and IGD / IGD+ against a known
//! front.
//!
//! - **Hypervolume** of a set A with reference point r: the Lebesgue measure of the
//!   region dominated by A and bounded by r, `λ(∪_{a ∈ A} [a, r])`. Points that do not
//!   strictly dominate r add nothing. Two objectives: one sweep over the points sorted by
//!   the first objective (O(n log n)). Three: slices between consecutive values of the
//!   third objective, each the two-objective hypervolume of the points below it
//!   kept up to date by a sweep (O(n log n), exact).
//! - **IGD** (Coello & Reyes Sierra 2004): the mean over the reference front Z of the
//!   Euclidean distance to the nearest point of A. **IGD+** (Ishibuchi et al. 2015):
//!   the same with the distance `d⁺(z, a) = ‖max(a − z, 0)‖`, which only counts where
//!   a is worse than z (weakly Pareto compliant).
//!
//! ## References
//! - E. Zitzler, L. Thiele (1998). Multiobjective optimization using evolutionary
//!   algorithms — a comparative case study. *PPSN V*, 292–301 (the hypervolume).
//! - C. A. Coello Coello, M. Reyes Sierra (2004). A study of the parallelization of a
//!   coevolutionary multi-objective evolutionary algorithm. *MICAI 2004*, 688–697 (IGD).
//! - N. Beume, C. M. Fonseca, M. López-Ibáñez, L. Paquete, J. Vahrenhold (2009). On the
//!   complexity of computing the hypervolume indicator. *IEEE TEC* 13(5), 1075–1082 (the
//!   three-objective sweep).
//! - H. Ishibuchi, H. Masuda, Y. Tanigaki, Y. Nojima (2015). Modified distance
//!   calculation in generational distance and inverted generational distance. *EMO
//!   2015*, 110–125 (IGD+).

use crate::core::error::AlgoError;

/// Checks that every point has `m` finite objectives; errors name `field`.
fn check(points: &[Vec<f64>], m: usize, field: &str) -> Result<(), AlgoError> {
    for (i, p) in points.iter().enumerate() {
        if p.len() != m {
            return Err(AlgoError::param(
                format!("{field}[{i}]"),
                format!("has {} objectives, expected {m}", p.len()),
            ));
        }
        if let Some(v) = p.iter().find(|v| !v.is_finite()) {
            return Err(AlgoError::param(
                format!("{field}[{i}]"),
                format!("objectives must be finite, got {v}"),
            ));
        }
    }
    Ok(())
}

/// The hypervolume of `front` (objective vectors, minimised) with the reference point
/// `reference`, exact for 2 and 3 objectives. Points that do not strictly dominate the
/// reference add nothing (an empty front has hypervolume 0).
///
/// ```
/// use tmdopt_algorithms::indicators::hypervolume;
/// let front = vec![vec![1.0, 3.0], vec![2.0, 2.0], vec![3.0, 1.0]];
/// assert_eq!(hypervolume(&front, &[4.0, 4.0]).unwrap(), 6.0);
/// ```
pub fn hypervolume(front: &[Vec<f64>], reference: &[f64]) -> Result<f64, AlgoError> {
    let m = reference.len();
    if !(2..=3).contains(&m) {
        return Err(AlgoError::param(
            "reference",
            format!("the exact hypervolume is implemented for 2 or 3 objectives, got {m}"),
        ));
    }
    if let Some(v) = reference.iter().find(|v| !v.is_finite()) {
        return Err(AlgoError::param(
            "reference",
            format!("must be finite, got {v}"),
        ));
    }
    check(front, m, "front")?;
    let inside: Vec<&[f64]> = front
        .iter()
        .map(|p| p.as_slice())
        .filter(|p| p.iter().zip(reference).all(|(a, r)| a < r))
        .collect();
    Ok(match m {
        2 => hv2(inside, reference[0], reference[1]),
        _ => hv3(inside, reference),
    })
}

/// Two objectives: strips of the staircase, sweeping by the first objective.
fn hv2(mut pts: Vec<&[f64]>, r0: f64, r1: f64) -> f64 {
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let (mut hv, mut low) = (0.0, r1);
    for p in pts {
        if p[1] < low {
            hv += (r0 - p[0]) * (low - p[1]);
            low = p[1];
        }
    }
    hv
}

/// Three objectives: slabs between consecutive third objectives, each the area of the
/// points at or below it times its height. The area is kept up to date as points are
/// added in order of the third objective (a two-dimensional staircase in a B-tree, the
/// sweep of Beume et al. 2009), so the whole is O(n log n).
fn hv3(mut pts: Vec<&[f64]>, r: &[f64]) -> f64 {
    pts.sort_by(|a, b| a[2].total_cmp(&b[2]));
    let mut stairs = Staircase::new(r[0], r[1]);
    let mut hv = 0.0;
    for (i, p) in pts.iter().enumerate() {
        stairs.insert(p[0], p[1]);
        let top = pts.get(i + 1).map_or(r[2], |q| q[2]);
        if top > p[2] {
            hv += stairs.area * (top - p[2]);
        }
    }
    hv
}

/// An `f64` ordered by `total_cmp`, as a B-tree key.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Key(f64);

impl Eq for Key {}

impl PartialOrd for Key {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Key {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// The non-dominated points of a two-objective set (x ascending, y descending) and the
/// area they dominate up to `(r0, r1)`. Point i contributes `(r0 - x_i)(y_{i-1} - y_i)`
/// with `y_{-1} = r1`, so an insertion changes only the terms of the new point, of the
/// points it dominates and of the first point after them.
struct Staircase {
    points: std::collections::BTreeMap<Key, f64>,
    area: f64,
    r0: f64,
    r1: f64,
}

impl Staircase {
    fn new(r0: f64, r1: f64) -> Self {
        Self {
            points: std::collections::BTreeMap::new(),
            area: 0.0,
            r0,
            r1,
        }
    }

    fn insert(&mut self, x: f64, y: f64) {
        // Dominated (or equalled) by a point to its left or at the same x: nothing to add.
        let before = self.points.range(..Key(x)).next_back().map(|(_, &v)| v);
        let same = self.points.get(&Key(x)).copied();
        if before.is_some_and(|v| v <= y) || same.is_some_and(|v| v <= y) {
            return;
        }
        let y_prev = before.unwrap_or(self.r1);
        let mut dominated = Vec::new();
        let mut next = None;
        for (&k, &v) in self.points.range(Key(x)..) {
            if v < y {
                next = Some((k, v));
                break;
            }
            dominated.push((k, v));
        }
        let mut prev = y_prev;
        for &(k, v) in &dominated {
            self.area -= (self.r0 - k.0) * (prev - v);
            prev = v;
            self.points.remove(&k);
        }
        if let Some((k, v)) = next {
            self.area += (self.r0 - k.0) * ((y - v) - (prev - v));
        }
        self.area += (self.r0 - x) * (y_prev - y);
        self.points.insert(Key(x), y);
    }
}

/// Checks a hypervolume reference point for a problem of `m` objectives: one finite value
/// per objective and, where the true front is known, strictly worse than the front's
/// nadir in every objective (otherwise parts of the true front would add nothing, and
/// the hypervolume would reward missing them). Errors name `reference_point`.
///
/// ```
/// use tmdopt_algorithms::indicators::check_reference;
/// let front = vec![vec![0.0, 1.0], vec![1.0, 0.0]];
/// assert!(check_reference(&[1.1, 1.1], 2, Some(&front)).is_ok());
/// let e = check_reference(&[1.1, 0.5], 2, Some(&front)).unwrap_err();
/// assert_eq!(
///     e.to_string(),
///     "reference_point: [1.1, 0.5] is not dominated by the known front (its nadir is [1.0, 1.0])"
/// );
/// ```
pub fn check_reference(
    reference: &[f64],
    m: usize,
    known_front: Option<&[Vec<f64>]>,
) -> Result<(), AlgoError> {
    if reference.len() != m {
        return Err(AlgoError::param(
            "reference_point",
            format!(
                "has {} values, the problem has {m} objectives",
                reference.len()
            ),
        ));
    }
    if let Some(v) = reference.iter().find(|v| !v.is_finite()) {
        return Err(AlgoError::param(
            "reference_point",
            format!("must be finite, got {v}"),
        ));
    }
    if let Some(front) = known_front.filter(|f| !f.is_empty()) {
        let nadir: Vec<f64> = (0..m)
            .map(|j| front.iter().map(|p| p[j]).fold(f64::NEG_INFINITY, f64::max))
            .collect();
        if reference.iter().zip(&nadir).any(|(r, n)| r <= n) {
            return Err(AlgoError::param(
                "reference_point",
                format!(
                    "{reference:?} is not dominated by the known front (its nadir is {nadir:?})"
                ),
            ));
        }
    }
    Ok(())
}

/// A reference point from a front itself, for a run without one: its nadir plus
/// `margin` times its range in every objective (plus `margin` where the range is 0).
/// Hypervolumes with such a point compare fronts of one run only; a bench takes the
/// union of every run's front.
///
/// ```
/// use tmdopt_algorithms::indicators::reference_from_front;
/// let r = reference_from_front(&[vec![0.0, 2.0], vec![1.0, 0.0]], 0.1);
/// assert_eq!(r, vec![1.1, 2.2]);
/// ```
pub fn reference_from_front(front: &[Vec<f64>], margin: f64) -> Vec<f64> {
    let m = front.first().map_or(0, Vec::len);
    (0..m)
        .map(|j| {
            let lo = front.iter().map(|p| p[j]).fold(f64::INFINITY, f64::min);
            let hi = front.iter().map(|p| p[j]).fold(f64::NEG_INFINITY, f64::max);
            let range = hi - lo;
            hi + margin * if range > 0.0 { range } else { 1.0 }
        })
        .collect()
}

/// IGD of `approximation` against the reference front `reference_front`: the mean
/// distance from each reference point to its nearest approximation point.
pub fn igd(approximation: &[Vec<f64>], reference_front: &[Vec<f64>]) -> Result<f64, AlgoError> {
    mean_nearest(approximation, reference_front, |z, a| {
        z.iter()
            .zip(a)
            .map(|(z, a)| (a - z).powi(2))
            .sum::<f64>()
            .sqrt()
    })
}

/// IGD+ of `approximation` against `reference_front`: as [`igd`] with the distance
/// `‖max(a − z, 0)‖`.
pub fn igd_plus(
    approximation: &[Vec<f64>],
    reference_front: &[Vec<f64>],
) -> Result<f64, AlgoError> {
    mean_nearest(approximation, reference_front, |z, a| {
        z.iter()
            .zip(a)
            .map(|(z, a)| (a - z).max(0.0).powi(2))
            .sum::<f64>()
            .sqrt()
    })
}

fn mean_nearest(
    approximation: &[Vec<f64>],
    reference_front: &[Vec<f64>],
    dist: impl Fn(&[f64], &[f64]) -> f64,
) -> Result<f64, AlgoError> {
    let Some(first) = reference_front.first() else {
        return Err(AlgoError::param("reference_front", "is empty"));
    };
    if approximation.is_empty() {
        return Err(AlgoError::param("approximation", "is empty"));
    }
    let m = first.len();
    check(reference_front, m, "reference_front")?;
    check(approximation, m, "approximation")?;
    let total: f64 = reference_front
        .iter()
        .map(|z| {
            approximation
                .iter()
                .map(|a| dist(z, a))
                .fold(f64::INFINITY, f64::min)
        })
        .sum();
    Ok(total / reference_front.len() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Small fronts by hand. 2-D: the staircase (1,3), (2,2), (3,1) under (4,4) is
    /// 3·1 + 2·1 + 1·1 = 6; a dominated point, a duplicate and a point outside the
    /// reference change nothing. 3-D: (0,0,1) and (1,1,0) under (2,2,2) are boxes of 4 and
    /// 2 overlapping in a unit cube: 5; (0,1,1), (1,0,1), (1,1,0) are three boxes of 2
    /// whose pairwise and triple intersections are the cube [1,2]³: 6 − 3 + 1 = 4.
    #[test]
    fn hypervolume_of_small_fronts_by_hand() {
        let f = |v: &[[f64; 2]]| v.iter().map(|p| p.to_vec()).collect::<Vec<_>>();
        let base = f(&[[1.0, 3.0], [2.0, 2.0], [3.0, 1.0]]);
        assert_eq!(hypervolume(&base, &[4.0, 4.0]).unwrap(), 6.0);
        let noisy = f(&[
            [1.0, 3.0],
            [2.0, 2.0],
            [3.0, 1.0],
            [2.5, 2.5],
            [2.0, 2.0],
            [5.0, 0.0],
        ]);
        assert_eq!(hypervolume(&noisy, &[4.0, 4.0]).unwrap(), 6.0);
        assert_eq!(hypervolume(&[], &[4.0, 4.0]).unwrap(), 0.0);
        // A point on the reference's boundary does not strictly dominate it.
        assert_eq!(hypervolume(&f(&[[4.0, 1.0]]), &[4.0, 4.0]).unwrap(), 0.0);

        let g = |v: &[[f64; 3]]| v.iter().map(|p| p.to_vec()).collect::<Vec<_>>();
        let r = [2.0, 2.0, 2.0];
        assert_eq!(hypervolume(&g(&[[1.0, 1.0, 1.0]]), &r).unwrap(), 1.0);
        assert_eq!(
            hypervolume(&g(&[[0.0, 0.0, 1.0], [1.0, 1.0, 0.0]]), &r).unwrap(),
            5.0
        );
        let three = g(&[[0.0, 1.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 0.0]]);
        assert_eq!(hypervolume(&three, &r).unwrap(), 4.0);
        // The 3-D code on points with equal third objectives is the 2-D one times the slab.
        let flat = g(&[[1.0, 3.0, 0.0], [2.0, 2.0, 0.0], [3.0, 1.0, 0.0]]);
        assert_eq!(hypervolume(&flat, &[4.0, 4.0, 2.0]).unwrap(), 12.0);
    }

    /// Random fronts of up to 8 points in 2 and 3 objectives against inclusion–exclusion
    /// over every subset of boxes, `Σ_S (−1)^{|S|+1} λ(∩_{a∈S} [a, r])` with
    /// `∩ [a, r] = [max a, r]`: a different algorithm, exact; 1e-12 is rounding. Once with
    /// continuous coordinates, once on a grid of quarters, where points share
    /// coordinates and duplicate each other (the ties of the 3-D sweep's staircase:
    /// mutation testing found them untested).
    #[test]
    fn hypervolume_matches_inclusion_exclusion() {
        for grid in [false, true] {
            inclusion_exclusion(grid);
        }
    }

    fn inclusion_exclusion(grid: bool) {
        let mut state = 12345u64;
        let mut uniform = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            if grid {
                (u * 4.0).floor() / 4.0
            } else {
                u
            }
        };
        for m in [2, 3] {
            let extra = if grid { 3 } else { 0 }; // more tied fronts of 6-8 points
            for n in (1..=8).chain((6..=8).take(extra)) {
                let front: Vec<Vec<f64>> = (0..n)
                    .map(|_| (0..m).map(|_| uniform()).collect())
                    .collect();
                let r = vec![1.0; m];
                let mut ie = 0.0;
                for mask in 1u32..(1 << n) {
                    let corner: Vec<f64> = (0..m)
                        .map(|k| {
                            (0..n)
                                .filter(|i| mask & (1 << i) != 0)
                                .map(|i| front[i][k])
                                .fold(f64::NEG_INFINITY, f64::max)
                        })
                        .collect();
                    let vol: f64 = corner.iter().map(|c| 1.0 - c).product();
                    ie += if mask.count_ones() % 2 == 1 {
                        vol
                    } else {
                        -vol
                    };
                }
                let hv = hypervolume(&front, &r).unwrap();
                assert!(
                    (hv - ie).abs() < 1e-12,
                    "m = {m}, n = {n}, grid {grid}: {hv} vs {ie}"
                );
            }
        }
    }

    /// The true ZDT1 front f₂ = 1 − √f₁ under (1.1, 1.1) has hypervolume
    /// ∫₀¹ (0.1 + √f₁) df₁ + 0.1·1.1 = 0.1 + 2/3 + 0.11 = 0.87667 (the figure pymoo and
    /// jMetal quote as 0.8767); 10 001 evenly spaced points are within 1e-4 below it (the
    /// staircase misses about half a strip per point: ~5e-5).
    #[test]
    fn hypervolume_of_the_zdt1_front() {
        let n = 10_001;
        let front: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                let f1 = i as f64 / (n - 1) as f64;
                vec![f1, 1.0 - f1.sqrt()]
            })
            .collect();
        let hv = hypervolume(&front, &[1.1, 1.1]).unwrap();
        let exact = 0.1 + 2.0 / 3.0 + 0.11;
        assert!(hv < exact && exact - hv < 1e-4, "{hv} vs {exact}");
    }

    /// IGD and IGD+ by hand: the reference front itself scores 0; a copy shifted by
    /// (0.1, 0.1) scores 0.1·√2 under both; a point better than the front in one
    /// objective and worse in none costs nothing under IGD+ but does under IGD.
    #[test]
    fn igd_and_igd_plus_by_hand() {
        let z = vec![vec![0.0, 1.0], vec![1.0, 0.0]];
        assert_eq!(igd(&z, &z).unwrap(), 0.0);
        let shifted: Vec<Vec<f64>> = z.iter().map(|p| vec![p[0] + 0.1, p[1] + 0.1]).collect();
        assert_relative_eq!(
            igd(&shifted, &z).unwrap(),
            0.1 * 2f64.sqrt(),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            igd_plus(&shifted, &z).unwrap(),
            0.1 * 2f64.sqrt(),
            max_relative = 1e-12
        );
        let better = vec![vec![-0.5, 1.0], vec![1.0, -0.5]];
        assert_eq!(igd_plus(&better, &z).unwrap(), 0.0);
        assert_relative_eq!(igd(&better, &z).unwrap(), 0.5, max_relative = 1e-12);
    }

    #[test]
    fn bad_input_names_the_field() {
        let e = hypervolume(&[vec![1.0]], &[2.0, 2.0])
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("front[0]: has 1 objectives, expected 2"),
            "{e}"
        );
        let e = hypervolume(&[], &[1.0, 2.0, 3.0, 4.0])
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("reference: the exact hypervolume"), "{e}");
        let e = hypervolume(&[vec![f64::NAN, 1.0]], &[2.0, 2.0])
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("front[0]: objectives must be finite"), "{e}");
        assert!(igd(&[], &[vec![1.0, 1.0]]).is_err());
        assert!(igd(&[vec![1.0, 1.0]], &[]).is_err());
    }
}
