"""Ask–tell with the evaluations on a process pool, and a pickled optimiser that carries on.

``tmdopt.Optimizer`` hands out a population (``ask``), you evaluate it however you like
(here: a ``concurrent.futures.ProcessPoolExecutor`` running a deliberately slow Python
objective, Rosenbrock with a sleep), and ``tell`` it the costs. Mid-run, the optimiser is
pickled (``pickle.dumps``: e.g. to a file, before a job's wall-time limit), restored and
continued: the final result is the same, bit for bit, as the uninterrupted loop's, and
the same as ``tmdopt.minimize`` with the same optimiser, budget and seed.

    python examples/python/ask_tell_pool.py
"""

import pickle
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

import tmdopt

DIM = 4
BOUNDS = [(-2.0, 2.0)] * DIM
BUDGET = 800
SEED = 11
WORKERS = 4


def slow_rosenbrock(x):
    """Rosenbrock, with 10 ms of "simulation" per call."""
    time.sleep(0.01)
    x = np.asarray(x)
    return float(np.sum(100.0 * (x[1:] - x[:-1] ** 2) ** 2 + (1.0 - x[:-1]) ** 2))


def step(opt, pool):
    """One generation: ask, evaluate the population on the pool, tell."""
    X = opt.ask()
    costs = list(pool.map(slow_rosenbrock, X))
    opt.tell(X, costs)


def run(pool, pickle_after=None):
    opt = tmdopt.Optimizer("cma-es", BOUNDS, seed=SEED, budget=BUDGET)
    generation = 0
    while opt.stop is None:
        step(opt, pool)
        generation += 1
        if generation == pickle_after:
            blob = pickle.dumps(opt)
            best = opt.best
            del opt  # the process could end here; the bytes are all it needs
            opt = pickle.loads(blob)
            print(f"  after generation {generation}: pickled ({len(blob)} bytes), best so far "
                  f"{best[1]:.4g}; restored as {opt!r}")
    return opt.result(), generation


def main():
    with ProcessPoolExecutor(max_workers=WORKERS) as pool:
        start = time.perf_counter()
        a, gens = run(pool)
        wall_a = time.perf_counter() - start
        print(f"uninterrupted: {gens} generations, {a.evaluations} evaluations, {wall_a:.2f} s "
              f"on {WORKERS} processes (serially: about {a.evaluations * 0.01:.1f} s of sleep)")
        print(f"  best {a.cost:.6g} at {np.array2string(a.x, precision=4)} ({a.termination})")

        start = time.perf_counter()
        b, _ = run(pool, pickle_after=gens // 2)
        wall_b = time.perf_counter() - start
        print(f"pickled and restored mid-run: best {b.cost:.6g}, {b.evaluations} evaluations, {wall_b:.2f} s")

    same = (np.array_equal(a.x, b.x) and a.cost == b.cost and a.evaluations == b.evaluations
            and np.array_equal(a.trace, b.trace))
    print(f"same final result: {same}")
    assert same

    # The ask–tell loop is `minimize` driven from outside: the same result again (here
    # with a fast objective of the same values, evaluated in this process).
    def rosenbrock(x):
        return float(np.sum(100.0 * (x[1:] - x[:-1] ** 2) ** 2 + (1.0 - x[:-1]) ** 2))

    m = tmdopt.minimize(rosenbrock, bounds=BOUNDS, optimizer="cma-es", budget=BUDGET, seed=SEED)
    print(f"tmdopt.minimize, same optimiser, budget and seed: best {m.cost:.6g}; "
          f"identical: {np.array_equal(m.x, a.x) and m.cost == a.cost}")


if __name__ == "__main__":
    main()
