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

/// The standard normal distribution function `Φ(z)` (through libm's `erfc`, accurate to
/// about 1e-15 relative in both tails).
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / std::f64::consts::SQRT_2)
}

/// The standard normal quantile `Φ⁻¹(p)` for `0 < p < 1` (NaN outside): Acklam's rational
/// approximation (relative error 1.15e-9) refined by one Halley step on `Φ`, which brings
/// it to about 1e-15.
pub fn normal_quantile(p: f64) -> f64 {
    if !(p > 0.0 && p < 1.0) {
        return f64::NAN;
    }
    const A: [f64; 6] = [
        -3.969683028665376e1,
        2.209460984245205e2,
        -2.759285104469687e2,
        1.383_577_518_672_69e2,
        -3.066479806614716e1,
        2.506628277459239,
    ];
    const B: [f64; 5] = [
        -5.447609879822406e1,
        1.615858368580409e2,
        -1.556989798598866e2,
        6.680131188771972e1,
        -1.328068155288572e1,
    ];
    const C: [f64; 6] = [
        -7.784894002430293e-3,
        -3.223964580411365e-1,
        -2.400758277161838,
        -2.549732539343734,
        4.374664141464968,
        2.938163982698783,
    ];
    const D: [f64; 4] = [
        7.784695709041462e-3,
        3.224671290700398e-1,
        2.445134137142996,
        3.754408661907416,
    ];
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    let p_low = 0.02425;
    let x = if p < p_low {
        tail((-2.0 * p.ln()).sqrt())
    } else if p <= 1.0 - p_low {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    };
    // Halley's step on Φ(x) − p (Acklam's refinement), with the error taken from the
    // nearer tail so that it keeps its relative accuracy there.
    let e = if x < 0.0 {
        normal_cdf(x) - p
    } else {
        (1.0 - p) - normal_cdf(-x)
    };
    let u = e * (2.0 * std::f64::consts::PI).sqrt() * (x * x / 2.0).exp();
    let refined = x - u / (1.0 + x * u / 2.0);
    if refined.is_finite() {
        refined
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Against scipy 1.17.1 `norm.ppf` and `norm.cdf`; 1e-13 relative: both ends use
    /// erfc-accurate arithmetic, and Acklam's approximation alone (1e-9) would fail it.
    #[test]
    fn normal_quantile_matches_scipy() {
        for (p, z) in [
            (0.975, 1.959963984540054),
            (0.5, 0.0),
            (0.01, -2.3263478740408408),
            (1e-10, -6.361340902404056),
            (0.3, -0.5244005127080409),
            (0.999, 3.090232306167813),
        ] {
            assert_relative_eq!(normal_quantile(p), z, max_relative = 1e-13, epsilon = 1e-15);
            assert_relative_eq!(normal_cdf(z), p, max_relative = 1e-13);
        }
        assert!(normal_quantile(0.0).is_nan() && normal_quantile(1.0).is_nan());
    }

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
