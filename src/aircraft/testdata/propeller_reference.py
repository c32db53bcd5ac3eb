#!/usr/bin/env python3
"""Reference thrust, torque and speed of the Ultra Stick 25e's propeller (airframes/ultrastick25e.yaml),
for rigid_body_test's PropellerPolynomial tests.

An independent formulation of the model in src/vehicle/rigid_body.cpp: that code searches the
advance ratio J; this one bisects the propeller's speed n itself, on the power balance
rho n^3 D^5 C_P(J) = P(delta_t) with J = Va / (n D), between the windmilling speed (where C_P
first falls to zero, so the propeller absorbs nothing) and a high bound, then caps n at the
motor's limit. Pure Python, no packages. Run: python3 propeller_reference.py
"""
import math

RHO = 1.224
D = 0.3048
C_T = [0.0604, 0.1089, -0.896, 1.08, -0.4314]
C_P = [0.0223, 0.01664, 0.0412, -0.5304, 0.5054]
POWER = [-4.39, 70.135, 174.46]
N_MAX = 1256.0 / (2.0 * math.pi)


def poly(c, x):
    return sum(ck * x ** k for k, ck in enumerate(c))


def windmill_j():
    lo, hi = 0.0, 0.0
    while poly(C_P, hi) > 0.0:
        lo, hi = hi, hi + 0.001
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if poly(C_P, mid) > 0.0 else (lo, mid)
    return 0.5 * (lo + hi)


def propeller(va, throttle):
    p = max(0.0, poly(POWER, throttle))
    if va == 0.0:
        n = (p / (RHO * D ** 5 * C_P[0])) ** (1.0 / 3.0)
    else:
        absorbed = lambda n: RHO * n ** 3 * D ** 5 * poly(C_P, va / (n * D))
        lo = va / (windmill_j() * D)  # absorbs nothing
        hi = 10.0 * N_MAX
        for _ in range(300):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if absorbed(mid) < p else (lo, mid)
        n = 0.5 * (lo + hi)
    n = min(n, N_MAX)
    j = va / (n * D)
    thrust = RHO * n * n * D ** 4 * poly(C_T, j)
    torque = -RHO * n * n * D ** 5 * poly(C_P, j) / (2.0 * math.pi)
    return thrust, torque, n


if __name__ == "__main__":
    print(f"windmilling J = {windmill_j():.12f}")
    for va, throttle in [(0.0, 1.0), (0.0, 0.5), (8.0, 0.7), (17.0, 0.61), (17.0, 1.0), (22.0, 0.9), (17.0, 0.0)]:
        t, q, n = propeller(va, throttle)
        print(f"{{{va:.1f}, {throttle:.2f}, {t:.12f}, {q:.12f}, {n:.12f}}},")
