"""Nevergrad adapter: the parametrization of a ``tmdopt.Problem`` and a vectorised run.

>>> import nevergrad as ng                                              # doctest: +SKIP
>>> p = tmdopt.Problem("bridge-tmd")                                    # doctest: +SKIP
>>> opt = ng.optimizers.NGOpt(tmdopt.nevergrad.parametrization(p), budget=400, num_workers=8)  # doctest: +SKIP
>>> best = tmdopt.nevergrad.minimize(p, opt)                            # doctest: +SKIP

``minimize`` asks ``num_workers`` candidates at a time and evaluates them in one call of
``Problem.evaluate`` (in parallel, without the GIL); ``function(p)`` is the plain
one-point objective for ``optimizer.minimize``.
"""

from __future__ import annotations

import nevergrad as ng
import numpy as np

__all__ = ["parametrization", "function", "minimize"]


def parametrization(problem) -> "ng.p.Array":
    """A bounded ``ng.p.Array`` of the problem's box, started at its centre."""
    lo, hi = problem.bounds
    return ng.p.Array(init=(lo + hi) / 2.0, lower=lo, upper=hi)


def _clip(problem, X):
    lo, hi = problem.bounds
    return np.clip(np.asarray(X, dtype=np.float64), lo, hi)


def function(problem, on_error: str = "inf"):
    """``f(x) -> float`` for ``optimizer.minimize`` (one point per call)."""

    def f(x):
        return float(problem.evaluate(_clip(problem, x), on_error=on_error))

    return f


def minimize(problem, optimizer, on_error: str = "inf"):
    """Runs ``optimizer`` (built on ``parametrization(problem)``) to its budget,
    evaluating ``num_workers`` candidates per call; returns its recommendation as an
    array."""
    if problem.n_objectives != 1:
        raise ValueError(f"{problem.name} has {problem.n_objectives} objectives; this helper minimises one cost")
    remaining = optimizer.budget
    while remaining is None or remaining > 0:
        k = optimizer.num_workers if remaining is None else min(optimizer.num_workers, remaining)
        cands = [optimizer.ask() for _ in range(k)]
        costs = problem.evaluate(_clip(problem, np.stack([c.value for c in cands])), on_error=on_error)
        for c, v in zip(cands, costs):
            optimizer.tell(c, float(v))
        if remaining is not None:
            remaining -= k
    return np.asarray(optimizer.provide_recommendation().value, dtype=np.float64)
