"""Benchmark: potential-energy mesh stiffness of a helical pair, 20 slices x 360 points.

Run: ``.venv/bin/python benchmarks/mesh_stiffness.py``

Times `drivetrain_mbs.mesh_stiffness` (tooth profiles, cumulative beam integrals
and all contact cells at once, numpy-vectorised) for the EV example's G1-G2 pair
(helical, eps_alpha = 2.05, eps_beta = 1.46) and, in the same run, a naive loop
that integrates the tooth energies point by point for every angle, slice and
tooth pair (trapezoids over the sampled tooth up to each contact). Prints both
times, their ratio, and the largest difference between the two curves.
Target: the vectorised call under 0.5 s.
"""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.integrate import trapezoid

import drivetrain_mbs as dm
from drivetrain_mbs.components.gearing.mesh_contact import contact_path
from drivetrain_mbs.components.gearing.tooth_compliance import (
    SHEAR_FACTOR,
    ToothCompliance,
    hertz_compliance,
)

SLICES, POINTS = 20, 360


def naive_tooth(tc: ToothCompliance, s: float) -> float:
    """Tooth compliance times width at one roll length, integrated directly."""
    p = tc.profile
    r_b = p.base_radius
    radius = math.hypot(r_b, s)
    y_c = radius * math.cos(float(p.flank_half_angle(radius)))
    alpha_m = s / r_b - p.base_half_angle
    y_m = r_b / math.cos(alpha_m)
    keep = p.y <= y_c
    y = np.append(p.y[keep], y_c)
    x = np.append(p.half_thickness[keep], np.interp(y_c, p.y, p.half_thickness))
    bending = trapezoid((y_m - y) ** 2 / (2 / 3 * x ** 3), y) * math.cos(alpha_m) ** 2
    area = trapezoid(1 / (2 * x), y)
    f = tc.foundation
    u = (y_m - p.root_radius) / (2 * p.root_radius * p.root_half_angle)
    found = math.cos(alpha_m) ** 2 * (f["L"] * u * u + f["M"] * u
                                       + f["P"] * (1 + f["Q"] * math.tan(alpha_m) ** 2))
    e, g = tc.youngs_modulus, tc.shear_modulus
    return (bending + found + math.sin(alpha_m) ** 2 * area) / e + \
        SHEAR_FACTOR * math.cos(alpha_m) ** 2 * area / g


def naive_mesh_stiffness(pair) -> np.ndarray:
    """k(phi) by a plain loop over angles, slices and tooth pairs."""
    ga, gb = pair.gear_a, pair.gear_b
    ta, tb = ToothCompliance.of(ga), ToothCompliance.of(gb)
    path = contact_path(pair)
    beta_b, width = pair.base_helix_angle, pair.face_width
    dz, spread = width / SLICES, math.tan(pair.base_helix_angle) * width / SLICES
    c_h = hertz_compliance(ga.material, gb.material)
    out = np.zeros(POINTS)
    for i in range(POINTS):
        phi = i * 2 * math.pi / ga.teeth / POINTS
        for j in range(SLICES):
            z = -width / 2 + (j + 0.5) * dz
            for k in range(-6, 4):
                s = (path["start"] + ga.base_diameter / 2 * phi + k * pair.base_pitch
                     + ga.helix_sign * math.tan(beta_b) * z)
                lo, hi = max(s - spread / 2, path["start"]), min(s + spread / 2, path["end"])
                if hi <= lo:
                    continue
                part = (hi - lo) / spread * dz
                mid = 0.5 * (lo + hi)
                tooth = naive_tooth(ta, mid) + naive_tooth(tb, path["length"] - mid)
                out[i] += part / (tooth * math.cos(beta_b) ** 2 + c_h * math.cos(beta_b))
    return out


def main() -> None:
    pair = dm.examples.ev_two_stage().meshes["G1-G2"]
    model = dm.PotentialEnergyStiffness(slices=SLICES)
    dm.mesh_stiffness(pair, points=POINTS, model=model)  # warm-up (imports, caches)
    runs = []
    for _ in range(5):
        start = time.perf_counter()
        ks = dm.mesh_stiffness(pair, points=POINTS, model=model)
        runs.append(time.perf_counter() - start)
    fast = min(runs)
    start = time.perf_counter()
    naive = naive_mesh_stiffness(pair)
    slow = time.perf_counter() - start
    diff = np.max(np.abs(naive / ks.stiffness - 1))
    print(f"mesh stiffness, helical pair {pair.name} (eps_alpha {pair.transverse_contact_ratio:.3f},"
          f" eps_beta {pair.overlap_ratio:.3f}), {SLICES} slices x {POINTS} points")
    print(f"  vectorised dm.mesh_stiffness : {fast * 1e3:8.1f} ms (best of 5; target < 500 ms)")
    print(f"  naive per-point loop         : {slow * 1e3:8.1f} ms")
    print(f"  speed-up                     : {slow / fast:8.1f} x")
    print(f"  largest relative difference  : {diff:.2e}")
    print(f"  mean stiffness               : {ks.mean / 1e6:8.1f} N/um")


if __name__ == "__main__":
    main()
