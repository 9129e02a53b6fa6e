"""COCO's experiment data: tmdopt's writer against `cocoex`'s Observer, and its aRT
against cocopp's.

The same points are fed to `cocoex.Observer("bbob")` (through cocoex's own BBOB
functions) and to `tmdopt evaluate --coco` (through tmdopt's), one run per point file,
and the two folders are compared file by file and line by line. Integers and the points'
columns must be equal as printed. The value columns are printed with 10 significant
digits; tmdopt's BBOB functions equal COCO's to 1e-12 relative (`test_bbob_equals_coco`),
so a value may differ from cocoex's by that much of |f| + |f_opt| (a gap f − f_opt near
1e-8 on a function whose f_opt is 400 carries that absolute error), plus half a unit of
the printed digit. Everything else must be equal: which evaluations are logged, in which
file, in which order.
"""

import math
import pathlib
import re

import numpy as np
import pytest

from conftest import write_points

cocoex = pytest.importorskip("cocoex", reason="cocoex (coco-experiment) not installed")

# (function, dimension, instance): returns to f1 in 2-D after other functions (a second
# data file), dimensions with and without the points' columns (below 7), f12's values
# above 1e5 (COCO's linear targets).
RUNS = [(1, 2, 1), (1, 2, 2), (8, 5, 1), (12, 3, 4), (1, 2, 3), (15, 10, 1), (24, 20, 2), (6, 2, 5)]
# A straight walk from a far point to a good one on f10 (the ellipsoid, values to 1e7):
# small steps that cross multiples of 1e5 within one log-spaced target band, which only
# COCO's linear targets log.
WALKS = [(10, 2, 1), (12, 2, 3)]


def one_plus_one_es(problem, n, rng):
    """A (1+1)-ES with the 1/5th rule: points that improve over decades, as a real run."""
    d = problem.dimension
    x = rng.uniform(-4, 4, d)
    fx = problem(x)
    sigma = 2.0
    pts = [x.copy()]
    for _ in range(n - 1):
        y = np.clip(x + sigma * rng.standard_normal(d), -5, 5)
        fy = problem(y)
        pts.append(y)
        if fy <= fx:
            x, fx = y, fy
            sigma *= 1.5
        else:
            sigma *= 1.5 ** -0.25
    return np.array(pts)


def sequences():
    rng = np.random.default_rng(2026)
    out = []
    for f, d, i in RUNS:
        suite = cocoex.Suite("bbob", "", f"function_indices:{f} dimensions:{d} instance_indices:{i}")
        p = next(iter(suite))
        out.append(((f, d, i), one_plus_one_es(p, 150 * d, rng)))
        p.free()
    for f, d, i in WALKS:
        suite = cocoex.Suite("bbob", "", f"function_indices:{f} dimensions:{d} instance_indices:{i}")
        p = next(iter(suite))
        X = one_plus_one_es(p, 400, rng)
        far = np.full(d, 5.0)
        out.append(((f, d, i), far + np.linspace(0, 1, 400)[:, None] * (X[-1] - far)))
        p.free()
    return out


def close(a: str, b: str, scale: float) -> bool:
    x, y = float(a), float(b)
    half_digit = 5e-10 * max(abs(x), abs(y))
    return abs(x - y) <= half_digit + 1e-12 * scale


def test_the_files_equal_cocoex_observers(cli, tmp_path):
    version = cli("--version")[1].split()[-1]
    info = f"tmdopt {version} evaluate"
    seqs = sequences()
    # cocoex
    obs = cocoex.Observer(
        "bbob", f'outer_folder: {tmp_path} result_folder: cocoex algorithm_name: points algorithm_info: "{info}"'
    )
    for (f, d, i), X in seqs:
        suite = cocoex.Suite("bbob", "", f"function_indices:{f} dimensions:{d} instance_indices:{i}")
        p = next(iter(suite))
        p.observe_with(obs)
        for x in X:
            p(x)
        p.free()
    del obs
    # tmdopt
    ours = tmp_path / "tmdopt"
    for k, ((f, d, i), X) in enumerate(seqs):
        cfg = tmp_path / f"c{k}.toml"
        cfg.write_text(f'[problem]\nname = "bbob-f{f}"\ndim = {d}\ninstance = {i}\n')
        pts = tmp_path / f"p{k}.csv"
        write_points(pts, X)
        cli("evaluate", "--config", cfg, "--points", pts, "--coco", ours)
    theirs = tmp_path / "cocoex"
    files = sorted(p.relative_to(theirs).as_posix() for p in theirs.rglob("*") if p.is_file())
    mine = sorted(
        p.relative_to(ours).as_posix() for p in ours.rglob("*") if p.is_file() and p.name != "tmdopt-coco.json"
    )
    assert mine == files
    assert any("-0001" in f for f in files), "the return to f1 in 2-D opens a second data file"
    differing = 0
    lines = 0
    for rel in files:
        a = (ours / rel).read_text().splitlines()
        b = (theirs / rel).read_text().splitlines()
        assert len(a) == len(b), f"{rel}: {len(a)} lines, cocoex {len(b)}"
        for n, (la, lb) in enumerate(zip(a, b), 1):
            lines += 1
            if rel.endswith(".info"):
                strip = lambda s: re.sub(r"coco_version = '[^']*'", "", s)
                assert strip(la) == strip(lb), f"{rel}:{n}\n{la}\n{lb}"
                continue
            if la.startswith("%"):
                assert la == lb, f"{rel}:{n}"
                continue
            fa, fb = la.split(" "), lb.split(" ")
            assert len(fa) == len(fb), f"{rel}:{n}\n{la}\n{lb}"
            assert fa[:2] == fb[:2], f"{rel}:{n}: evaluations\n{la}\n{lb}"
            assert fa[5:] == fb[5:], f"{rel}:{n}: the point\n{la}\n{lb}"
            fopt = float(re.search(r"Fopt \(([^)]*)\)", b[0]).group(1))
            scale = abs(float(fb[3])) + abs(fopt)
            for j in (2, 3, 4):
                assert close(fa[j], fb[j], scale), f"{rel}:{n}: column {j + 1}\n{la}\n{lb}"
            differing += la != lb
    print(f"COCO files: {len(files)} files, {lines} lines, {differing} data lines differ in a printed digit")


def test_art_equals_coccopps_and_cocopp_reads_the_bench(cli, repo, tmp_path):
    """A bench with `coco = true`: cocopp's `DataSet.detERT` on its COCO folders equals
    `ert.csv` to 1e-12 relative (the same definition on the same runs; the targets are on
    COCO's logged grid, so the printed `.dat` values decide as the exact trace does), and
    `python -m cocopp OUT/coco/*` finishes with its HTML."""
    cocopp = pytest.importorskip("cocopp", reason="cocopp not installed")
    import csv
    import subprocess
    import sys
    import warnings

    from cocopp import pproc

    out = tmp_path / "bench"
    cli("bench", "--config", repo / "configs" / "bench-coco-quick.toml", "--out", out)
    rows = list(csv.DictReader(open(out / "ert.csv")))
    worst, compared = 0.0, 0
    with warnings.catch_warnings():
        # cocopp warns that instances 1-5 are not a BBOB year's instance set.
        warnings.simplefilter("ignore")
        for alg in ["cma-es", "de", "random"]:
            for ds in pproc.DataSetList(str(out / "coco" / alg)):
                label = f"bbob-f{ds.funcId}-{ds.dim}d"
                mine = [r for r in rows if r["problem"] == label and r["optimizer"] == alg]
                assert len(mine) == 11, (label, alg)
                theirs = ds.detERT([float(r["target"]) for r in mine])
                for r, e in zip(mine, theirs):
                    a = float(r["art"]) if r["art"] else math.inf
                    assert int(r["runs"]) == ds.nbRuns()
                    if math.isinf(e) or math.isinf(a):
                        assert math.isinf(e) and math.isinf(a), (label, alg, r, e)
                    else:
                        worst = max(worst, abs(a - e) / e)
                    compared += 1
    assert compared == 3 * 12 * 11
    assert worst <= 1e-12, worst
    print(f"aRT: {compared} values compared with cocopp, worst relative difference {worst:.1e}")
    p = subprocess.run(
        [sys.executable, "-m", "cocopp", "-o", str(tmp_path / "ppdata"), *sorted(map(str, (out / "coco").iterdir()))],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert p.returncode == 0, p.stderr[-2000:]
    assert (tmp_path / "ppdata" / "index.html").exists()
