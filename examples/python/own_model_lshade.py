"""Your own structural model in Python, optimised with tmdopt's L-SHADE.

A two-storey shear building with one tuned mass damper (TMD) on the top floor, under a
harmonic ground acceleration a_g(t) = A cos(w t). The model is written here with numpy,
not taken from tmdopt's catalogue: tmdopt only sees a Python function of two design
variables,

    x = (f, zeta_d):  f = w_d / w_1, the TMD's frequency over the building's first
                      natural frequency, and zeta_d, the TMD's damping ratio,

with the TMD's mass fixed at mu = 2 % of the first mode's modal mass. The cost is the
peak steady-state displacement of the top floor relative to the ground over a band of
excitation frequencies (mm per m/s^2 of ground acceleration).

Units: SI throughout: kg, N/m, N s/m, rad/s, m, m/s^2 (displacements printed in mm).

The run writes a checkpoint every 5 iterations. A Ctrl-C (here: the objective raising
KeyboardInterrupt at evaluation 250, which is what Python does on Ctrl-C during the
objective) stops it with the last checkpoint on disk, and ``resume=`` continues from the
file to exactly the result of the uninterrupted run.
Den Hartog's closed-form tuning is printed as a sanity check.

    python examples/python/own_model_lshade.py
"""

import os
import shutil
import tempfile
import time

import numpy as np

import tmdopt

# --- The building (SI units) ------------------------------------------------------------
M_FLOOR = np.array([2.0e5, 2.0e5])  # floor masses, kg (storeys 1 and 2)
K_STOREY = np.array([8.0e7, 8.0e7])  # storey (inter-floor) stiffnesses, N/m
ZETA_S = 0.01  # structural damping ratio, both modes (Rayleigh), -
MU = 0.02  # TMD mass / first modal mass (mode shape 1 at the top floor), -

M_s = np.diag(M_FLOOR)
K_s = np.array(
    [
        [K_STOREY[0] + K_STOREY[1], -K_STOREY[1]],
        [-K_STOREY[1], K_STOREY[1]],
    ]
)
# Natural frequencies (rad/s) and mode shapes of the bare building: K phi = w^2 M phi.
w2, phi = np.linalg.eig(np.linalg.solve(M_s, K_s))
order = np.argsort(w2)
W = np.sqrt(w2[order])  # rad/s
phi = phi[:, order] / phi[-1, order]  # each mode shape 1 at the top floor
W1 = W[0]
MODAL_MASS_1 = phi[:, 0] @ M_s @ phi[:, 0]  # kg (mode 1, unit top-floor amplitude)
M_TMD = MU * MODAL_MASS_1  # kg
# Rayleigh damping C = a M + b K with ZETA_S in both modes.
a_r, b_r = np.linalg.solve([[1 / (2 * W[0]), W[0] / 2], [1 / (2 * W[1]), W[1] / 2]], [ZETA_S, ZETA_S])
C_s = a_r * M_s + b_r * K_s  # N s/m

# Excitation band: 0.5 w_1 to 3 w_1 (covers both modes), log-spaced, fine enough to
# resolve the damped peaks (about 45 points across the half-power band of a 1 % peak).
OMEGA = W1 * np.geomspace(0.5, 3.0, 4000)  # rad/s
A_G = 1.0  # ground-acceleration amplitude, m/s^2


def frequency_response(x, omega=OMEGA):
    """Steady-state displacements (m, relative to the ground) of floor 1, floor 2 and the
    TMD for a_g = A_G cos(w t): complex amplitudes, shape (len(omega), 3).

    Equations of motion (u relative to the ground): M u'' + C u' + K u = -M r a_g, with
    r = (1, 1, 1); for u = U e^{i w t}: (K - w^2 M + i w C) U = -M r A_G, solved for
    every frequency at once (a stack of 3x3 complex systems)."""
    f, zeta_d = x
    w_d = f * W1  # TMD natural frequency, rad/s
    k_d = M_TMD * w_d**2  # TMD stiffness, N/m
    c_d = 2.0 * zeta_d * M_TMD * w_d  # TMD damping, N s/m
    M = np.diag([M_FLOOR[0], M_FLOOR[1], M_TMD])
    K = np.zeros((3, 3))
    C = np.zeros((3, 3))
    K[:2, :2] = K_s
    C[:2, :2] = C_s
    # The TMD spring and dashpot between the top floor (dof 1) and the TMD (dof 2).
    for mat, v in ((K, k_d), (C, c_d)):
        mat[1, 1] += v
        mat[1, 2] -= v
        mat[2, 1] -= v
        mat[2, 2] += v
    Z = K[None] - omega[:, None, None] ** 2 * M[None] + 1j * omega[:, None, None] * C[None]
    rhs = np.broadcast_to(-M @ np.ones(3) * A_G, (len(omega), 3))[..., None]
    return np.linalg.solve(Z, rhs)[..., 0]


def peak_top_displacement(x):
    """The cost: peak |U_top| over the band, in mm (per m/s^2 of ground acceleration)."""
    return 1e3 * np.abs(frequency_response(x)[:, 1]).max()


# A simulated Ctrl-C: the objective raises KeyboardInterrupt at evaluation STOP_AT.
STOP_AT = None
calls = 0


def objective(x):
    global calls
    calls += 1
    if STOP_AT is not None and calls == STOP_AT:
        raise KeyboardInterrupt
    return peak_top_displacement(x)


def main():
    global STOP_AT, calls
    print(f"building: f_1 = {W[0] / (2 * np.pi):.3f} Hz, f_2 = {W[1] / (2 * np.pi):.3f} Hz, "
          f"first modal mass {MODAL_MASS_1 / 1e3:.1f} t; TMD mass {M_TMD / 1e3:.2f} t (mu = {MU})")
    # Without a TMD: the bare 2-DOF building, the same frequency response.
    Z0 = K_s[None] - OMEGA[:, None, None] ** 2 * M_s[None] + 1j * OMEGA[:, None, None] * C_s[None]
    U0 = np.linalg.solve(Z0, np.broadcast_to(-M_FLOOR * A_G, (len(OMEGA), 2))[..., None])[..., 0]
    print(f"peak top-floor displacement without TMD: {1e3 * np.abs(U0[:, 1]).max():.3f} mm per m/s^2")

    bounds = [(0.8, 1.2), (0.01, 0.30)]  # f (-), zeta_d (-)
    budget = 600
    folder = tempfile.mkdtemp(prefix="tmdopt-")
    checkpoint = os.path.join(folder, "own_model.ckpt")

    # 1. The uninterrupted run.
    calls = 0
    start = time.perf_counter()
    r = tmdopt.minimize(objective, bounds=bounds, optimizer="lshade", budget=budget, seed=7)
    wall = time.perf_counter() - start
    print(f"\nL-SHADE, {r.evaluations} evaluations, {r.iterations} iterations, {wall:.2f} s: "
          f"f = {r.x[0]:.4f}, zeta_d = {r.x[1]:.4f} -> {r.cost:.4f} mm")

    # 2. The same run, checkpointed every 5 iterations and interrupted at evaluation 250.
    STOP_AT, calls = 250, 0
    try:
        tmdopt.minimize(objective, bounds=bounds, optimizer="lshade", budget=budget, seed=7,
                        checkpoint=checkpoint, checkpoint_every=5)
        raise SystemExit("the run was not interrupted")
    except KeyboardInterrupt:
        print(f"interrupted at evaluation {calls}; checkpoint {checkpoint} "
              f"({os.path.getsize(checkpoint)} bytes)")

    # 3. Resumed from the checkpoint: the same result as the uninterrupted run.
    STOP_AT, calls = None, 0
    r2 = tmdopt.minimize(objective, bounds=bounds, optimizer="lshade", budget=budget, seed=7,
                         resume=checkpoint)
    same = (np.array_equal(r.x, r2.x) and r.cost == r2.cost and r.evaluations == r2.evaluations
            and np.array_equal(r.trace, r2.trace))
    print(f"resumed: {calls} evaluations after the checkpoint -> f = {r2.x[0]:.4f}, zeta_d = {r2.x[1]:.4f}, "
          f"{r2.cost:.4f} mm; identical to the uninterrupted run: {same}")
    assert same
    shutil.rmtree(folder)

    # Sanity: the classical tunings of the first mode as an SDOF with mass ratio MU.
    # Den Hartog (undamped main mass, harmonic force); Warburton's version for a harmonic
    # ground acceleration is closer to this case.
    den_hartog = (1 / (1 + MU), np.sqrt(3 * MU / (8 * (1 + MU) ** 3)))
    warburton = (np.sqrt(1 - MU / 2) / (1 + MU), np.sqrt(3 * MU / (8 * (1 + MU) * (1 - MU / 2))))
    print(f"\n{'design':>26} {'f':>7} {'zeta_d':>7} {'peak (mm)':>10}")
    for name, x in (("L-SHADE", r.x), ("Den Hartog (force)", den_hartog),
                    ("Warburton (ground accel.)", warburton)):
        print(f"{name:>26} {x[0]:7.4f} {x[1]:7.4f} {peak_top_displacement(np.asarray(x)):10.4f}")


if __name__ == "__main__":
    main()
