"""Shared fixtures: the repository, the CLI binary the package is checked against, and
temporary configs.

The CLI is `target/release/tmdopt` of the same checkout (`.ci/run` builds it before the
Python tests), or `$TMDOPT_BIN`.
"""

import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def cli_path() -> pathlib.Path:
    return pathlib.Path(os.environ.get("TMDOPT_BIN", REPO / "target" / "release" / "tmdopt"))


@pytest.fixture(scope="session")
def repo() -> pathlib.Path:
    return REPO


@pytest.fixture(scope="session")
def cli():
    """`cli(*args)` → (exit code, stdout, stderr) of the tmdopt binary, run in the repo."""
    path = cli_path()
    if not path.exists():
        pytest.fail(f"{path} not found: build it with `cargo build --release` or set TMDOPT_BIN")

    def run(*args, check=True):
        p = subprocess.run([str(path), *map(str, args)], cwd=REPO, capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"tmdopt {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
        return p.returncode, p.stdout, p.stderr

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    def run(*args):
        return json.loads(cli(*args, "--json")[1])

    return run


def write_points(path: pathlib.Path, X) -> None:
    # repr of a float reads back to the same float: the CLI sees the same bits.
    path.write_text("".join(",".join(repr(float(v)) for v in row) + "\n" for row in X))
