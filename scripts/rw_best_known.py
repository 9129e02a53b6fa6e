#!/usr/bin/env python3
"""Regenerates problems/src/rw/best_known.json: the best-known value of every member of
the tmdopt-rw suite, from the long runs of configs/rw/<name>.toml.

Each config runs with the seeds its header names (0, 1, 2; 0, 1 for the railway members,
whose evaluations cost 0.1 s); the lowest feasible cost is kept with its design, seed and
evaluations. Usage, from the repository's root after `cargo build --release`:

    python3 scripts/rw_best_known.py [--only rw-road-s1 ...] [--tmdopt target/release/tmdopt]

Members not run keep their recorded values. The rw tests then check that every recorded
design costs its value.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TABLE = os.path.join(ROOT, "problems", "src", "rw", "best_known.json")


def seeds_of(text):
    m = re.search(r"with seeds ([0-9, ]+);", text)
    return [int(s) for s in re.findall(r"\d+", m.group(1))] if m else [0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="*", default=None)
    ap.add_argument("--tmdopt", default=os.path.join(ROOT, "target", "release", "tmdopt"))
    args = ap.parse_args()
    table = json.load(open(TABLE)) if os.path.exists(TABLE) else {}
    configs = sorted(f for f in os.listdir(os.path.join(ROOT, "configs", "rw")) if f.endswith(".toml"))
    for f in configs:
        name = "rw-" + f[:-5]
        if args.only and name not in args.only:
            continue
        rel = "configs/rw/" + f
        text = open(os.path.join(ROOT, rel)).read()
        best = None
        for seed in seeds_of(text):
            t0 = time.time()
            out = subprocess.run([args.tmdopt, "run", "--config", rel, "--seed", str(seed), "--json", "-q"],
                                 cwd=ROOT, capture_output=True, text=True)
            if out.returncode != 0:
                sys.exit(f"{rel} seed {seed}: {out.stderr.strip()}")
            r = json.loads(out.stdout)
            cost = r["best_cost"]
            print(f"{name} seed {seed}: {cost} ({r['evaluations']} evaluations, {time.time() - t0:.0f} s)", flush=True)
            if cost is not None and r.get("feasible", True) and (best is None or cost < best["value"]):
                best = {"value": cost, "x": r["best_x"], "config": rel, "optimizer": r["optimizer"]["name"]
                        if isinstance(r["optimizer"], dict) else str(r["optimizer"]),
                        "seed": seed, "evaluations": r["evaluations"]}
        if best is None:
            sys.exit(f"{name}: no feasible run")
        table[name] = best
        with open(TABLE + ".tmp", "w") as fh:
            json.dump(table, fh, indent=1, sort_keys=True)
            fh.write("\n")
        os.replace(TABLE + ".tmp", TABLE)


if __name__ == "__main__":
    main()
