"""The adapters run the other frameworks on tmdopt's problems and improve on where they
start. Each is skipped, saying so, where its framework does not install."""

import numpy as np
import pytest

import tmdopt


def start_cost(p, n, seed=0):
    """The best of n uniform random designs: what an optimiser must beat."""
    lo, hi = p.bounds
    X = lo + (hi - lo) * np.random.default_rng(seed).random((n, p.dim))
    return p.evaluate(X).min()


def test_pymoo_runs_on_bridge_tmd_and_its_front():
    pytest.importorskip("pymoo", reason="pymoo not installed")
    import tmdopt.pymoo
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.algorithms.soo.nonconvex.ga import GA
    from pymoo.optimize import minimize

    p = tmdopt.Problem("bridge-tmd")
    res = minimize(tmdopt.pymoo.Problem(p), GA(pop_size=20), ("n_gen", 8), seed=1, verbose=False)
    assert float(res.F[0]) < start_cost(p, 20, seed=1)
    # The evaluation is tmdopt's: the same bits.
    assert float(res.F[0]) == p.evaluate(np.clip(res.X, *p.bounds))

    front = tmdopt.Problem("bridge-tmd", scenario=1, objectives=["tmd-mass", "dynamic-max"],
                           mass_bounds=[0.005, 0.10])
    res = minimize(tmdopt.pymoo.Problem(front), NSGA2(pop_size=20), ("n_gen", 5), seed=1, verbose=False)
    assert res.F.shape[1] == 2 and len(res.F) >= 3
    # A front: more TMD mass, less deflection.
    order = np.argsort(res.F[:, 0])
    assert (np.diff(res.F[order, 1]) <= 0).all()


def test_nevergrad_ngopt_runs_on_bridge_tmd():
    ng = pytest.importorskip("nevergrad", reason="nevergrad not installed")
    import tmdopt.nevergrad

    p = tmdopt.Problem("bridge-tmd")
    opt = ng.optimizers.NGOpt(tmdopt.nevergrad.parametrization(p), budget=96, num_workers=8)
    opt.parametrization.random_state = np.random.RandomState(1)
    x = tmdopt.nevergrad.minimize(p, opt)
    # NGOpt starts from the parametrization's init, the centre of the box.
    lo, hi = p.bounds
    assert x.shape == (2,) and p.evaluate(x) < 0.9 * p.evaluate((lo + hi) / 2)
    f = tmdopt.nevergrad.function(p)
    assert f(x) == p.evaluate(x)


def test_scipy_helpers():
    pytest.importorskip("scipy", reason="scipy not installed")
    import tmdopt.scipy
    from scipy.optimize import differential_evolution, minimize

    p = tmdopt.Problem("bbob-f8", dim=3, instance=1)
    b = tmdopt.scipy.bounds(p)
    assert (b.lb == p.bounds[0]).all() and (b.ub == p.bounds[1]).all()
    r = minimize(tmdopt.scipy.objective(p), np.zeros(3), method="Nelder-Mead", bounds=b,
                 options={"maxfev": 3000, "xatol": 1e-10, "fatol": 1e-12})
    assert r.fun - p.known_optimum < 1e-6
    r = differential_evolution(tmdopt.scipy.vectorized(p), b, vectorized=True, updating="deferred",
                               seed=1, maxiter=300, tol=1e-12)
    assert r.fun - p.known_optimum < 1e-4
