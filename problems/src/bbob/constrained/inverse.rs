//! The inverse of `bbob-constrained`'s per-coordinate disguise `T`, by COCO's numerical
//! root finder, for the initial feasible solution.
//!
//! COCO (`brentq.c`, `transform_vars_oscillate.c`, `transform_vars_asymmetric.c`,
//! `transform_vars_composed.c`) inverts `y = T(x)` by bracketing the root from `x = y`
//! by halving or doubling (`brentinv`) and then Brent's method with `xtol = 10⁻¹⁴`,
//! `rtol = 10⁻¹⁰`, 200 iterations (`brentq`, a port of SciPy's). The result is only as
//! exact as those tolerances, so this module follows COCO's steps one by one.

/// Brent's root finder for `f(x) = y` on the bracket `[xa, xb]` (COCO's `brentq`, itself
/// SciPy's); NaN when `f − y` has the same sign at both ends.
fn brentq(f: &dyn Fn(f64) -> f64, y: f64, xa: f64, xb: f64) -> f64 {
    const XTOL: f64 = 1e-14;
    const RTOL: f64 = 1e-10;
    let (mut xpre, mut xcur) = (xa, xb);
    let (mut xblk, mut fblk, mut spre, mut scur) = (0.0, 0.0, 0.0, 0.0);
    let mut fpre = f(xpre) - y;
    let mut fcur = f(xcur) - y;
    if fpre * fcur > 0.0 {
        return f64::NAN;
    }
    if fpre == 0.0 {
        return xpre;
    }
    if fcur == 0.0 {
        return xcur;
    }
    for _ in 0..200 {
        if fpre != 0.0 && fcur != 0.0 && ((fpre < 0.0) != (fcur < 0.0)) {
            xblk = xpre;
            fblk = fpre;
            spre = xcur - xpre;
            scur = spre;
        }
        if fblk.abs() < fcur.abs() {
            xpre = xcur;
            xcur = xblk;
            xblk = xpre;
            fpre = fcur;
            fcur = fblk;
            fblk = fpre;
        }
        let delta = (XTOL + RTOL * xcur.abs()) / 2.0;
        let sbis = (xblk - xcur) / 2.0;
        if fcur == 0.0 || sbis.abs() < delta {
            return xcur;
        }
        if spre.abs() > delta && fcur.abs() < fpre.abs() {
            let stry = if xpre == xblk {
                -fcur * (xcur - xpre) / (fcur - fpre)
            } else {
                let dpre = (fpre - fcur) / (xpre - xcur);
                let dblk = (fblk - fcur) / (xblk - xcur);
                -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            };
            if 2.0 * stry.abs() < spre.abs().min(3.0 * sbis.abs() - delta) {
                spre = scur;
                scur = stry;
            } else {
                spre = sbis;
                scur = sbis;
            }
        } else {
            spre = sbis;
            scur = sbis;
        }
        xpre = xcur;
        fpre = fcur;
        if scur.abs() > delta {
            xcur += scur;
        } else {
            xcur += if sbis > 0.0 { delta } else { -delta };
        }
        fcur = f(xcur) - y;
    }
    xcur
}

/// `x` with `f(x) = y` for an increasing `f` with `f(0) = 0` (COCO's `brentinv`).
pub(super) fn brentinv(f: &dyn Fn(f64) -> f64, y: f64) -> f64 {
    let mut fval = f(y);
    let (mut xmin, mut xmax) = (y, y);
    if y > 0.0 {
        if fval > y {
            while fval > y {
                xmin /= 2.0;
                fval = f(xmin);
            }
        } else {
            while fval < y {
                xmax *= 2.0;
                fval = f(xmax);
            }
        }
    } else if fval > y {
        while fval > y {
            xmin *= 2.0;
            fval = f(xmin);
        }
    } else {
        while fval < y {
            xmax /= 2.0;
            fval = f(xmax);
        }
    }
    brentq(f, y, xmin, xmax)
}

/// COCO's initial solution `x₀ = x_opt + T⁻¹(2⁻ʲ p)` (`transform_inv_initial_*`): `j ≥ 0`
/// is the first for which every coordinate, inverted left to right, lies strictly
/// inside `(−5, 5)`; `inverse(i, y)` inverts coordinate `i`. As in COCO, a NaN
/// inverse stops the search with the coordinates found so far (the rest 0).
pub(super) fn initial_solution(
    p: &[f64],
    xopt: &[f64],
    inverse: &dyn Fn(usize, f64) -> f64,
) -> Vec<f64> {
    let d = p.len();
    let mut sol = vec![0.0; d];
    let mut j = 0;
    loop {
        let half = 0.5f64.powi(j);
        let mut stop = true;
        for i in 0..d {
            let di = inverse(i, p[i] * half);
            let xi = di + xopt[i];
            if !(-5.0 < xi && xi < 5.0) {
                j += 1;
                stop = di.is_nan();
                break;
            }
            sol[i] = di;
        }
        if stop {
            break;
        }
    }
    sol.iter().zip(xopt).map(|(s, o)| s + o).collect()
}
