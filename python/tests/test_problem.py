"""tmdopt.Problem: the catalogue, evaluation bit for bit the CLI's `evaluate`, BBOB
values equal to COCO's, shapes and errors worded as the CLI words them."""

import math
import pathlib

import numpy as np
import pytest

import tmdopt
from conftest import write_points

SECTIONS = {
    "bridge-tmd": {},
    "bbob-f8": {"dim": 5, "instance": 3},
    "f9": {"dim": 6},
}


def test_catalogue_lists_what_the_cli_lists(cli):
    text = cli("list")[1]
    optimizers = text.split("problems:")[0]
    for o in tmdopt.optimizers():
        assert f"  {o['name']} " in optimizers
        assert set(o) == {"name", "aliases", "summary", "checkpoints", "multi_objective"}
        assert o["checkpoints"] is True
        assert o["multi_objective"] == (o["name"] == "nsga2")
    names = [p["name"] for p in tmdopt.problems()]
    assert {"bridge-tmd", "building-tmd", "sdof-tmd", "f9", "zdt1"} <= set(names)
    for n in names:
        assert f"  {n} " in text.split("problems:")[1]


def random_points(p, n, seed=0):
    lo, hi = p.bounds
    return lo + (hi - lo) * np.random.default_rng(seed).random((n, p.dim))


def toml_value(v):
    if isinstance(v, str):
        return f'"{v}"'
    return repr(v)


@pytest.mark.parametrize("name", list(SECTIONS))
def test_evaluate_equals_the_cli_bit_for_bit(name, cli, tmp_path):
    params = SECTIONS[name]
    p = tmdopt.Problem(name, **params)
    X = random_points(p, 12)
    cfg = tmp_path / "run.toml"
    body = "".join(f"{k} = {toml_value(v)}\n" for k, v in params.items())
    cfg.write_text(f'[problem]\nname = "{name}"\n{body}')
    pts = tmp_path / "points.csv"
    write_points(pts, X)
    lines = cli("evaluate", "--config", cfg, "--points", pts)[1].split()
    expected = np.array([float(s) for s in lines])
    got = p.evaluate(X)
    assert got.shape == (12,)
    assert got.tobytes() == expected.tobytes()
    # One point as (dim,): a float, the same bits.
    assert p.evaluate(X[3]) == expected[3]


def test_a_building_evaluates_as_the_cli(cli, repo, tmp_path):
    p = tmdopt.Problem.from_toml(repo / "configs" / "building-sadek10.toml")
    assert (p.name, p.dim) == ("building-tmd", 2)
    X = random_points(p, 6, seed=4)
    pts = tmp_path / "points.csv"
    write_points(pts, X)
    out = cli("evaluate", "--config", "configs/building-sadek10.toml", "--points", pts)[1]
    assert p.evaluate(X).tobytes() == np.array([float(s) for s in out.split()]).tobytes()


def test_details_are_the_cli_metrics(cli_json, tmp_path):
    p = tmdopt.Problem("bridge-tmd")
    X = random_points(p, 2, seed=9)
    pts = tmp_path / "points.csv"
    write_points(pts, X)
    cfg = tmp_path / "run.toml"
    cfg.write_text('[problem]\nname = "bridge-tmd"\n')
    report = cli_json("evaluate", "--config", cfg, "--points", pts)
    for x, m in zip(X, report["metrics"]):
        assert p.details(x) == m
    assert "daf" in report["metrics"][0]


def test_bbob_equals_coco():
    cocoex = pytest.importorskip("cocoex", reason="cocoex (coco-experiment) not installed")
    suite = cocoex.Suite("bbob", "", "")
    rng = np.random.default_rng(3)
    checked = 0
    for fid, dim, inst in [(1, 2, 1), (8, 10, 3), (15, 5, 2), (24, 20, 5)]:
        coco = suite.get_problem_by_function_dimension_instance(fid, dim, inst)
        ours = tmdopt.Problem(f"bbob-f{fid}", dim=dim, instance=inst)
        X = rng.uniform(-5, 5, (20, dim))
        mine = ours.evaluate(X)
        theirs = np.array([coco(x) for x in X])
        # COCO computes in the same order of operations; 1e-12 relative leaves room for
        # a different libm only (a wrong rotation or shift is off by O(1)).
        np.testing.assert_allclose(mine, theirs, rtol=1e-12, atol=0)
        np.testing.assert_array_equal(ours.bounds[0], coco.lower_bounds)
        np.testing.assert_array_equal(ours.bounds[1], coco.upper_bounds)
        checked += 1
    assert checked == 4


def test_attributes():
    p = tmdopt.Problem("bbob-f8", dim=4, instance=2)
    lo, hi = p.bounds
    assert lo.dtype == np.float64 and lo.shape == (4,) and (hi > lo).all()
    assert (p.dim, p.n_objectives, p.n_constraints) == (4, 1, 0)
    assert p.variable_names == ["x[0]", "x[1]", "x[2]", "x[3]"]
    assert math.isfinite(p.known_optimum)
    assert p.params == {"name": "bbob-f8", "dim": 4, "instance": 2}
    b = tmdopt.Problem("bridge-tmd")
    assert b.variable_names == ["tmd[0].k", "tmd[0].c"] and b.known_optimum is None


def test_the_rw_suite_builds_and_its_best_known_designs_cost_their_values():
    suite = tmdopt.suite("rw")
    assert len(suite) == 13 and suite[0]["name"] == "rw-road-s1"
    assert [m["ioh_id"] for m in suite] == list(range(1150, 1163))
    names = {m["name"] for m in tmdopt.problems()}
    for m in suite:
        assert m["name"] in names
        assert m["best_known"] > 0 and m["config"] == "configs/rw/" + m["name"][3:] + ".toml"
    # The cheap members (milliseconds an evaluation) give their best-known values back.
    for m in suite:
        if m["name"].startswith("rw-rail"):
            continue
        p = tmdopt.Problem(m["name"])
        assert p.best_known == m["best_known"] and p.known_optimum is None
        assert p.dim == len(m["x"])
        assert math.isclose(float(p.evaluate(np.array(m["x"]))), m["best_known"], rel_tol=1e-9)
    with pytest.raises(ValueError, match="unknown suite"):
        tmdopt.suite("cec2020")


def test_multi_objective_values_and_from_toml(repo):
    p = tmdopt.Problem.from_toml(repo / "configs" / "paper-pareto.toml")
    assert (p.n_objectives, p.seed) == (3, 1)
    X = random_points(p, 4)
    F = p.evaluate(X)
    assert F.shape == (4, 3)
    F2, G = p.evaluate(X, return_constraints=True)
    assert F2.tobytes() == F.tobytes() and G.shape == (4, p.n_constraints)
    z = tmdopt.Problem("zdt1", dim=5)
    Z = z.evaluate(np.full((2, 5), 0.0))
    np.testing.assert_array_equal(Z, [[0.0, 1.0], [0.0, 1.0]])  # ZDT1 at x = 0: f = (0, g·1)


def test_errors_are_the_cli_messages():
    with pytest.raises(ValueError, match=r'problem.name: unknown problem "nope"'):
        tmdopt.Problem("nope")
    with pytest.raises(ValueError, match=r"problem.dim"):
        tmdopt.Problem("f9", dim=0)
    with pytest.raises(ValueError, match=r"problem.bridge"):
        tmdopt.Problem("bridge-tmd", bridge={"span": "long"})
    p = tmdopt.Problem("bridge-tmd")
    lo, hi = p.bounds
    X = np.stack([lo, hi, hi])
    X[2, 1] = hi[1] * 2
    with pytest.raises(ValueError, match=r"X\[2, 1\] \(tmd\[0\]\.c\): 600000 is outside the bounds \[0, 300000\]"):
        p.evaluate(X)
    with pytest.raises(ValueError, match=r"expected shape \(n, 2\) or \(2,\), got \[3\]"):
        p.evaluate([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="not an array of numbers"):
        p.evaluate([["a", "b"]])
    with pytest.raises(ValueError, match="on_error"):
        p.evaluate(lo, on_error="ignore")
    with pytest.raises(ValueError, match="not a config value"):
        tmdopt.Problem("f9", dim=object())


def test_a_problem_pickles_to_the_same_bits():
    import pickle

    p = tmdopt.Problem("bridge-tmd", scenario=2, seed=4)
    q = pickle.loads(pickle.dumps(p))
    assert (q.name, q.seed, q.params) == (p.name, p.seed, p.params)
    X = random_points(p, 5, seed=1)
    assert q.evaluate(X).tobytes() == p.evaluate(X).tobytes()
