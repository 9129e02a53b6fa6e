"""SciPy adapter: the box of a ``tmdopt.Problem`` as ``scipy.optimize.Bounds`` and its
objective in the forms ``scipy.optimize`` calls.

>>> from scipy.optimize import minimize, differential_evolution       # doctest: +SKIP
>>> p = tmdopt.Problem("bbob-f8", dim=5)                               # doctest: +SKIP
>>> minimize(tmdopt.scipy.objective(p), x0, method="Nelder-Mead", bounds=tmdopt.scipy.bounds(p))  # doctest: +SKIP
>>> differential_evolution(tmdopt.scipy.vectorized(p), tmdopt.scipy.bounds(p), vectorized=True)  # doctest: +SKIP
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import Bounds

__all__ = ["bounds", "objective", "vectorized"]


def bounds(problem) -> Bounds:
    """``scipy.optimize.Bounds(lower, upper)`` of the problem."""
    lo, hi = problem.bounds
    return Bounds(lo, hi)


def objective(problem, on_error: str = "inf"):
    """``f(x) -> float``. A point outside the bounds raises ``ValueError`` (use a
    method that honours ``bounds``: Nelder-Mead, Powell, L-BFGS-B, ...)."""

    def f(x):
        return float(problem.evaluate(np.asarray(x, dtype=np.float64), on_error=on_error))

    return f


def vectorized(problem, on_error: str = "inf"):
    """``f(X)`` for ``differential_evolution(..., vectorized=True)``: X of shape (dim, S)
    → S costs, one parallel call."""

    def f(X):
        X = np.asarray(X, dtype=np.float64)
        if X.ndim == 1:
            return float(problem.evaluate(X, on_error=on_error))
        return problem.evaluate(X.T, on_error=on_error)

    return f
