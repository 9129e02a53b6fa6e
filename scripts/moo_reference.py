#!/usr/bin/env python3
"""Reference values of the ZDT and DTLZ test problems and of NSGA-II, computed by pymoo.

Writes ``problems/src/multi/reference.json`` (creating the directory), a JSON object with:

- ``pymoo_version``, ``numpy_version``, ``moocore_version``: the versions used (written with
  pymoo 0.6.2, numpy 2.4.6, moocore 0.3.2; pymoo's ``HV`` calls ``moocore.hypervolume``).
- ``points``: a list of ``{"problem", "dim", "n_obj", "kind", "x", "f"}`` with ``f`` pymoo's
  ``problem.evaluate(x)``. Problems ``zdt1``/``zdt2``/``zdt3`` (dim 30 and 5), ``zdt4``/``zdt6``
  (10 and 4), ``dtlz1`` (7 and 4, three objectives) and ``dtlz2`` (12 and 5, three
  objectives). Per (problem, dim): 8 points uniform in pymoo's bounds (``kind`` "uniform")
  and 2 on the Pareto-optimal set (``kind`` "pareto_set": ZDT ``x_1`` uniform in [0, 1],
  ``x_2..x_n = 0``; DTLZ ``x_1..x_{M-1}`` uniform in [0, 1], ``x_M..x_n = 0.5``). The
  draws come from ``numpy.random.default_rng(POINT_SEED)`` in the order listed above.
- ``bounds``: ``bounds[problem][str(dim)] = {"xl": [...], "xu": [...]}`` (pymoo's ``xl``/``xu``).
- ``front_hypervolume``: per problem, the hypervolume (pymoo ``HV``) of pymoo's
  ``pareto_front()`` sampled ever more densely (``convergence``, the last entry is ``hv``)
  under the reference point (1.1, 1.1) (ZDT) or (1.1, 1.1, 1.1) (DTLZ), and the exact value
  (``exact``): closed forms for ZDT1/ZDT2/ZDT4/DTLZ1/DTLZ2, the closed form with the
  numerically computed front start for ZDT6, and an adaptive quadrature over numerically
  computed front pieces for ZDT3 (``exact_method`` says which), and a Richardson
  extrapolation of the last two samplings (``extrapolated``), which agrees with ``exact``
  far better than the raw samples do.
- ``nsga2_settings``: pymoo's NSGA-II defaults, read from a default ``NSGA2`` object.
- ``nsga2``: per problem (zdt1/2/3 dim 30, zdt4/zdt6 dim 10, dtlz1 dim 7, dtlz2 dim 12)
  ``{"dim", "n_obj", "ref_point", "seeds", "hv", "n_front", "median", "min", "max"}``:
  hypervolumes of ``res.F`` (the final non-dominated set) of pymoo's default NSGA-II with
  ``pop_size=100``, termination ``("n_eval", 25000)`` and ``seed`` 1..15.

Numbers are written with ``repr`` (the shortest decimal that reads back as the same double;
``json`` does this for floats). Everything is seeded, so a rerun reproduces the file exactly
(given the same pymoo/numpy/moocore); wall-clock timings are printed, not written.

Also checks the Pareto-set points against the analytic fronts (ZDT1/4 ``f2 = 1 - sqrt(f1)``,
ZDT2/6 ``f2 = 1 - f1^2``, ZDT3 ``f2 = 1 - sqrt(f1) - f1 sin(10 pi f1)``, DTLZ1
``sum f = 0.5``, DTLZ2 ``sum f^2 = 1``) and fails if they disagree by more than 1e-12.

Runs single-threaded (sets the BLAS/OpenMP thread variables to 1 before importing numpy);
takes about 10 minutes, nearly all of it the 105 NSGA-II runs.

Usage: ``python3 scripts/moo_reference.py`` from the workspace root (needs ``pymoo``
(0.6.2), which brings numpy, scipy and moocore).
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
             "NUMEXPR_NUM_THREADS", "VECLIB_MAXIMUM_THREADS"):
    os.environ.setdefault(_var, "1")

import json
import math
import sys
import time

import numpy as np
from scipy import integrate, optimize

import moocore
import pymoo
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.indicators.hv import HV
from pymoo.optimize import minimize
from pymoo.problems.many.dtlz import DTLZ1, DTLZ2
from pymoo.problems.multi.zdt import ZDT1, ZDT2, ZDT3, ZDT4, ZDT6
from pymoo.util.ref_dirs import get_reference_directions

OUT_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "problems", "src", "multi")
OUT_FILE = os.path.join(OUT_DIR, "reference.json")

POINT_SEED = 20240917
N_UNIFORM = 8
N_PARETO = 2

# name -> (constructor(dim), number of objectives)
PROBLEMS = {
    "zdt1": (lambda n: ZDT1(n_var=n), 2),
    "zdt2": (lambda n: ZDT2(n_var=n), 2),
    "zdt3": (lambda n: ZDT3(n_var=n), 2),
    "zdt4": (lambda n: ZDT4(n_var=n), 2),
    "zdt6": (lambda n: ZDT6(n_var=n), 2),
    "dtlz1": (lambda n: DTLZ1(n_var=n, n_obj=3), 3),
    "dtlz2": (lambda n: DTLZ2(n_var=n, n_obj=3), 3),
}
# (main dimension used for NSGA-II, smaller extra dimension)
DIMS = {
    "zdt1": (30, 5),
    "zdt2": (30, 5),
    "zdt3": (30, 5),
    "zdt4": (10, 4),
    "zdt6": (10, 4),
    "dtlz1": (7, 4),
    "dtlz2": (12, 5),
}

NSGA2_POP = 100
NSGA2_EVALS = 25000
NSGA2_SEEDS = list(range(1, 16))

# densities of the sampled fronts: number of points (ZDT), Das-Dennis partitions (DTLZ)
ZDT_FRONT_POINTS = [100, 1000, 10000, 100000, 1000000]
DTLZ_PARTITIONS = [15, 50, 150, 500, 1000]


def ref_point(n_obj):
    return np.full(n_obj, 1.1)


def hv(F, n_obj):
    return float(HV(ref_point=ref_point(n_obj))(np.asarray(F, dtype=float)))


def floats(a):
    return [float(v) for v in np.asarray(a, dtype=float).ravel()]


# ---------------------------------------------------------------------------------------
# Points
# ---------------------------------------------------------------------------------------

def pareto_check(name, x, f):
    """Deviation of f from the analytic Pareto front (x is on the Pareto-optimal set)."""
    if name in ("zdt1", "zdt4"):
        return abs(f[1] - (1 - math.sqrt(f[0])))
    if name in ("zdt2", "zdt6"):
        return abs(f[1] - (1 - f[0] ** 2))
    if name == "zdt3":
        return abs(f[1] - (1 - math.sqrt(f[0]) - f[0] * math.sin(10 * math.pi * f[0])))
    if name == "dtlz1":
        return abs(sum(f) - 0.5)
    if name == "dtlz2":
        return abs(sum(v * v for v in f) - 1)
    raise ValueError(name)


def make_points():
    rng = np.random.default_rng(POINT_SEED)
    points, bounds = [], {}
    worst = 0.0
    for name, (ctor, n_obj) in PROBLEMS.items():
        bounds[name] = {}
        for dim in DIMS[name]:
            p = ctor(dim)
            assert p.n_var == dim and p.n_obj == n_obj
            xl, xu = np.asarray(p.xl, dtype=float), np.asarray(p.xu, dtype=float)
            bounds[name][str(dim)] = {"xl": floats(xl), "xu": floats(xu)}
            xs = [("uniform", xl + (xu - xl) * rng.random(dim)) for _ in range(N_UNIFORM)]
            for _ in range(N_PARETO):
                if name.startswith("zdt"):
                    x = np.zeros(dim)
                    x[0] = rng.random()
                else:
                    x = np.full(dim, 0.5)
                    x[: n_obj - 1] = rng.random(n_obj - 1)
                xs.append(("pareto_set", x))
            for kind, x in xs:
                f = np.asarray(p.evaluate(x[None, :]), dtype=float).ravel()
                assert f.shape == (n_obj,)
                if kind == "pareto_set":
                    d = pareto_check(name, x, f)
                    worst = max(worst, d)
                    if d > 1e-12:
                        sys.exit(f"{name} dim {dim}: Pareto-set point off the front by {d}")
                points.append({"problem": name, "dim": dim, "n_obj": n_obj, "kind": kind,
                               "x": floats(x), "f": floats(f)})
    print(f"points: {len(points)}; largest deviation of Pareto-set points from the "
          f"analytic front {worst:.3g}")
    return points, bounds


# ---------------------------------------------------------------------------------------
# Exact front hypervolumes
# ---------------------------------------------------------------------------------------

def zdt6_front_start():
    """min over x1 in [0, 1] of ZDT6's f1 = 1 - exp(-4 x1) sin^6(6 pi x1)."""
    f1 = lambda x: 1 - math.exp(-4 * x) * math.sin(6 * math.pi * x) ** 6
    # the maximum of exp(-4x) sin^6(6 pi x) is in the first lobe, just left of x = 1/12
    r = optimize.minimize_scalar(f1, bounds=(1 / 24, 1 / 8), method="bounded",
                                 options={"xatol": 1e-14})
    # refine: f1'(x) = 0  <=>  -4 sin(6 pi x) + 36 pi cos(6 pi x) = 0  (sin != 0)
    x = math.atan(9 * math.pi) / (6 * math.pi)
    assert abs(x - r.x) < 1e-7, (x, r.x)
    return x, f1(x)


def zdt3_front_pieces():
    """The non-dominated pieces [a_i, b_i] (in f1 = x1) of h(x) = 1 - sqrt(x) - x sin(10 pi x).

    b_i: local minima of h lower than everything to their left; a_i (i > 1): the point
    left of b_i where h comes down to h(b_{i-1}).
    """
    h = lambda x: 1 - math.sqrt(x) - x * math.sin(10 * math.pi * x)
    dh = lambda x: (-0.5 / math.sqrt(x) - math.sin(10 * math.pi * x)
                    - 10 * math.pi * x * math.cos(10 * math.pi * x))
    grid = np.linspace(1e-9, 1, 200001)
    d = np.array([dh(t) for t in grid])
    minima = []
    for i in range(len(grid) - 1):
        if d[i] < 0 <= d[i + 1]:
            minima.append(optimize.brentq(dh, grid[i], grid[i + 1], xtol=1e-15, rtol=1e-15))
    pieces, best = [], math.inf
    for b in minima:
        if h(b) < best:
            if not pieces:
                a = 0.0
            else:
                # the last local maximum before b, then the descent to the previous minimum value
                prev_b = pieces[-1][1]
                m = grid[(grid > prev_b) & (grid < b) & (d > 0)].max()
                a = optimize.brentq(lambda t: h(t) - best, m, b, xtol=1e-15, rtol=1e-15)
            pieces.append((a, b))
            best = h(b)
    return pieces, h


def exact_front_hv(name):
    """(value, method) of the hypervolume of the true front for the reference point 1.1."""
    if name in ("zdt1", "zdt4"):
        # int_0^1 (1.1 - (1 - sqrt t)) dt + 0.1 * 1.1
        return 1.21 - 1 / 3, "closed form 1.21 - 1/3"
    if name == "zdt2":
        return 1.21 - 2 / 3, "closed form 1.21 - 2/3"
    if name == "zdt6":
        _, a = zdt6_front_start()
        # int_a^1 (0.1 + t^2) dt + 0.11, a = min f1
        return 0.11 + 0.1 * (1 - a) + (1 - a ** 3) / 3, (
            "closed form 0.11 + 0.1 (1 - a) + (1 - a^3)/3, a = min f1 = %r "
            "(x1 = atan(9 pi)/(6 pi))" % a)
    if name == "zdt3":
        pieces, h = zdt3_front_pieces()
        total, prev = 0.0, None
        for a, b in pieces:
            if prev is not None:
                total += (a - prev[1]) * (1.1 - h(prev[1]))
            total += integrate.quad(lambda t: 1.1 - h(t), a, b, epsabs=1e-15, epsrel=1e-14,
                                    limit=200)[0]
            prev = (a, b)
        total += (1.1 - prev[1]) * (1.1 - h(prev[1]))
        return total, ("quadrature over the front pieces [a_i, b_i] = %s"
                       % [[a, b] for a, b in pieces])
    if name == "dtlz1":
        return 1.331 - 0.5 ** 3 / 6, "closed form 1.331 - 0.5^3/6"
    if name == "dtlz2":
        return 1.331 - math.pi / 6, "closed form 1.331 - pi/6"
    raise ValueError(name)


def front_hypervolumes():
    out = {}
    for name, (ctor, n_obj) in PROBLEMS.items():
        p = ctor(DIMS[name][0])
        conv = []
        if name.startswith("zdt"):
            for n in ZDT_FRONT_POINTS:
                # ZDT3's keyword is n_points (int(n/5) points on each of its 5 pieces)
                kw = {"n_points": n} if name == "zdt3" else {"n_pareto_points": n}
                pf = p.pareto_front(use_cache=False, **kw)
                conv.append({"n_points": len(pf), "hv": hv(pf, n_obj)})
            sampling = ("pareto_front(n_pareto_points=N) (zdt3: n_points=N)")
        else:
            for k in DTLZ_PARTITIONS:
                rd = get_reference_directions("das-dennis", n_obj, n_partitions=k)
                pf = p.pareto_front(ref_dirs=rd, use_cache=False)
                conv.append({"n_partitions": k, "n_points": len(pf), "hv": hv(pf, n_obj)})
            sampling = "pareto_front(ref_dirs=das-dennis(3, n_partitions=K))"
        exact, method = exact_front_hv(name)
        # the sampled value misses ~c/n (n = points for ZDT, partitions for DTLZ): Richardson
        key = "n_points" if name.startswith("zdt") else "n_partitions"
        (n1, h1), (n2, h2) = [(c[key], c["hv"]) for c in conv[-2:]]
        extrapolated = (n2 * h2 - n1 * h1) / (n2 - n1)
        out[name] = {
            "ref_point": floats(ref_point(n_obj)),
            "sampling": sampling,
            "convergence": conv,
            "hv": conv[-1]["hv"],
            "exact": exact,
            "exact_method": method,
            "exact_minus_hv": exact - conv[-1]["hv"],
            "extrapolated": extrapolated,
            "extrapolation": "Richardson from the last two samplings assuming an error c/%s"
                             % key,
            "exact_minus_extrapolated": exact - extrapolated,
        }
        print(f"front hv {name}: sampled {conv[-1]['hv']!r} ({conv[-1]['n_points']} points), "
              f"exact {exact!r}, difference {exact - conv[-1]['hv']:.3g}; extrapolated "
              f"{extrapolated!r} (difference {exact - extrapolated:.3g})")
    return out


# ---------------------------------------------------------------------------------------
# NSGA-II
# ---------------------------------------------------------------------------------------

def nsga2_settings():
    a = NSGA2(pop_size=NSGA2_POP)
    c, m = a.mating.crossover, a.mating.mutation
    return {
        "pop_size": a.pop_size,
        "n_offsprings": a.n_offsprings,
        "termination": ["n_eval", NSGA2_EVALS],
        "seeds": NSGA2_SEEDS,
        "sampling": type(a.initialization.sampling).__name__,
        "selection": "%s(pressure=%d, func_comp=%s, tournament_type=%s)" % (
            type(a.mating.selection).__name__, a.mating.selection.pressure,
            a.mating.selection.func_comp.__name__, a.tournament_type),
        "crossover": {
            "type": type(c).__name__,
            "eta": float(c.eta.value),
            "prob": float(c.prob.value),
            "prob_var": float(c.prob_var.value),
            "prob_exch": float(c.prob_exch.value),
            "prob_bin": float(c.prob_bin.value),
            "n_offsprings": c.n_offsprings,
        },
        "mutation": {
            "type": type(m).__name__,
            "eta": float(m.eta.value),
            "prob": float(m.prob.value),
            "prob_var": None if m.prob_var is None else float(m.prob_var.value),
            "prob_var_default": "min(0.5, 1/n_var)",
            "at_least_once": m.at_least_once,
        },
        "survival": "%s(crowding_func=%s)" % (
            type(a.survival).__name__,
            getattr(a.survival.crowding_func, "function", a.survival.crowding_func).__name__),
        "eliminate_duplicates": "%s(epsilon=%r)" % (
            type(a.eliminate_duplicates).__name__, a.eliminate_duplicates.epsilon),
        "result": "res.F (rank-0 individuals of the final population)",
    }


def run_nsga2():
    out, timings = {}, {}
    for name, (ctor, n_obj) in PROBLEMS.items():
        dim = DIMS[name][0]
        hvs, sizes = [], []
        t0 = time.time()
        for seed in NSGA2_SEEDS:
            p = ctor(dim)
            res = minimize(p, NSGA2(pop_size=NSGA2_POP), ("n_eval", NSGA2_EVALS),
                           seed=seed, verbose=False)
            assert res.algorithm.evaluator.n_eval == NSGA2_EVALS
            hvs.append(hv(res.F, n_obj))
            sizes.append(int(len(res.F)))
        timings[name] = time.time() - t0
        out[name] = {
            "dim": dim,
            "n_obj": n_obj,
            "ref_point": floats(ref_point(n_obj)),
            "seeds": NSGA2_SEEDS,
            "hv": hvs,
            "n_front": sizes,
            "median": float(np.median(hvs)),
            "min": float(min(hvs)),
            "max": float(max(hvs)),
        }
        print(f"nsga2 {name} (dim {dim}): median {out[name]['median']:.6f} "
              f"min {out[name]['min']:.6f} max {out[name]['max']:.6f} "
              f"[{timings[name]:.1f} s for {len(NSGA2_SEEDS)} runs]", flush=True)
    return out, timings


def main():
    t0 = time.time()
    print(f"pymoo {pymoo.__version__}, numpy {np.__version__}, moocore {moocore.__version__}")
    points, bounds = make_points()
    fronts = front_hypervolumes()
    settings = nsga2_settings()
    nsga2, timings = run_nsga2()
    data = {
        "pymoo_version": pymoo.__version__,
        "numpy_version": np.__version__,
        "moocore_version": moocore.__version__,
        "point_seed": POINT_SEED,
        "points": points,
        "bounds": bounds,
        "front_hypervolume": fronts,
        "nsga2_settings": settings,
        "nsga2": nsga2,
    }
    os.makedirs(OUT_DIR, exist_ok=True)
    with open(OUT_FILE, "w") as fh:
        json.dump(data, fh, indent=1, allow_nan=False)
        fh.write("\n")
    print(f"wrote {os.path.normpath(OUT_FILE)}")
    print("timings (s): " + ", ".join(f"{k} {v:.1f}" for k, v in timings.items()))
    print(f"total wall time {time.time() - t0:.1f} s")


if __name__ == "__main__":
    main()
