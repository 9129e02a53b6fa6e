"""tmdopt: tuned-mass-damper optimisation on a compiled metaheuristic framework.

Every problem and optimiser of the ``tmdopt`` command line, from Python:

>>> import tmdopt
>>> p = tmdopt.Problem("bbob-f8", dim=5, instance=1)
>>> r = tmdopt.minimize(p, optimizer="cma-es", budget=2000, seed=1)
>>> r.cost - p.known_optimum < 1e-6
True

- ``problems()``, ``optimizers()``: the catalogues; ``suite("rw")``: the tmdopt-rw
  benchmark suite with its best-known values (``Problem("rw-road-s1")`` builds one).
- ``Problem(name, **params)``: a problem of the catalogue; ``evaluate(X)`` in parallel.
- ``minimize(fun, ...)``: a run on a ``Problem`` (bit for bit ``tmdopt run``) or on any
  Python callable.
- ``Optimizer(name, bounds, ...)``: ask-tell, with ``state()``/pickling.
- ``simulate(config, **flags)``, ``design(method, ...)``: the CLI's commands as dicts.
- ``tmdopt.pymoo``, ``tmdopt.nevergrad``, ``tmdopt.scipy``: adapters (optional imports).

The compiled core (``tmdopt._core``) does the work; see docs/PYTHON.md.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Callable, Dict, Optional, Union

import numpy as np

from . import _core
from ._core import EvaluationError, Optimizer, Problem, optimizers, problems, suite

__version__ = _core.__version__

__all__ = [
    "EvaluationError",
    "Optimizer",
    "Problem",
    "Result",
    "design",
    "minimize",
    "optimizers",
    "problems",
    "simulate",
    "suite",
]


@dataclasses.dataclass
class Result:
    """The outcome of a run (``minimize``, or ``Optimizer.result()``).

    Attributes: ``x`` (best point), ``cost`` (its cost; ``inf`` if nothing was
    evaluated), ``evaluations``, ``iterations``, ``termination`` (``max-evaluations``,
    ``converged``, ``target-reached``, ...), ``trace`` (array (k, 2): evaluations and
    best cost at every improvement), ``front`` (several objectives: dict of ``x``, ``f``,
    ``violation`` arrays; else ``None``), ``wall_s``, ``hypervolume``, ``error``,
    ``report`` (for a ``tmdopt.Problem``: the document ``tmdopt run --json`` prints), and
    for a cost with constraints ``feasible``, ``max_violation`` and ``constraints`` (the
    values ``g(x)`` of the best point; ``cost`` is then the best *feasible* cost, ``inf``
    when no point was feasible), else ``None``.
    """

    x: np.ndarray
    cost: float
    evaluations: int
    iterations: int
    termination: str
    trace: np.ndarray
    front: Optional[Dict[str, np.ndarray]]
    wall_s: float
    hypervolume: Optional[float] = None
    error: Optional[str] = None
    report: Optional[Dict[str, Any]] = None
    feasible: Optional[bool] = None
    max_violation: Optional[float] = None
    constraints: Optional[np.ndarray] = None

    @classmethod
    def _of(cls, d: Dict[str, Any]) -> "Result":
        names = {f.name for f in dataclasses.fields(cls)}
        return cls(**{k: v for k, v in d.items() if k in names})

    def to_dict(self) -> Dict[str, Any]:
        """Plain Python values (lists for arrays), ready for ``json.dumps``."""

        def plain(v: Any) -> Any:
            if isinstance(v, np.ndarray):
                return v.tolist()
            if isinstance(v, dict):
                return {k: plain(x) for k, x in v.items()}
            return v

        return {f.name: plain(getattr(self, f.name)) for f in dataclasses.fields(self)}


def minimize(
    fun: Union[Problem, Callable[..., Any]],
    bounds: Any = None,
    optimizer: str = "cma-es",
    budget: Union[int, Dict[str, Any], None] = 10_000,
    seed: int = 0,
    options: Optional[Dict[str, Any]] = None,
    batch: bool = False,
    checkpoint: Optional[str] = None,
    resume: Optional[str] = None,
    ioh: Optional[str] = None,
    n_objectives: int = 1,
    checkpoint_every: int = 10,
    reference_point: Optional[list] = None,
    n_constraints: int = 0,
    coco: Optional[str] = None,
) -> Result:
    """Minimise ``fun`` with an optimiser of the catalogue.

    ``fun`` is a ``tmdopt.Problem`` (the result is ``tmdopt run``'s for the same
    config and seed, bit for bit) or a Python callable: ``fun(x) -> float`` called once
    per point, or with ``batch=True`` ``fun(X) -> array`` once per population (X of
    shape (k, dim)). A callable needs ``bounds``: a list of ``(low, high)`` pairs, a
    tuple ``(lower, upper)`` of arrays, or a ``scipy.optimize.Bounds``. For several
    objectives give ``n_objectives`` and a multi-objective optimiser (``nsga2``); the
    callable then returns one row of objectives per point. With ``n_constraints``, the
    row (of the cost, or of the objectives) is followed by that many constraint values
    ``g(x) <= 0``: one cost is then minimised over its feasible points by an optimiser
    with constraint handling (``cma-es``'s augmented Lagrangian, ``de``/``lshade``'s
    feasibility rules or ``constraint_handling="epsilon"``, ``ga``, ``woa``, ``nsga2``,
    ``random``), and the result's ``cost`` is the best feasible one.

    ``budget`` is ``max_evaluations`` or a dict of ``[budget]`` keys; ``options`` the
    optimiser's TOML keys (``{"population_factor": 18}``). ``checkpoint`` is a file
    written every ``checkpoint_every`` iterations and on Ctrl-C, also when it lands inside
    the objective (the CLI's format);
    ``resume`` continues from one, to the result of the uninterrupted run. ``ioh`` is
    a folder for IOHprofiler logs (catalogue problems); ``coco`` a folder of COCO's
    experiment data (`cocoex`'s files, which ``python -m cocopp`` reads; catalogue
    problems with a known optimum, the same files as ``tmdopt run --coco``).

    A failing evaluation raises ``EvaluationError`` (from the callable's own exception)
    with the partial ``Result`` as its ``result`` attribute; Ctrl-C raises
    ``KeyboardInterrupt`` after the checkpoint.
    """
    try:
        d = _core.minimize(
            fun,
            bounds=bounds,
            optimizer=optimizer,
            budget=budget,
            seed=seed,
            options=options,
            batch=batch,
            checkpoint=None if checkpoint is None else str(checkpoint),
            resume=None if resume is None else str(resume),
            ioh=None if ioh is None else str(ioh),
            n_objectives=n_objectives,
            checkpoint_every=checkpoint_every,
            reference_point=reference_point,
            n_constraints=n_constraints,
            coco=None if coco is None else str(coco),
        )
    except EvaluationError as e:
        if isinstance(getattr(e, "result", None), dict):
            e.result = Result._of(e.result)
        raise
    return Result._of(d)


def simulate(config: Union[str, Dict[str, Any], None] = None, **overrides: Any) -> Dict[str, Any]:
    """Run a simulation as ``tmdopt simulate`` does.

    ``config`` is the path of a simulate config or a dict of it (``None``: the built-in
    paper case); the keyword arguments are the command's flags (``speed=25.0``,
    ``dense=True``, ``tmd=[(9, 680.0, 1.9e7, 1.1e4)]``, ``speed_range="60:80:5"``,
    ``road_class="B"``, ``dt=0.001`` or ``"auto"``, ``modes="all"``...). Returns the
    document of ``simulate --json`` as a dict, with ``histories``: every CSV file of
    ``simulate --out`` as a dict of column arrays (``histories["midspan"]["time_s"]``), and
    ``messages``: the notes the CLI prints on stderr.
    """
    if config is not None and not isinstance(config, dict):
        config = str(config)
    return _core.simulate(config, **overrides)


def design(
    method: str = "den-hartog",
    mass: Optional[float] = None,
    node: Optional[int] = None,
    floor: Optional[int] = None,
    config: Optional[str] = None,
) -> Dict[str, Any]:
    """A classical TMD design, as ``tmdopt design --json`` (with ``warnings``)."""
    return _core.design(
        method, mass=mass, node=node, floor=floor, config=None if config is None else str(config)
    )
