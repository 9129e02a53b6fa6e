"""tmdopt.Optimizer (ask-tell): a loop over a problem's costs gives minimize's result bit
for bit, for every optimiser of the catalogue; state() and pickling resume exactly."""

import pickle

import numpy as np
import pytest

import tmdopt


def loop(opt, f, multi=False):
    while opt.stop is None:
        X = opt.ask()
        opt.tell(X, f(X))
    return opt.result()


def same(a, b):
    assert a.x.tobytes() == b.x.tobytes()
    assert a.cost == b.cost
    assert (a.evaluations, a.iterations, a.termination) == (b.evaluations, b.iterations, b.termination)
    assert a.trace.tobytes() == b.trace.tobytes()


@pytest.mark.parametrize("name", [o["name"] for o in tmdopt.optimizers()])
def test_ask_tell_equals_minimize_for_every_optimizer(name):
    p = tmdopt.Problem("f9", dim=4)
    budget = {"max_evaluations": 600, "max_iterations": 80}
    if name == "nsga2":
        z = tmdopt.Problem("zdt1", dim=4)
        r = tmdopt.minimize(z, optimizer=name, budget=budget, seed=3, options={"population": 20})
        opt = tmdopt.Optimizer(name, z.bounds, seed=3, budget=budget, n_objectives=2,
                               reference_point=[1.1, 1.1], population=20)
        a = loop(opt, z.evaluate)
        assert a.front["f"].tobytes() == r.front["f"].tobytes()
        assert a.hypervolume == r.hypervolume
        return
    r = tmdopt.minimize(p, optimizer=name, budget=budget, seed=3)
    opt = tmdopt.Optimizer(name, p.bounds, seed=3, budget=budget)
    same(loop(opt, p.evaluate), r)
    assert opt.best[1] == r.cost


def test_ask_tell_on_bridge_tmd_with_its_initial_points_equals_minimize():
    p = tmdopt.Problem("bridge-tmd", seed_classical=True)
    assert len(p.initial_points) >= 1
    r = tmdopt.minimize(p, optimizer="lshade", budget=150, seed=2)
    opt = tmdopt.Optimizer("lshade", p.bounds, seed=2, budget=150, initial_points=p.initial_points)
    same(loop(opt, p.evaluate), r)
    # A Problem in place of the bounds brings its initial points (and objectives).
    same(loop(tmdopt.Optimizer("lshade", p, seed=2, budget=150), p.evaluate), r)
    z = tmdopt.Problem("zdt1", dim=4)
    rz = tmdopt.minimize(z, optimizer="nsga2", budget=200, seed=1, options={"population": 20})
    az = loop(tmdopt.Optimizer("nsga2", z, seed=1, budget=200, population=20), z.evaluate)
    assert az.front["f"].tobytes() == rz.front["f"].tobytes() and az.hypervolume == rz.hypervolume


@pytest.mark.parametrize("how", ["state", "pickle"])
def test_a_restored_optimizer_continues_exactly(how):
    p = tmdopt.Problem("bbob-f8", dim=6, instance=2)
    budget = 3000
    full = loop(tmdopt.Optimizer("cma-es", p.bounds, seed=5, budget=budget), p.evaluate)
    opt = tmdopt.Optimizer("cma-es", p.bounds, seed=5, budget=budget)
    for _ in range(37):
        X = opt.ask()
        opt.tell(X, p.evaluate(X))
    pending = opt.ask()
    if how == "state":
        again = tmdopt.Optimizer.from_state(opt.state())
    else:
        again = pickle.loads(pickle.dumps(opt))
    del opt
    assert again.ask().tobytes() == pending.tobytes()
    same(loop(again, p.evaluate), full)


def test_refusals():
    opt = tmdopt.Optimizer("de", [(-1, 1)] * 2, seed=0, budget=100)
    X = opt.ask()
    with pytest.raises(ValueError, match="point 1 is not the point asked"):
        Y = X.copy()
        Y[1, 0] += 1e-12
        opt.tell(Y, np.zeros(len(X)))
    with pytest.raises(ValueError, match="values for"):
        opt.tell(X, np.zeros(len(X) - 1))
    opt.tell(X, np.sum(X**2, axis=1))
    while opt.stop is None:
        X = opt.ask()
        opt.tell(X, np.sum(X**2, axis=1))
    assert opt.stop == "max-evaluations"
    with pytest.raises(RuntimeError, match="the run has ended"):
        opt.ask()
    with pytest.raises(ValueError, match=r'unknown optimiser "nope"'):
        tmdopt.Optimizer("nope", [(0, 1)])
    with pytest.raises(ValueError, match="population"):
        tmdopt.Optimizer("de", [(0, 1)], population=-3)
    with pytest.raises(ValueError, match="not a tmdopt ask-tell state"):
        tmdopt.Optimizer.from_state(b"junk")


def test_a_placed_tmd_is_asked_at_whole_nodes(repo):
    """configs/bridge-placement.toml: the node variable is categorical, and every point an
    Optimizer built on the problem asks holds a whole candidate index (the evaluator's
    rounding, as in a run); the continuous k and c are not rounded."""
    p = tmdopt.Problem.from_toml(repo / "configs" / "bridge-placement.toml")
    assert p.variable_types == ["continuous", "continuous", "categorical"]
    assert p.variable_names[2] == "tmd[0].node"
    opt = tmdopt.Optimizer("cma-es", p, seed=1, budget={"max_evaluations": 12})
    seen = 0
    while opt.stop is None:
        X = opt.ask()
        assert (X[:, 2] == np.round(X[:, 2])).all(), X
        assert (X[:, 0] != np.round(X[:, 0])).any()
        seen += len(X)
        opt.tell(X, p.evaluate(X))
    assert seen == 12


def test_a_constrained_cost_asked_and_told_equals_minimize():
    """A cost with constraints through ask-tell (costs and G told) gives minimize's
    result bit for bit, and best is the best feasible point told."""
    def fg(X):
        X = np.atleast_2d(X)
        return (X * X).sum(axis=1), np.stack([X[:, 0] + 1.0, X[:, 1]], axis=1)

    def f(x):
        c, g = fg(x)
        return [c[0], *g[0]]

    r = tmdopt.minimize(f, bounds=[(-5, 5)] * 3, optimizer="de", n_constraints=2,
                        budget=900, seed=2)
    opt = tmdopt.Optimizer("de", [(-5, 5)] * 3, seed=2, budget=900, n_constraints=2)
    while opt.stop is None:
        X = opt.ask()
        c, g = fg(X)
        opt.tell(X, c, g)
    a = opt.result()
    same(a, r)
    assert a.feasible is True and opt.best[1] == r.cost
    with pytest.raises(ValueError, match="2 constraints"):
        o = tmdopt.Optimizer("de", [(-5, 5)] * 3, seed=2, budget=900, n_constraints=2)
        X = o.ask()
        o.tell(X, fg(X)[0])
