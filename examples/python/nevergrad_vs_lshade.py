"""Nevergrad's NGOpt against tmdopt's L-SHADE on the bridge TMD, at the same budget.

``bridge-tmd`` with its default parameters: the paper bridge (docs/MODEL.md) with one TMD
at midspan, its stiffness k (N/m) and damping c (N s/m) as the design variables, and the
dynamic midspan deflection d_max (mm) as the cost. Both optimisers get 300 evaluations;
Nevergrad's candidates are evaluated ``num_workers`` at a time in one parallel call of
``Problem.evaluate`` (``tmdopt.nevergrad.minimize``).

    python examples/python/nevergrad_vs_lshade.py
"""

import builtins
import time

import nevergrad as ng
import numpy as np

import tmdopt
import tmdopt.nevergrad

BUDGET = 300
SEEDS = (1, 2, 3)


def numpy2_shim():
    """Nevergrad 1.0.12's MetaModel (which NGOpt picks here: 2 variables, 300
    evaluations) calls ``float()`` on a one-element array, which recent NumPy 2 releases
    refuse (``TypeError: only 0-dimensional arrays can be converted to Python
    scalars``). Where this NumPy refuses it, give that one module a ``float`` that takes
    the element, as NumPy 1 did; nothing else changes."""
    try:
        float(np.ones(1))
    except TypeError:
        from nevergrad.optimization import metamodel

        def _float(v=0.0):
            if isinstance(v, np.ndarray) and v.size == 1:
                v = v.reshape(())
            return builtins.float(v)

        metamodel.float = _float


def main():
    numpy2_shim()
    p = tmdopt.Problem("bridge-tmd")
    print(p, "variables:", ", ".join(f"{n} ({u})" for n, u in zip(p.variable_names, p.variable_units)))
    print(f"budget {BUDGET} evaluations, seeds {SEEDS}\n")
    print(f"{'optimiser':>24} {'seed':>4} {'best d_max (mm)':>16} {'k (N/m)':>11} {'c (N s/m)':>11} {'wall (s)':>9}")

    rows = []
    for seed in SEEDS:
        # Nevergrad: NGOpt picks its algorithm from the budget, dimension and workers.
        np.random.seed(seed)  # the inner optimisers of NGOpt draw their seeds from it
        par = tmdopt.nevergrad.parametrization(p)
        par.random_state = np.random.RandomState(seed)
        opt = ng.optimizers.NGOpt(par, budget=BUDGET, num_workers=8)
        start = time.perf_counter()
        x = tmdopt.nevergrad.minimize(p, opt)
        wall = time.perf_counter() - start
        cost = float(p.evaluate(x))  # the recommendation's cost (not counted in the budget)
        rows.append(("nevergrad NGOpt", seed, cost, x, wall))

        # tmdopt: L-SHADE from the catalogue, bit for bit `tmdopt run` with this seed.
        start = time.perf_counter()
        r = tmdopt.minimize(p, optimizer="lshade", budget=BUDGET, seed=seed)
        wall = time.perf_counter() - start
        rows.append(("tmdopt lshade", seed, r.cost, r.x, wall))

    for name, seed, cost, x, wall in rows:
        print(f"{name:>24} {seed:>4} {cost:16.5f} {x[0]:11.4g} {x[1]:11.4g} {wall:9.3f}")

    print()
    for name in ("nevergrad NGOpt", "tmdopt lshade"):
        c = [r[2] for r in rows if r[0] == name]
        w = [r[4] for r in rows if r[0] == name]
        print(f"{name:>16}: best {min(c):.5f} mm, median {np.median(c):.5f} mm, mean wall {np.mean(w):.3f} s")

    # Where the time goes: the 300 evaluations themselves take milliseconds.
    lo, hi = p.bounds
    X = lo + (hi - lo) * np.random.default_rng(0).random((BUDGET, p.dim))
    start = time.perf_counter()
    p.evaluate(X)
    print(f"\n{BUDGET} evaluations in one call of Problem.evaluate: {time.perf_counter() - start:.3f} s "
          "(the rest of NGOpt's wall time is its own work: model fits, candidate generation)")

    # The best design in engineering terms (tuning ratio, damping ratio, DAF...).
    best = min(rows, key=lambda r: r[2])
    d = p.details(best[3])
    print(f"\nbest ({best[0]}, seed {best[1]}): d_max {d['dynamic_max_mm']:.4f} mm, DAF {d['daf']:.3f}, "
          f"f ratio {d['tmd_frequency_ratio'][0]:.3f}, zeta {d['tmd_damping_ratio'][0]:.3f}, "
          f"TMD stroke {d['max_stroke_mm']:.3f} mm")


if __name__ == "__main__":
    main()
