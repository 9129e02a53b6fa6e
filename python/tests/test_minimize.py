"""tmdopt.minimize: on a Problem it is `tmdopt run` bit for bit; on a Python callable it
solves what it should; checkpoints resume to the uninterrupted result; errors are
Python exceptions with the CLI's words."""

import json

import numpy as np
import pytest

import tmdopt


def rosenbrock(x):
    x = np.asarray(x)
    return float(np.sum(100.0 * (x[1:] - x[:-1] ** 2) ** 2 + (1.0 - x[:-1]) ** 2))


def run_config(tmp_path, text):
    cfg = tmp_path / "run.toml"
    cfg.write_text(text)
    return cfg


CASES = {
    "lshade-f9": ('[problem]\nname = "f9"\ndim = 5\n', "lshade", {"population_factor": 18}, 4000, 3),
    "cma-es-bridge": ('[problem]\nname = "bridge-tmd"\n', "cma-es", {}, 120, 1),
    "de-building": (None, "de", {"population": 12}, 96, 0),
    "nsga2-zdt1": ('[problem]\nname = "zdt1"\ndim = 6\n', "nsga2", {"population": 20}, 400, 5),
}


def toml_table(d):
    return "".join(f"{k} = {json.dumps(v)}\n" for k, v in d.items())


@pytest.mark.parametrize("case", list(CASES))
def test_minimize_on_a_problem_is_tmdopt_run(case, cli_json, repo, tmp_path):
    problem, opt, options, budget, seed = CASES[case]
    if problem is None:
        p = tmdopt.Problem.from_toml(repo / "configs" / "building-sadek10.toml")
        problem = (repo / "configs" / "building-sadek10.toml").read_text().split("[optimizer]")[0]
        problem = problem.replace("seed = 0\n", "")
    else:
        p = None
    text = f"seed = {seed}\n{problem}\n[optimizer]\nname = \"{opt}\"\n{toml_table(options)}\n[budget]\nmax_evaluations = {budget}\n"
    cfg = run_config(tmp_path, text)
    expected = cli_json("run", "--config", cfg)
    if p is None:
        p = tmdopt.Problem.from_toml(cfg)
    r = tmdopt.minimize(p, optimizer=opt, budget=budget, seed=seed, options=options)
    assert r.evaluations == expected["evaluations"] and r.iterations == expected["iterations"]
    assert r.termination == expected["termination"]
    if p.n_objectives == 1:
        assert r.x.tobytes() == np.array(expected["best_x"]).tobytes()
        assert r.cost == expected["best_cost"]
        assert r.trace[:, 1].tolist() == [t["best_cost"] for t in expected["trace"]]
    else:
        assert r.front["f"].tolist() == [pt["objectives"] for pt in expected["front"]]
        assert r.hypervolume == expected["hypervolume"]
    # The report is the CLI's document (its wall time aside).
    for k in ("best_cost", "evaluations", "problem", "optimizer", "seed"):
        if k in expected:
            assert r.report[k] == expected[k]


def test_a_callable_is_solved_by_cma_es_and_lshade():
    b = [(-2.0, 2.0)] * 4
    r = tmdopt.minimize(rosenbrock, bounds=b, optimizer="cma-es", budget=6000, seed=1)
    assert r.cost < 1e-10 and np.allclose(r.x, 1.0, atol=1e-4)
    r = tmdopt.minimize(rosenbrock, bounds=b, optimizer="lshade", budget=20000, seed=1)
    assert r.cost < 1e-6
    assert r.termination == "max-evaluations" and r.evaluations == 20000


def test_a_batch_callable_is_called_once_per_population_with_the_same_result():
    calls = []

    def batch(X):
        calls.append(X.shape)
        return np.array([rosenbrock(x) for x in X])

    b = (np.full(3, -2.0), np.full(3, 2.0))
    one = tmdopt.minimize(rosenbrock, bounds=b, optimizer="de", budget=600, seed=4, options={"population": 30})
    many = tmdopt.minimize(batch, bounds=b, optimizer="de", budget=600, seed=4, options={"population": 30}, batch=True)
    assert one.x.tobytes() == many.x.tobytes() and one.cost == many.cost
    assert len(calls) == 20 and set(calls) == {(30, 3)}


def test_a_two_objective_callable_with_nsga2():
    def schaffer(x):
        return [float(x[0] ** 2), float((x[0] - 2.0) ** 2)]

    r = tmdopt.minimize(schaffer, bounds=[(-5, 5)], optimizer="nsga2", n_objectives=2, budget=2000,
                        options={"population": 40}, reference_point=[5.0, 5.0])
    f = r.front["f"]
    assert f.shape[1] == 2 and len(f) >= 20
    # The Pareto set of Schaffer's N1 is 0 <= x <= 2: every front point lies on it.
    assert (r.front["x"] >= -1e-6).all() and (r.front["x"] <= 2 + 1e-6).all()
    # The exact front f2 = (sqrt(f1) - 2)^2, f1 in [0, 4], dominates 5·5 - 8/3 - 0 = 67/3
    # of the box to (5, 5); 40 points cover it to within 1%.
    exact = 67.0 / 3.0
    assert 0.99 * exact < r.hypervolume <= exact


def test_checkpoint_and_resume_give_the_uninterrupted_result(tmp_path):
    b = [(-2.0, 2.0)] * 3
    full = tmdopt.minimize(rosenbrock, bounds=b, optimizer="lshade", budget=3000, seed=2)
    ck = tmp_path / "run.ck"
    tmdopt.minimize(rosenbrock, bounds=b, optimizer="lshade", budget=1500, seed=2, checkpoint=ck,
                    checkpoint_every=3)
    # A checkpoint of the shorter run is no checkpoint of this one: its budget differs.
    with pytest.raises(ValueError, match="written for another config or seed"):
        tmdopt.minimize(rosenbrock, bounds=b, optimizer="lshade", budget=3000, seed=2, resume=ck)
    ck2 = tmp_path / "run2.ck"
    with pytest.raises(tmdopt.EvaluationError):
        # Stops part-way (the function fails after 1000 calls), leaving a checkpoint.
        n = [0]

        def failing(x):
            n[0] += 1
            if n[0] > 1000:
                raise RuntimeError("node lost")
            return rosenbrock(x)

        failing.__name__ = "rosenbrock"
        tmdopt.minimize(failing, bounds=b, optimizer="lshade", budget=3000, seed=2, checkpoint=ck2,
                        checkpoint_every=2)
    assert ck2.exists()
    rosenbrock.__name__ = "rosenbrock"
    resumed = tmdopt.minimize(rosenbrock, bounds=b, optimizer="lshade", budget=3000, seed=2, resume=ck2)
    assert resumed.x.tobytes() == full.x.tobytes() and resumed.cost == full.cost
    assert resumed.evaluations == full.evaluations and resumed.trace.tobytes() == full.trace.tobytes()


def test_a_raising_callable_gives_evaluation_error_with_the_partial_result():
    def bad(x):
        if x[0] > 1.0:
            raise ZeroDivisionError("model diverged")
        return float(x @ x)

    with pytest.raises(tmdopt.EvaluationError, match=r"evaluation \d+ failed: fun raised ZeroDivisionError: model diverged") as e:
        tmdopt.minimize(bad, bounds=[(-2, 2)] * 2, optimizer="random", budget=500, seed=0)
    assert isinstance(e.value.__cause__, ZeroDivisionError)
    assert isinstance(e.value.result, tmdopt.Result) and 0 < e.value.result.evaluations < 500


def test_errors_are_the_cli_messages():
    with pytest.raises(ValueError, match=r'optimizer.name: unknown optimiser "nope"'):
        tmdopt.minimize(rosenbrock, bounds=[(0, 1)] * 2, optimizer="nope")
    with pytest.raises(ValueError, match=r"optimizer.population"):
        tmdopt.minimize(rosenbrock, bounds=[(0, 1)] * 2, optimizer="de", options={"population": 5000}, budget=100)
    with pytest.raises(ValueError, match=r"bounds\[1\]: .*min 3 > max 1"):
        tmdopt.minimize(rosenbrock, bounds=[(0, 1), (3, 1)])
    with pytest.raises(ValueError, match="a callable needs bounds"):
        tmdopt.minimize(rosenbrock)
    with pytest.raises(ValueError, match="budget.max_evaluations"):
        tmdopt.minimize(rosenbrock, bounds=[(0, 1)] * 2, budget=0)
    with pytest.raises(ValueError, match="budget: unknown field `max_evals`"):
        tmdopt.minimize(rosenbrock, bounds=[(0, 1)] * 2, budget={"max_evals": 3})
    with pytest.raises(tmdopt.EvaluationError, match="pass n_objectives"):
        tmdopt.minimize(lambda x: [1.0, 2.0], bounds=[(0, 1)] * 2, budget=50)
    with pytest.raises(ValueError, match="nsga2"):
        tmdopt.minimize(lambda x: [1.0, 2.0], bounds=[(0, 1)] * 2, budget=50, n_objectives=2)
    p = tmdopt.Problem("f9", dim=2)
    with pytest.raises(ValueError, match="own bounds"):
        tmdopt.minimize(p, bounds=[(0, 1)] * 2)


def test_ioh_logs_from_python(tmp_path):
    p = tmdopt.Problem("bbob-f8", dim=3, instance=1)
    tmdopt.minimize(p, optimizer="cma-es", budget=300, seed=1, ioh=tmp_path / "ioh")
    files = sorted(x.name for x in (tmp_path / "ioh").rglob("*") if x.is_file())
    assert any(f.endswith(".json") for f in files) and any(f.endswith(".dat") for f in files)


def test_coco_data_from_python_are_the_clis(tmp_path, cli):
    """`minimize(Problem, coco=DIR)` writes the files `tmdopt run --coco` writes for the
    same config and seed, byte for byte (the .info's comment names the same version and
    parameters)."""
    cfg = run_config(
        tmp_path,
        'seed = 4\n[problem]\nname = "bbob-f8"\ndim = 3\ninstance = 2\n'
        '[optimizer]\nname = "cma-es"\n[budget]\nmax_evaluations = 600\n',
    )
    cli("run", "--config", cfg, "--coco", tmp_path / "cli")
    p = tmdopt.Problem("bbob-f8", dim=3, instance=2)
    tmdopt.minimize(p, optimizer="cma-es", budget=600, seed=4, coco=tmp_path / "py")
    files = sorted(x.relative_to(tmp_path / "cli") for x in (tmp_path / "cli").rglob("*") if x.is_file())
    assert len(files) == 6  # .info, .dat, .tdat, .rdat, .mdat and the index
    for f in files:
        if f.name == "tmdopt-coco.json":
            continue
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    with pytest.raises(ValueError, match="coco: .*no known optimum"):
        tmdopt.minimize(tmdopt.Problem("sdof-tmd"), optimizer="random", budget=100, coco=tmp_path / "x")
    with pytest.raises(ValueError, match="coco: COCO's data are of a catalogue problem"):
        tmdopt.minimize(rosenbrock, bounds=[(-2, 2)] * 2, budget=100, coco=tmp_path / "x")


def test_ctrl_c_inside_the_objective_leaves_a_checkpoint_that_resumes(tmp_path):
    ck = tmp_path / "run.ck"
    calls = [0]

    def f(x):
        calls[0] += 1
        if calls[0] == 250:
            raise KeyboardInterrupt
        return float(x @ x)

    with pytest.raises(KeyboardInterrupt):
        tmdopt.minimize(f, bounds=[(-1, 1)] * 3, optimizer="lshade", budget=600, seed=3, checkpoint=ck,
                        checkpoint_every=1000)
    assert ck.exists()
    calls[0] = -10**9
    full = tmdopt.minimize(f, bounds=[(-1, 1)] * 3, optimizer="lshade", budget=600, seed=3)
    resumed = tmdopt.minimize(f, bounds=[(-1, 1)] * 3, optimizer="lshade", budget=600, seed=3, resume=ck)
    assert resumed.x.tobytes() == full.x.tobytes() and resumed.trace.tobytes() == full.trace.tobytes()


def test_bounds_forms():
    lo, hi = np.zeros(3), np.full(3, 2.0)
    a = tmdopt.minimize(rosenbrock, bounds=[(0, 2)] * 3, optimizer="random", budget=50)
    b = tmdopt.minimize(rosenbrock, bounds=(lo, hi), optimizer="random", budget=50)
    c = tmdopt.minimize(rosenbrock, bounds=(lo.tolist(), hi.tolist()), optimizer="random", budget=50)
    assert a.x.tobytes() == b.x.tobytes() == c.x.tobytes()
    with pytest.raises(ValueError, match="reads as two"):
        tmdopt.minimize(rosenbrock, bounds=([0, 1], [2, 3]))


def test_a_constrained_two_objective_callable():
    # Schaffer's N1 with g = x - 1 <= 0: the constrained Pareto set is 0 <= x <= 1.
    def f(x):
        return [float(x[0] ** 2), float((x[0] - 2.0) ** 2), float(x[0] - 1.0)]

    r = tmdopt.minimize(f, bounds=[(-5, 5)], optimizer="nsga2", n_objectives=2, n_constraints=1,
                        budget=2000, options={"population": 40})
    x = r.front["x"][:, 0]
    assert len(x) >= 15 and (x >= -1e-6).all() and (x <= 1.0 + 1e-12).all()
    assert (r.front["violation"] == 0).all()
    with pytest.raises(tmdopt.EvaluationError, match=r"3 numbers \(2 objectives, then 1 constraints"):
        tmdopt.minimize(lambda x: [1.0, 2.0], bounds=[(0, 1)], optimizer="nsga2", n_objectives=2,
                        n_constraints=1, budget=100)


def test_a_constrained_cost():
    """One cost with constraints: the sphere with x0 + 1 <= 0 and x1 <= 0 (pycma's
    ConstrainedFitnessAL example), optimum (-1, 0, 0) with f = 1. CMA-ES's augmented
    Lagrangian and L-SHADE's feasibility rules end feasible within 1e-6 (measured in
    Rust's tests: 1e-8 and 1e-15 at 6000 evaluations); the result says so; Nelder-Mead
    is refused."""
    def f(x):
        return [float(x @ x), float(x[0] + 1.0), float(x[1])]

    for optimizer in ["cma-es", "lshade"]:
        r = tmdopt.minimize(f, bounds=[(-5, 5)] * 3, optimizer=optimizer, n_constraints=2,
                            budget=6000, seed=3)
        assert r.feasible is True and r.max_violation == 0.0, optimizer
        assert 1.0 <= r.cost < 1.0 + 1e-6, (optimizer, r.cost)
        assert r.constraints.shape == (2,) and r.constraints[0] <= 0.0
    with pytest.raises(ValueError, match="nelder-mead does not handle constraints"):
        tmdopt.minimize(f, bounds=[(-5, 5)] * 3, optimizer="nelder-mead", n_constraints=2,
                        budget=100)
    plain = tmdopt.minimize(lambda x: float(x @ x), bounds=[(-5, 5)] * 3, budget=100)
    assert plain.feasible is None and plain.constraints is None
