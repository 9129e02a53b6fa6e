"""pymoo adapter: a ``tmdopt.Problem`` as a pymoo ``Problem`` with vectorised evaluation.

>>> from pymoo.algorithms.moo.nsga2 import NSGA2            # doctest: +SKIP
>>> from pymoo.optimize import minimize                     # doctest: +SKIP
>>> p = tmdopt.Problem("bridge-tmd", objectives=["tmd-mass", "dynamic-max"],
...                    mass_bounds=[0.005, 0.10])             # doctest: +SKIP
>>> res = minimize(tmdopt.pymoo.Problem(p), NSGA2(pop_size=40), ("n_gen", 20))  # doctest: +SKIP

A population is one call of ``Problem.evaluate`` (in parallel, without the GIL). Points
that pymoo's operators put outside the box by rounding are clipped into it (pymoo's own
convention is to repair to the bounds); failed evaluations are ``inf`` (``on_error``).
"""

from __future__ import annotations

import numpy as np
from pymoo.core.problem import Problem as _Problem

__all__ = ["Problem"]


class Problem(_Problem):
    """``tmdopt.Problem`` → pymoo: ``n_var``, ``n_obj``, ``n_ieq_constr`` and the box
    from the tmdopt problem; ``F`` (and ``G``) from its ``evaluate``."""

    def __init__(self, problem, on_error: str = "inf"):
        lo, hi = problem.bounds
        super().__init__(
            n_var=problem.dim,
            n_obj=problem.n_objectives,
            n_ieq_constr=problem.n_constraints,
            xl=lo,
            xu=hi,
        )
        self.tmdopt = problem
        self.on_error = on_error

    def _evaluate(self, X, out, *args, **kwargs):
        X = np.clip(np.asarray(X, dtype=np.float64), self.xl, self.xu)
        if self.tmdopt.n_objectives == 1:
            out["F"] = self.tmdopt.evaluate(X, on_error=self.on_error).reshape(-1, 1)
            return
        F, G = self.tmdopt.evaluate(X, on_error=self.on_error, return_constraints=True)
        out["F"] = F
        if self.tmdopt.n_constraints:
            out["G"] = G
