//! Statistics shared by the framework, the problems and the reports: order statistics,
//! mean and standard deviation, and the Wilcoxon rank-sum (Mann–Whitney U) test.

/// Linear-interpolation quantile (q in [0, 1]) of unsorted data; NaN for no data.
pub fn quantile(data: &[f64], q: f64) -> f64 {
    if data.is_empty() {
        return f64::NAN;
    }
    let mut s = data.to_vec();
    s.sort_by(f64::total_cmp);
    let pos = q.clamp(0.0, 1.0) * (s.len() - 1) as f64;
    let (i, f) = (pos.floor() as usize, pos.fract());
    if i + 1 < s.len() {
        s[i] + f * (s[i + 1] - s[i])
    } else {
        s[i]
    }
}

/// Mean and sample standard deviation.
pub fn mean_std(data: &[f64]) -> (f64, f64) {
    let n = data.len() as f64;
    let mean = data.iter().sum::<f64>() / n;
    let var = if data.len() > 1 {
        data.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    (mean, var.sqrt())
}

/// Result of a two-sided Mann–Whitney U test of `a` against `b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MannWhitney {
    /// U statistic of `a`: its rank sum minus n_a(n_a+1)/2.
    pub u: f64,
    /// Two-sided p-value (normal approximation, tie correction, continuity correction).
    pub p: f64,
}

/// Two-sided Wilcoxon rank-sum / Mann–Whitney U test, as scipy's
/// `mannwhitneyu(a, b, alternative="two-sided", method="asymptotic", use_continuity=True)`:
/// mid-ranks for ties, variance `n_a n_b/12·((n+1) − Σ(t³−t)/(n(n−1)))`,
/// `z = (max(U_a, U_b) − n_a n_b/2 − 1/2)/σ`, `p = 2·(1 − Φ(z))`.
///
/// Infinite values rank like any other (above every finite value). `None` when a sample is
/// empty or every value is tied.
pub fn mann_whitney(a: &[f64], b: &[f64]) -> Option<MannWhitney> {
    let (na, nb) = (a.len(), b.len());
    if na == 0 || nb == 0 {
        return None;
    }
    let mut all: Vec<(f64, bool)> = a
        .iter()
        .map(|&x| (x, true))
        .chain(b.iter().map(|&x| (x, false)))
        .collect();
    all.sort_by(|x, y| x.0.total_cmp(&y.0));
    let n = all.len();
    let mut rank_sum_a = 0.0;
    let mut tie_term = 0.0;
    let mut i = 0;
    while i < n {
        let mut j = i;
        while j + 1 < n && all[j + 1].0 == all[i].0 {
            j += 1;
        }
        let t = (j - i + 1) as f64;
        let mid = (i + j) as f64 / 2.0 + 1.0;
        rank_sum_a += all[i..=j].iter().filter(|x| x.1).count() as f64 * mid;
        tie_term += t * t * t - t;
        i = j + 1;
    }
    let (naf, nbf, nf) = (na as f64, nb as f64, n as f64);
    let u = rank_sum_a - naf * (naf + 1.0) / 2.0;
    let var = naf * nbf / 12.0 * ((nf + 1.0) - tie_term / (nf * (nf - 1.0)));
    if var.is_nan() || var <= 0.0 {
        return None;
    }
    let big = u.max(naf * nbf - u);
    let z = (big - naf * nbf / 2.0 - 0.5) / var.sqrt();
    let p = (libm::erfc(z / std::f64::consts::SQRT_2)).min(1.0);
    Some(MannWhitney { u, p })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Against scipy 1.17.1 `mannwhitneyu(..., method="asymptotic", use_continuity=True)`;
    /// 1e-9 relative: both evaluate the same closed form, scipy's erfc and libm's agree to
    /// ~1e-15.
    #[test]
    #[allow(clippy::approx_constant)] // 3.14 is a data value of the sample, not π
    fn matches_scipy() {
        let a = [1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30];
        let b = [0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29];
        let r = mann_whitney(&a, &b).unwrap();
        assert_eq!(r.u, 58.0);
        assert_relative_eq!(r.p, 0.13291945818531892, max_relative = 1e-9);
        // Many ties.
        let x = [1., 2., 2., 3., 3., 3., 4., 5., 5., 6., 7., 7., 7., 8.];
        let y = [3., 3., 4., 5., 5., 6., 6., 7., 8., 8., 9., 9., 9., 10., 11.];
        let r = mann_whitney(&x, &y).unwrap();
        assert_eq!(r.u, 51.0);
        assert_relative_eq!(r.p, 0.018742368332958288, max_relative = 1e-9);
        // Symmetric in its p-value, complementary in U.
        let s = mann_whitney(&y, &x).unwrap();
        assert_relative_eq!(s.p, r.p, max_relative = 1e-15);
        assert_eq!(s.u, 14.0 * 15.0 - 51.0);
        assert!(mann_whitney(&[1.0, 1.0], &[1.0]).is_none());
        assert!(mann_whitney(&[], &[1.0]).is_none());
    }

    #[test]
    fn order_statistics() {
        let d = [3.0, 1.0, 2.0, 4.0];
        assert_eq!(quantile(&d, 0.5), 2.5);
        assert_eq!(quantile(&d, 0.0), 1.0);
        assert_eq!(quantile(&d, 1.0), 4.0);
        let (m, s) = mean_std(&d);
        assert_eq!(m, 2.5);
        assert_relative_eq!(s, (5.0f64 / 3.0).sqrt(), max_relative = 1e-15);
    }
}
