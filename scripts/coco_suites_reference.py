#!/usr/bin/env python3
"""Reference values of COCO's bbob-constrained and bbob-mixint suites, computed by COCO.

Writes, next to the Rust code that reads them with ``include_str!``:

- ``problems/src/bbob/constrained/reference_problems.csv``:
  ``function,dim,instance,number_of_constraints,best_value,initial_solution`` (``;``-separated)
  for every function 1..54 in dimensions 2, 5, 10 and 40, instances 1, 2 and 15.
- ``problems/src/bbob/constrained/reference.csv``: ``function,dim,instance,x,f,g`` with
  ``f = problem(x)`` and ``g = problem.constraint(x)`` (``;``-separated), at the initial
  solution, a uniform point of [-5, 5]^D (4 decimals), the optimum (COCO's best
  parameter) and a point near it (noise of scale 1e-3, 6 decimals); in 40-D only
  instances 1 and 15 and the first two points (to keep the file small).
- ``problems/src/bbob/mixint/reference_problems.csv``:
  ``function,dim,instance,number_of_integer_variables,lower,upper,best_value,initial_solution``
  for every function 1..24 in dimensions 5, 10, 20 and 40, instances 1, 2 and 15.
- ``problems/src/bbob/mixint/reference.csv``: ``function,dim,instance,x,f`` at the initial
  solution, COCO's best parameter, three points with integer coordinates inside the
  bounds (uniform) and continuous ones uniform in [-5, 5] (4 decimals), and one point whose
  integer coordinates are off the lattice and partly outside the bounds (COCO rounds
  and clamps them).

Numbers are written with ``repr`` (shortest round-trip decimal). The draws come from a
fixed seed, so running the script again reproduces the files (given the same cocoex).

Usage: ``/tmp/cocovenv/bin/python scripts/coco_suites_reference.py`` from the workspace
root (needs ``coco-experiment`` 2.8.4, module ``cocoex``, and numpy).
"""

import os
import tempfile

import cocoex
import numpy as np

cocoex.log_level("warning")
ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "problems", "src", "bbob")
rng = np.random.default_rng(20240610)


def vec(v):
    return ";".join(repr(float(t)) for t in v)


def best_parameter(p):
    """COCO's best parameter (cocoex only prints it to a file, with %.16f)."""
    cwd = os.getcwd()
    with tempfile.TemporaryDirectory() as tmp:
        os.chdir(tmp)
        try:
            p._best_parameter("print")
            return np.atleast_1d(np.loadtxt("._bbob_problem_best_parameter.txt"))
        finally:
            os.chdir(cwd)


def constrained():
    suite = cocoex.Suite("bbob-constrained", "", "")
    probs = ["# function,dim,instance,number_of_constraints,best_value,initial_solution: "
             "cocoex %s bbob-constrained, scripts/coco_suites_reference.py" % cocoex.__version__]
    points = ["# function,dim,instance,x,f,g: cocoex %s bbob-constrained, "
              "scripts/coco_suites_reference.py" % cocoex.__version__]
    for f in range(1, 55):
        for d in (2, 5, 10, 40):
            for i in (1, 2, 15):
                p = suite.get_problem_by_function_dimension_instance(f, d, i)
                x0 = np.array(p.initial_solution, float)
                probs.append("%d,%d,%d,%d,%r,%s" % (f, d, i, p.number_of_constraints,
                                                   float(p._best_value), vec(x0)))
                if d == 40 and i == 2:
                    continue
                xopt = best_parameter(p)
                xs = [x0, np.round(rng.uniform(-5, 5, d), 4)]
                if d < 40:
                    xs += [xopt, np.round(xopt + 1e-3 * rng.standard_normal(d), 6)]
                for x in xs:
                    points.append("%d,%d,%d,%s,%r,%s" % (f, d, i, vec(x), float(p(x)),
                                                        vec(p.constraint(x))))
    return probs, points


def mixint():
    suite = cocoex.Suite("bbob-mixint", "", "")
    probs = ["# function,dim,instance,number_of_integer_variables,lower,upper,best_value,"
             "initial_solution: cocoex %s bbob-mixint, scripts/coco_suites_reference.py"
             % cocoex.__version__]
    points = ["# function,dim,instance,x,f: cocoex %s bbob-mixint, "
              "scripts/coco_suites_reference.py" % cocoex.__version__]
    for f in range(1, 25):
        for d in (5, 10, 20, 40):
            for i in (1, 2, 15):
                p = suite.get_problem_by_function_dimension_instance(f, d, i)
                k = p.number_of_integer_variables
                lo, up = np.array(p.lower_bounds), np.array(p.upper_bounds)
                x0 = np.array(p.initial_solution, float)
                probs.append("%d,%d,%d,%d,%s,%s,%r,%s" % (f, d, i, k, vec(lo), vec(up),
                                                         float(p._best_value), vec(x0)))
                xs = [x0, best_parameter(p)]
                for _ in range(3):
                    xi = rng.integers(lo[:k].astype(int), up[:k].astype(int) + 1).astype(float)
                    xs.append(np.concatenate([xi, np.round(rng.uniform(-5, 5, d - k), 4)]))
                off = np.round(rng.uniform(-1.5, up[:k] + 1.5), 2)
                xs.append(np.concatenate([off, np.round(rng.uniform(-5, 5, d - k), 4)]))
                for x in xs:
                    points.append("%d,%d,%d,%s,%r" % (f, d, i, vec(x), float(p(x))))
    return probs, points


def write(path, lines):
    with open(path, "w") as out:
        out.write("\n".join(lines) + "\n")
    print(path, len(lines) - 1, "rows,", os.path.getsize(path), "bytes")


if __name__ == "__main__":
    os.makedirs(os.path.join(ROOT, "mixint"), exist_ok=True)
    probs, points = constrained()
    write(os.path.join(ROOT, "constrained", "reference_problems.csv"), probs)
    write(os.path.join(ROOT, "constrained", "reference.csv"), points)
    probs, points = mixint()
    write(os.path.join(ROOT, "mixint", "reference_problems.csv"), probs)
    write(os.path.join(ROOT, "mixint", "reference.csv"), points)
