#!/usr/bin/env python3
"""Writes tests/golden/beam_law.csv: the beam law of docs/MODEL.md section 2, computed here
independently of the C++ code (plain Python floats, the formulas as written in the model).

The C++ test Golden.BeamLawMatchesTheIndependentDerivation reads the file and compares
beam_constants() and eval_beam() with it. Rerun this script only when the model itself
changes; a change of the C++ code alone must never require it.

  python3 scripts/golden_beam.py > tests/golden/beam_law.csv
"""
import math
import random

COLUMNS_IN = ["L0", "w", "h", "Y_b", "nu_b", "euler_bernoulli", "alpha0", "phi_i0", "phi_j0",
              "dx", "dy", "phi_i", "phi_j"]
COLUMNS_OUT = ["k_a", "k_s", "k_q", "eps", "theta_i", "theta_j", "U", "fx_i", "fy_i", "T_i", "T_j"]


def wrap(a):
    """The angle in (-pi, pi]."""
    while a > math.pi:
        a -= 2 * math.pi
    while a <= -math.pi:
        a += 2 * math.pi
    return a


def beam(L0, w, h, Y, nu, eb, alpha0, phi_i0, phi_j0, dx, dy, phi_i, phi_j):
    G = Y / (2 * (1 + nu))
    S = w * h                       # cross-section of a beam of width w and thickness h
    I = h * w ** 3 / 12             # its second moment of area
    Phi = 0 if eb else 12 * Y * I / (G * S * L0 ** 2)   # Timoshenko shear parameter
    k_a = Y * S / L0
    k_s = 6 * Y * I / (L0 * (1 + Phi))
    k_q = 2 * Y * I / L0
    L = math.hypot(dx, dy)
    rot = math.atan2(dy, dx) - alpha0          # rotation of the chord from its rest angle
    th_i = wrap(phi_i - phi_i0 - rot)
    th_j = wrap(phi_j - phi_j0 - rot)
    s, q = (th_i + th_j) / 2, (th_i - th_j) / 2
    U = k_a * (L - L0) ** 2 / 2 + k_s * s ** 2 + k_q * q ** 2
    # Forces and torques as minus the derivatives of U (written out by hand):
    # dU/dtheta_i = k_s s + k_q q = M_i, dU/dtheta_j = k_s s - k_q q = M_j, and the chord
    # angle enters both thetas with a minus sign, d(angle)/d(x_j) = n / L with n = (-e_y, e_x).
    M_i, M_j = k_s * s + k_q * q, k_s * s - k_q * q
    ex, ey = dx / L, dy / L
    N = k_a * (L - L0)
    V = (M_i + M_j) / L
    fx_i = N * ex + V * ey          # F_i = N e - V n
    fy_i = N * ey - V * ex
    return [k_a, k_s, k_q, (L - L0) / L0, th_i, th_j, U, fx_i, fy_i, -M_i, -M_j]


def main():
    rng = random.Random(20261217)
    print(",".join(COLUMNS_IN + COLUMNS_OUT))
    # Hand-picked states of a non-unit beam (L0 = 0.7 cm, w = 0.5 cm, h = 0.3 cm), then random ones.
    cases = [
        (0.7, 0.5, 0.3, 6e9, 0.2, 0, 0.0, 0.0, 0.0, 0.707, 0.0, 0.0, 0.0),       # pure stretch 1 %
        (0.7, 0.5, 0.3, 6e9, 0.2, 0, 0.0, 0.0, 0.0, 0.7, 0.0, 0.01, 0.01),       # symmetric bending
        (0.7, 0.5, 0.3, 6e9, 0.2, 0, 0.0, 0.0, 0.0, 0.7, 0.0, 0.02, -0.02),      # antisymmetric bending
        (0.7, 0.5, 0.3, 6e9, 0.2, 1, 0.0, 0.0, 0.0, 0.7, 0.0, 0.01, 0.01),       # Euler-Bernoulli
        (0.7, 0.5, 0.3, 6e9, 0.2, 0, math.pi / 2, 0.1, -0.2, 0.0, 0.693, 0.1, -0.2),  # compressed along y
    ]
    for _ in range(40):
        L0 = rng.uniform(0.3, 2.0)
        alpha0 = rng.uniform(-3.1, 3.1)
        L = L0 * (1 + rng.uniform(-0.04, 0.04))
        a = alpha0 + rng.uniform(-0.05, 0.05)
        phi_i0, phi_j0 = rng.uniform(-1, 1), rng.uniform(-1, 1)
        cases.append((L0, rng.uniform(0.1, 1.5), rng.uniform(0.1, 2.0), rng.uniform(1e9, 2e10),
                      rng.uniform(0.0, 0.45), rng.randrange(2), alpha0, phi_i0, phi_j0,
                      L * math.cos(a), L * math.sin(a), phi_i0 + rng.uniform(-0.08, 0.08),
                      phi_j0 + rng.uniform(-0.08, 0.08)))
    for c in cases:
        print(",".join(repr(float(x)) for x in list(c) + beam(*c)))


if __name__ == "__main__":
    main()
