//! The linear constraints of `bbob-constrained`: how COCO draws them
//! (`c_linear_cons_bbob_problem_allocate` in `c_linear.c`) and evaluates them.
//!
//! A constraint is `g(z) = Σ_i t_i`, `t_i = a_i (z_i − (s/‖a‖) a_i)`, where a term
//! `0 ≤ t_i ≤ 10⁻¹¹` is left out (COCO's guard that rounding cannot make the optimum
//! `z = 0` infeasible); so `g(z) ≈ a·z − s‖a‖`, with `s = 0` for an *active* constraint
//! (through the optimum) and `s > 0` for an *inactive* one. With `m` active constraints
//! COCO adds `⌊m/2⌋` inactive ones, interleaved at random. One active constraint (the
//! one numbered `(k − 1 + instance) mod m = 0`) has the normal `−p`, `p` the objective's
//! gradient at the optimum, so the optimum lies on the boundary; the others are normal
//! random vectors. Every normal is then flipped, if needed, so that `p` itself is feasible.
//! With `m > 1`, the gradient-based normal is finally "disguised": a random positive
//! combination of the other active normals is subtracted from it and its length
//! restored, which keeps `0` optimal (KKT) and `p` feasible.

use super::coco_random::CocoRandom;

/// One linear constraint.
#[derive(Debug, Clone)]
pub(super) struct Linear {
    /// The normal `a`.
    a: Vec<f64>,
    /// `s/‖a‖`, with `‖a‖` as it was before any disguise (COCO stores it once).
    factor: f64,
}

impl Linear {
    /// `g(z)`, in COCO's order of operations and with its `10⁻¹¹` term rule (written
    /// as COCO's `t > 1e-11 || t < 0`, which also leaves out a NaN term).
    #[allow(clippy::manual_range_contains)]
    pub(super) fn value(&self, z: &[f64]) -> f64 {
        let mut y = 0.0;
        for (ai, zi) in self.a.iter().zip(z) {
            let t = ai * (zi - self.factor * ai);
            if t > 1e-11 || t < 0.0 {
                y += t;
            }
        }
        y
    }
}

/// `√(Σ v_i²)` summed in order (`coco_vector_norm`).
fn norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |s, x| s + x * x).sqrt()
}

/// The number of active constraints of function `function` (1..=54) in `dim`
/// dimensions: 1, 2, 6, 6 + ⌊D/2⌋, 6 + D, 6 + 3D for `(f − 1) mod 6 = 0, …, 5`.
pub(super) fn active_count(function: u32, dim: usize) -> usize {
    match (function - 1) % 6 {
        0 => 1,
        1 => 2,
        2 => 6,
        3 => 6 + dim / 2,
        4 => 6 + dim,
        _ => 6 + 3 * dim,
    }
}

/// The constraints of `function` in `instance`, in COCO's order, for the feasible
/// direction `p` (the scaled objective gradient, which every constraint admits).
pub(super) fn draw(function: u32, instance: u64, p: &[f64]) -> Vec<Linear> {
    let d = p.len();
    let active = active_count(function, d);
    let mut inactive_left = active / 2;
    let total = active + inactive_left;
    let seed = u64::from(function) + 10_000 * instance;
    let mut rng = CocoRandom::new(seed as u32);
    let mut rng2 = CocoRandom::new(seed as u32);
    let factor1 = 100.0 * 10f64.powf(rng.uniform());
    let gradient_c1: Vec<f64> = p.iter().map(|v| -v).collect();
    // c_linear_single_cons_bbob_problem_allocate and c_guarantee_feasible_point.
    let single = |number: usize, gradient: Option<&[f64]>, shift: f64| {
        let mut r = CocoRandom::new((seed + 50_000 * number as u64) as u32);
        let factor2 = 100f64.powf(r.uniform());
        let a: Vec<f64> = match gradient {
            Some(g) => {
                let k = factor1 * factor2 / norm(g);
                g.iter().map(|v| v * k).collect()
            }
            None => (0..d)
                .map(|_| factor1 * r.normal() * factor2 / (d as f64).sqrt())
                .collect(),
        };
        let mut c = Linear {
            factor: shift / norm(&a),
            a,
        };
        if c.value(p) > 0.0 {
            c.a.iter_mut().for_each(|v| *v *= -1.0);
        }
        c
    };
    let mut combination = vec![0.0; d];
    let add = |comb: &mut [f64], c: &Linear, w: f64| {
        if w != 0.0 {
            for (s, a) in comb.iter_mut().zip(&c.a) {
                *s += w * a;
            }
        }
    };
    let mut first = None;
    let with_gradient = instance % active as u64 == 0;
    let c1 = single(1, with_gradient.then_some(&gradient_c1[..]), 0.0);
    if with_gradient {
        first = Some(0);
    } else {
        add(&mut combination, &c1, rng2.uniform());
    }
    let mut all = vec![c1];
    let mut act = 1;
    for _ in 2..=total {
        // COCO's condition, short-circuit included: no number is drawn once all active
        // constraints exist.
        let (gradient, shift) =
            if act < active && rng.uniform() + 1e-23 > inactive_left as f64 / total as f64 {
                act += 1;
                ((act - 1 + instance as usize) % active == 0, 0.0)
            } else {
                inactive_left -= 1;
                (false, 0.01 + 2.0 * rng.uniform())
            };
        // Inactive constraints take the seed of the active one last created.
        let c = single(act, gradient.then_some(&gradient_c1[..]), shift);
        if shift == 0.0 {
            if gradient {
                first = Some(all.len());
            } else {
                add(&mut combination, &c, rng2.uniform());
            }
        }
        all.push(c);
    }
    if active > 1 {
        if let Some(k) = first {
            let dim = d as f64;
            let c = &mut all[k];
            let nrm = c.a.iter().fold(0.0, |s, x| s + x * x).sqrt();
            // COCO keeps the norm stored at creation, which is this one.
            let fac = combination
                .iter()
                .zip(&c.a)
                .fold(0.0, |s, (l, g)| s + l * g);
            let mut fac = if fac <= 0.0 {
                dim
            } else {
                dim.min(nrm * nrm / fac)
            };
            fac *= (1.0 + rng2.uniform()) / (2.0 + 1.0 / dim);
            for (g, l) in c.a.iter_mut().zip(&combination) {
                *g -= fac * l;
            }
            let scale = nrm / norm(&c.a);
            c.a.iter_mut().for_each(|v| *v *= scale);
        }
    }
    all
}
