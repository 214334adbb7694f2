#!/usr/bin/env python3
"""High-precision reference for the bumpy-wall cap functions, eqs. (3.19)-(3.22), (3.27),
(3.28), (3.32) of the dissertation, written to crates/geometry/tests/data/cap_reference.csv.

Every function is computed twice in mpmath:
  1. from its defining Q-integral  Q(p, m) = int_c^1 (1 + R x^2)^p x^m dx  by mp.quad
     (tanh-sinh, 40 digits), and
  2. from the printed closed form (with H corrected, see below) at 120 digits, so cancellation
     in the closed forms (1/R, 1/R^2, 1 - c) cannot reach the 25 digits written.
The script asserts that both agree to 1e-25 relative (scale rule below), which confirms the
Q-identities on the whole grid; the CSV holds the closed-form values.

Q-identities (derived in docs/parts/special.md):
  I = Q(-1/2,0)              J = -2 Q(1/2,0)          K = -Q(1/2,0) - 4R Q(1/2,2)
  H = 8 Q(3/2,0) - 3 I       X = -2 Q(1/2,3)          Y = 2 Q(1/2,1) - 2 Q(1/2,3)
  t_tan  = [K - (1+4R) J/2]/(2R) = 2 [Q(1/2,0) - Q(1/2,2)]
  t_norm = (J - 2K)/(4R)          = 2 Q(1/2,2)
The printed (3.32) has (5 - 2 R c^2); the defining integral gives (5 + 2 R c^2).

Columns: r, theta (shortest round-trip doubles; the reference is exact at these doubles),
then i, j, k, h, x, y, t_tan, t_norm, k_scale, h_scale (25 significant digits), where
k_scale = 3 Q(1/2,0) + 4 Q(3/2,0) and h_scale = 8 Q(3/2,0) + 3 I bound the integrals of
|integrand| of K and H (both change sign for R < 0; near their zeros only an absolute error
relative to the scale is meaningful). Also h_printed (the printed (3.32), for the errata) and
the double-precision errors of the naive printed forms (for docs/parts/special.md).

Usage: python3 scripts/reference_special.py [--check]   (needs mpmath)
"""
import csv
import math
import os
import sys

import mpmath as mp

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "crates", "geometry", "tests", "data")
OUT = os.path.join(DATA, "cap_reference.csv")
OUT_RANDOM = os.path.join(DATA, "cap_reference_random.csv")

R_GRID = [
    -1 + 1e-12, -1 + 1e-9, -0.999, -0.99, -0.9, -0.75, -0.5, -0.25, -0.1, -1e-2, -1e-3, -1e-4,
    -1e-6, -1e-8, -1e-12, 0.0, 1e-12, 1e-8, 1e-6, 1e-4, 1e-3, 1e-2, 0.1, 0.25, 0.5, 1.0, 2.0,
    10.0, 100.0, 1e3, 1e6, 1e9, 1e12,
]
THETA_GRID = [
    1e-6, 1e-4, 1e-3, 1e-2, 0.1, math.pi / 12, math.pi / 6, 0.6, math.pi / 4, math.pi / 3,
    1.2, 1.4, math.pi / 2 - 1e-3, math.pi / 2 - 1e-9, math.pi / 2,
]
NAMES = ["i", "j", "k", "h", "x", "y", "t_tan", "t_norm"]


def q_quad(p, m, r, c):
    """Q(p, m) by tanh-sinh; split near x = 1 where (1 + R x^2) may nearly vanish."""
    f = lambda x: (1 + r * x * x) ** p * x ** m
    u = 1 - c
    pts = [c] + [1 - u * mp.mpf(10) ** (-k) for k in range(1, 14, 3)] + [mp.mpf(1)]
    return mp.quad(f, pts)


def by_q(r, th):
    mp.mp.dps = 40
    r = mp.mpf(r)
    c = mp.cos(mp.mpf(th))
    q = lambda p, m: q_quad(mp.mpf(p), m, r, c)
    qm0, q0, q1, q2, q3, q30 = q(-0.5, 0), q(0.5, 0), q(0.5, 1), q(0.5, 2), q(0.5, 3), q(1.5, 0)
    return {
        "i": qm0, "j": -2 * q0, "k": -q0 - 4 * r * q2, "h": 8 * q30 - 3 * qm0,
        "x": -2 * q3, "y": 2 * q1 - 2 * q3, "t_tan": 2 * (q0 - q2), "t_norm": 2 * q2,
        "k_scale": 3 * q0 + 4 * q30, "h_scale": 8 * q30 + 3 * qm0,
    }


def closed(r, th, dps=120):
    """Printed closed forms (3.20)-(3.22), (3.27), (3.28), (3.32 corrected) at high precision."""
    mp.mp.dps = dps
    r = mp.mpf(r)
    c = mp.cos(mp.mpf(th))
    if r == 0:
        # Limits R -> 0 (the printed forms are 0/0 there): Q(p, m) at R = 0.
        m = lambda n: (1 - c ** (n + 1)) / (n + 1)
        q0, q2, q1, q3, qm0, q30 = m(0), m(2), m(1), m(3), m(0), m(0)
        return {
            "i": qm0, "j": -2 * q0, "k": -q0, "h": 5 * q0, "x": -2 * q3,
            "y": 2 * q1 - 2 * q3, "t_tan": 2 * (q0 - q2), "t_norm": 2 * q2,
            "k_scale": 7 * q0, "h_scale": 11 * q0, "h_printed": 5 * q0,
        }
    a = mp.sqrt(1 + r)
    b = mp.sqrt(1 + r * c * c)
    if r > 0:
        i = (mp.asinh(mp.sqrt(r)) - mp.asinh(mp.sqrt(r) * c)) / mp.sqrt(r)
    else:
        i = (mp.asin(mp.sqrt(-r)) - mp.asin(mp.sqrt(-r) * c)) / mp.sqrt(-r)
    k = b ** 3 * c - a ** 3
    j = b * c - a - i
    x = 2 / (15 * r * r) * (b ** 3 * (3 * r * c * c - 2) - a ** 3 * (3 * r - 2))
    y = x - 2 / (3 * r) * (b ** 3 - a ** 3)
    h = a * (5 + 2 * r) - b * (5 + 2 * r * c * c) * c
    h_printed = a * (5 + 2 * r) - b * (5 - 2 * r * c * c) * c
    q0 = -j / 2
    q30 = (h + 3 * i) / 8
    return {
        "i": i, "j": j, "k": k, "h": h, "x": x, "y": y,
        "t_tan": (k - (1 + 4 * r) * j / 2) / (2 * r), "t_norm": (j - 2 * k) / (4 * r),
        "k_scale": 3 * q0 + 4 * q30, "h_scale": 8 * q30 + 3 * i, "h_printed": h_printed,
    }


def naive_double(r, th):
    """The printed forms evaluated naively in double precision (for the errata table)."""
    c = math.cos(th)
    if r == 0:
        return None
    a = math.sqrt(1 + r)
    b = math.sqrt(1 + r * c * c)
    if r > 0:
        i = (math.asinh(math.sqrt(r)) - math.asinh(math.sqrt(r) * c)) / math.sqrt(r)
    else:
        i = (math.asin(math.sqrt(-r)) - math.asin(math.sqrt(-r) * c)) / math.sqrt(-r)
    k = b ** 3 * c - a ** 3
    j = b * c - a - i
    x = 2 / (15 * r * r) * (b ** 3 * (3 * r * c * c - 2) - a ** 3 * (3 * r - 2))
    y = x - 2 / (3 * r) * (b ** 3 - a ** 3)
    h = a * (5 + 2 * r) - b * (5 + 2 * r * c * c) * c
    return {
        "i": i, "j": j, "k": k, "h": h, "x": x, "y": y,
        "t_tan": (k - (1 + 4 * r) * j / 2) / (2 * r), "t_norm": (j - 2 * k) / (4 * r),
    }


def scale_of(name, ref):
    if name == "k":
        return max(abs(ref["k"]), ref["k_scale"])
    if name == "h":
        return max(abs(ref["h"]), ref["h_scale"])
    return abs(ref[name])


def main():
    check_quad = "--no-quad" not in sys.argv
    rows = []
    worst_q = 0.0
    worst_printed_h = [0.0, None, None]
    naive_worst = {}
    for r in R_GRID:
        for th in THETA_GRID:
            ref = closed(r, th)
            if check_quad:
                qv = by_q(r, th)
                mp.mp.dps = 120
                for n in NAMES:
                    d = abs(qv[n] - ref[n]) / scale_of(n, ref)
                    worst_q = max(worst_q, float(d))
                    if d > 1e-25:
                        raise SystemExit(f"Q-identity fails: {n} R={r} theta={th}: {qv[n]} vs {ref[n]}")
                dh = float(abs(ref["h_printed"] - qv["h"]) / ref["h_scale"])
                if dh > worst_printed_h[0]:
                    worst_printed_h[:] = [dh, r, th]
            nv = naive_double(r, th)
            if nv is not None:
                region = "|R|<1e-2" if abs(r) < 1e-2 else ("R<-0.99" if r < -0.99 else "other")
                region += ", theta<1e-2" if th < 1e-2 else ", theta>=1e-2"
                for n in NAMES:
                    e = abs(nv[n] - ref[n]) / scale_of(n, ref)
                    key = (n, region)
                    naive_worst[key] = max(naive_worst.get(key, 0.0), float(e) if math.isfinite(nv[n]) else math.inf)
            rows.append([repr(float(r)), repr(float(th))] + [mp.nstr(ref[n], 25) for n in NAMES]
                        + [mp.nstr(ref["k_scale"], 25), mp.nstr(ref["h_scale"], 25), mp.nstr(ref["h_printed"], 25)])
    with open(OUT, "w", newline="") as f:
        f.write("# Generated by scripts/reference_special.py (mpmath %s): closed forms at 120 digits,\n" % mp.__version__)
        f.write("# confirmed against mp.quad of the defining Q-integrals (max scaled deviation %.1e).\n" % worst_q)
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["r", "theta"] + NAMES + ["k_scale", "h_scale", "h_printed"])
        w.writerows(rows)
    print(f"wrote {len(rows)} rows to {os.path.normpath(OUT)}; max |quad - closed|/scale = {worst_q:.2e}")
    if check_quad:
        print("printed (3.32) vs the defining integral 8 Q(3/2,0) - 3 I: max |diff|/h_scale = %.3g at R=%r, theta=%r"
              % tuple(worst_printed_h))
    print("naive printed forms in double precision, max error / scale:")
    for (n, region), e in sorted(naive_worst.items()):
        print(f"  {n:7s} {region:28s} {e:.2e}")


def random_table(n=1500, seed=20240611):
    """Seeded random (R, theta), log-uniform in |R| and 1 + R and theta, closed forms only
    (the Q-identities are confirmed on the main grid); probes the method switch points."""
    import random
    rng = random.Random(seed)
    rows = []
    for k in range(n):
        kind = k % 4
        if kind == 0:
            r = rng.choice([-1, 1]) * 10 ** rng.uniform(-15, 0)
        elif kind == 1:
            r = -1 + 10 ** rng.uniform(-13, 0)
        elif kind == 2:
            r = 10 ** rng.uniform(-1, 12)
        else:
            r = rng.uniform(-1, 3)
        if r <= -1:
            continue
        th = rng.choice([10 ** rng.uniform(-7, math.log10(math.pi / 2)), rng.uniform(0, math.pi / 2)])
        if th <= 0:
            continue
        ref = closed(r, th)
        rows.append([repr(float(r)), repr(float(th))] + [mp.nstr(ref[n], 17) for n in NAMES]
                    + [mp.nstr(ref["k_scale"], 17), mp.nstr(ref["h_scale"], 17), mp.nstr(ref["h_printed"], 17)])
    with open(OUT_RANDOM, "w", newline="") as f:
        f.write("# Generated by scripts/reference_special.py: seeded random points, closed forms at 120 digits, 17 significant digits written.\n")
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["r", "theta"] + NAMES + ["k_scale", "h_scale", "h_printed"])
        w.writerows(rows)
    print(f"wrote {len(rows)} rows to {os.path.normpath(OUT_RANDOM)}")


if __name__ == "__main__":
    if "--random-only" in sys.argv:
        random_table()
    else:
        main()
        random_table()
