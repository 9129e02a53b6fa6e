"""Speed of the Python package against the CLI and pycma (issue 31's figures).

    python scripts/python_overhead.py            # from the repository, package installed

1. Batch evaluation: `Problem("bridge-tmd").evaluate(X)` on 1000 designs against
   `tmdopt evaluate` of the same 1000 designs (whole command: process start, model
   build, CSV in and out), per design; the best of 5 runs each.
2. Framework overhead per ask-tell generation on a cheap function (the sphere, d = 40):
   tmdopt's cma-es against pycma's `ask`/`tell`, the best of 3 runs of 300 generations.
"""

import os
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

import tmdopt

REPO = pathlib.Path(__file__).resolve().parents[1]
CLI = pathlib.Path(os.environ.get("TMDOPT_BIN", REPO / "target" / "release" / "tmdopt"))


def best_of(n, f):
    times = []
    for _ in range(n):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def evaluation():
    p = tmdopt.Problem("bridge-tmd")
    lo, hi = p.bounds
    X = lo + (hi - lo) * np.random.default_rng(0).random((1000, p.dim))
    with tempfile.TemporaryDirectory() as d:
        cfg = pathlib.Path(d) / "run.toml"
        cfg.write_text('[problem]\nname = "bridge-tmd"\n')
        pts = pathlib.Path(d) / "points.csv"
        pts.write_text("".join(",".join(repr(float(v)) for v in row) + "\n" for row in X))
        cmd = [str(CLI), "evaluate", "--config", str(cfg), "--points", str(pts)]
        out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
        assert np.array([float(s) for s in out.split()]).tobytes() == p.evaluate(X).tobytes()
        t_cli = best_of(5, lambda: subprocess.run(cmd, capture_output=True, check=True))
    t_py = best_of(5, lambda: p.evaluate(X))
    print(f"evaluate 1000 bridge-tmd designs: CLI {t_cli * 1e3:.1f} ms ({t_cli / 1000 * 1e6:.1f} us/design), "
          f"Python {t_py * 1e3:.1f} ms ({t_py / 1000 * 1e6:.1f} us/design): Python/CLI = {t_py / t_cli:.3f}")


def ask_tell(generations=300, d=40):
    def sphere(X):
        return np.einsum("ij,ij->i", X, X)

    def ours():
        opt = tmdopt.Optimizer("cma-es", [(-5.0, 5.0)] * d, seed=1)
        for _ in range(generations):
            X = opt.ask()
            opt.tell(X, sphere(X))

    t_ours = best_of(3, ours)
    try:
        import cma
    except ImportError:
        print(f"ask-tell cma-es d={d}: tmdopt {t_ours / generations * 1e6:.0f} us/generation; pycma not installed")
        return

    def theirs():
        es = cma.CMAEvolutionStrategy(np.zeros(d), 2.0, {"seed": 1, "verbose": -9, "bounds": [-5, 5]})
        for _ in range(generations):
            X = es.ask()
            es.tell(X, list(sphere(np.asarray(X))))

    t_theirs = best_of(3, theirs)
    print(f"ask-tell cma-es d={d}, {generations} generations: tmdopt {t_ours / generations * 1e6:.0f} us/generation, "
          f"pycma {cma.__version__.split()[0]} {t_theirs / generations * 1e6:.0f} us/generation: "
          f"pycma/tmdopt = {t_theirs / t_ours:.1f}x")


if __name__ == "__main__":
    evaluation()
    ask_tell()
    sys.exit(0)
