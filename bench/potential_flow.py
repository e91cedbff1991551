"""The potential-flow solutions of the paper's box against docs/validation/references.md#potential-flow (Capytaine), and their cost.

Prints, per frequency of the table, our a44, b44 and wave moment with their differences from the table,
and the damping that the table's own wave moment implies in 2-D, |X|^2 / (2 rho g c_g): first by
eigenfunction matching (FloatingBox), then by the hybrid boundary elements (FloatingSection.box, any
section's solver).  Last, the boundary elements' heave coefficients of a half-immersed circle
(scenes/cylinder_heave.yaml's: R = 0.1 m in 0.4 m of water), non-dimensional.
Usage: python bench/potential_flow.py [--modes 40] [--panels 160]
"""
import argparse
import math
import time

ap = argparse.ArgumentParser()
ap.add_argument("--modes", type=int, default=40)
ap.add_argument("--panels", type=int, default=160, help="hull panels of the boundary-element solution")
args = ap.parse_args()

from taichi_mps.theory.potential_flow import FloatingBox, FloatingSection  # noqa: E402
from taichi_mps.theory.waves import group_velocity  # noqa: E402

TABLE = [(5.0, 0.1383, 0.0788, 42.23), (6.0, 0.1324, 0.1409, 49.59), (6.5, 0.1277, 0.1671, 51.36),
         (7.0, 0.1227, 0.1842, 51.68), (7.854, 0.1152, 0.1913, 49.45), (9.0, 0.1089, 0.1667, 42.97)]


def table(box, label):
    box.coefficients(7.0)                               # quadrature set-up, once
    start = time.perf_counter()
    print(f"\n{label}")
    print("| omega (rad/s) | a44 (kg m^2) | b44 (N m s) | wave moment (N m / m) | b44 from the table's moment |")
    print("|---|---|---|---|---|")
    for w, a44, b44, moment in TABLE:
        c = box.coefficients(w)
        cg = group_velocity(2 * math.pi / w, 0.9, 9.81)
        print(f"| {w} | {c.added_mass[2, 2]:.4f} ({100 * (c.added_mass[2, 2] / a44 - 1):+.1f} %) "
              f"| {c.damping[2, 2]:.4f} ({100 * (c.damping[2, 2] / b44 - 1):+.1f} %) "
              f"| {abs(c.exciting[2]):.2f} ({100 * (abs(c.exciting[2]) / moment - 1):+.1f} %) "
              f"| {moment ** 2 / (2 * 1000 * 9.81 * cg):.4f} |")
    print(f"{(time.perf_counter() - start) / len(TABLE):.3f} s a frequency")


table(FloatingBox(0.3, 0.05, 0.9, gravity=9.81, modes=args.modes), f"eigenfunction matching, {args.modes} modes")
table(FloatingSection.box(0.3, 0.05, 0.9, gravity=9.81, panels=args.panels),
      f"boundary elements, {args.panels} hull panels")

R, depth = 0.1, 0.4
circle = FloatingSection.circle(R, 0.0, depth, gravity=9.81, panels=args.panels)
half = 1000 * math.pi * R * R / 2
print(f"\nhalf-immersed circle, R = {R} m, depth {depth} m: heave a33 / (rho pi R^2 / 2), "
      "b33 / (rho omega pi R^2 / 2), |X3| / (rho g 2R)")
print("| K R | omega (rad/s) | a33 coefficient | b33 coefficient | heave load coefficient |")
print("|---|---|---|---|---|")
for kr in (0.1, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0):
    w = math.sqrt(kr * 9.81 / R)
    c = circle.coefficients(w)
    print(f"| {kr} | {w:.3f} | {c.added_mass[1, 1] / half:.4f} | {c.damping[1, 1] / (half * w):.4f} "
          f"| {abs(c.exciting[1]) / (1000 * 9.81 * 2 * R):.4f} |")
