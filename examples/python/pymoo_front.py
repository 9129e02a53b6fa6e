"""pymoo's NSGA-II on the bridge TMD mass–response front.

The paper bridge (docs/MODEL.md, scenario 1: one TMD at midspan) with two objectives:
the total TMD mass (kg) against the dynamic midspan deflection d_max (mm). The design
variables are the TMD mass (kg, between 0.5 % and 10 % of the bridge's mass), its
frequency ratio and its damping ratio. ``tmdopt.pymoo.Problem`` hands pymoo the box and
evaluates each population in one parallel call of ``Problem.evaluate``.

    python examples/python/pymoo_front.py
"""

import time

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.indicators.hv import HV
from pymoo.optimize import minimize

import tmdopt
import tmdopt.pymoo


def main():
    p = tmdopt.Problem(
        "bridge-tmd",
        scenario=1,
        objectives=["tmd-mass", "dynamic-max"],
        mass_bounds=[0.005, 0.10],
    )
    print(p)
    lo, hi = p.bounds
    for name, unit, a, b in zip(p.variable_names, p.variable_units, lo, hi):
        print(f"  {name:12s} [{a:.4g}, {b:.4g}] {unit}")

    start = time.perf_counter()
    res = minimize(tmdopt.pymoo.Problem(p), NSGA2(pop_size=24), ("n_gen", 10), seed=1, verbose=False)
    wall = time.perf_counter() - start

    F = np.atleast_2d(res.F)
    X = np.atleast_2d(res.X)
    order = np.argsort(F[:, 0])
    print(f"\npymoo NSGA-II, population 24, 10 generations "
          f"({res.algorithm.evaluator.n_eval} evaluations, {wall:.2f} s): {len(F)} points\n")
    header = f"{'TMD mass (kg)':>14} {'d_max (mm)':>11} {'f ratio':>8} {'zeta':>7}"
    print(header)
    print("-" * len(header))
    for i in order:
        print(f"{F[i, 0]:14.1f} {F[i, 1]:11.4f} {X[i, 1]:8.4f} {X[i, 2]:7.4f}")

    # The two ends of the front as a designer builds them: for a problem with several
    # objectives, `details` gives each TMD's mass (kg), stiffness (N/m) and damping
    # (N s/m) of the design.
    for label, i in (("lightest", order[0]), ("heaviest", order[-1])):
        d = p.details(np.clip(X[i], lo, hi))
        print(
            f"{label:>9}: m = {d['tmd[0].mass_kg']:.1f} kg, k = {d['tmd[0].k_n_m']:.4g} N/m, "
            f"c = {d['tmd[0].c_ns_m']:.4g} N s/m -> d_max {F[i, 1]:.4f} mm"
        )

    # tmdopt's own NSGA-II at the same budget; both fronts' hypervolume with the same
    # reference point (the upper mass bound in kg, 0.7 mm).
    ref = [float(hi[0]), 0.7]
    r = tmdopt.minimize(p, optimizer="nsga2", options={"population": 24}, budget=240, seed=1,
                        reference_point=ref)
    print(f"\nhypervolume (kg mm) with reference ({ref[0]:.0f} kg, {ref[1]} mm):")
    print(f"  pymoo NSGA-II: {HV(ref_point=np.array(ref))(F):8.1f}  ({len(F)} points)")
    print(f"  tmdopt nsga2 : {r.hypervolume:8.1f}  ({len(r.front['f'])} points, {r.wall_s:.2f} s)")


if __name__ == "__main__":
    main()
