"""How a run's fluid is packed: area per particle, lattice order and number density over time.

Reads the snapshots of a run directory and prints, for the interior fluid (particles with no wall,
dummy or body particle and no low-density, i.e. surface, fluid particle within 3 dp):

* the mean Voronoi area per particle in units of dp^2 (the volume the particles fill; 1 on the
  initial square lattice);
* the bond-orientational order |psi4| (1 on a square lattice) and |psi6| (1 on a hexagonal one) over
  each particle's neighbours within 1.3 dp, and their mean count (4 square, 6 hexagonal);
* the mean number density over the run's n0 (what the PPE holds at 1);

and, for the run's cutoff radius, the area per particle at which a hexagonal lattice has the number
density n0 of the initial square lattice: the area the water takes once the flow has recrystallised
it (README, Floating bodies: the water's expansion).

Usage: python bench/lattice_order.py RUN_DIR [--snapshots 5]
"""
import argparse
import json
from pathlib import Path

import common  # noqa: F401  (pins numpy's BLAS threads, puts the package on the path)
import numpy as np
from scipy.spatial import Voronoi, cKDTree

from taichi_mps.scene_checks.problems import load_scene  # noqa: E402
from taichi_mps.mps.operators import LatticeConstants, kernel_weight_np, lattice_offsets  # noqa: E402
from taichi_mps.geometry.lattice import HEX_A, HEX_H  # noqa: E402
from taichi_mps.setup.particles import lattice_geometry  # noqa: E402


def hexagonal_area_at_n0(re_ratio):
    """Area per particle (dp^2) of the hexagonal lattice whose number density is the square one's n0."""
    square = lattice_offsets(re_ratio)
    n0 = kernel_weight_np(np.hypot(square[:, 0], square[:, 1]), re_ratio).sum()

    def n_hex(area):
        scale = np.sqrt(area)          # the ideal hexagonal lattice (scene.HEX_A, HEX_H) of that area
        off = lattice_offsets(re_ratio, cell=(HEX_A * scale, HEX_H * scale))
        return kernel_weight_np(np.hypot(off[:, 0], off[:, 1]), re_ratio).sum()

    lo, hi = 0.8, 1.25                 # n falls with the area
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if n_hex(mid) > n0 else (lo, mid)
    return 0.5 * (lo + hi), n_hex(1.0) / n0, n0


def polygon_area(v):
    x, y = v[:, 0], v[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1)))


def packing(snapshot, dp, n0):
    d = np.load(snapshot)
    pos, kind, n = d["position"], d["kind"], d["number_density"]
    fluid = np.flatnonzero(kind == 0)
    p = pos[fluid]
    edge = np.concatenate([pos[kind != 0], p[n[fluid] < 0.97 * n0]])
    far = cKDTree(edge).query(p, k=1)[0] > 3.0 * dp
    inner = np.flatnonzero(far)
    vor = Voronoi(p)
    area = np.mean([polygon_area(vor.vertices[vor.regions[vor.point_region[i]]]) for i in inner]) / dp**2
    tree = cKDTree(p)
    psi4, psi6, count = [], [], []
    for i in inner:
        idx = [j for j in tree.query_ball_point(p[i], 1.3 * dp) if j != i]
        v = p[idx] - p[i]
        theta = np.arctan2(v[:, 1], v[:, 0])
        count.append(len(idx))
        psi4.append(abs(np.exp(4j * theta).mean()) if idx else 0.0)
        psi6.append(abs(np.exp(6j * theta).mean()) if idx else 0.0)
    return float(d["time"]), inner.size, area, np.mean(psi4), np.mean(psi6), np.mean(count), n[fluid][inner].mean() / n0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--snapshots", type=int, default=5, help="how many snapshots, evenly spread")
    args = ap.parse_args()
    parameters = json.loads((args.run_dir / "summary.json").read_text())["parameters"]
    scene = load_scene(parameters)
    dp = scene.spacing
    re_ratio = scene.discretisation.re_ratio
    hex_area, hex_n, _ = hexagonal_area_at_n0(re_ratio)
    cell = lattice_geometry(scene)
    n0 = LatticeConstants.compute(1.0, re_ratio, cell=cell).n0     # scale-free: n0 does not depend on dp
    if cell is not None:
        print(f"the run started on the hexagonal lattice: {cell[0]:.4f} dp along a row, rows {cell[1]:.4f} dp "
              f"apart ({cell[0] * cell[1]:.4f} dp^2 a particle)")
    print(f"re = {re_ratio} dp: a hexagonal lattice of area dp^2 has n = {hex_n:.4f} n0; at n = n0 it takes "
          f"{hex_area:.4f} dp^2 a particle ({(hex_area - 1) * 100:+.2f} % of the square lattice's area)")
    files = sorted((args.run_dir / "snapshots").glob("snapshot_*.npz"))
    picks = sorted(set(np.linspace(0, len(files) - 1, args.snapshots).round().astype(int)))
    print("t (s)   interior  area/dp^2  |psi4|  |psi6|  neighbours<1.3dp  n/n0")
    for k in picks:
        t, count, area, p4, p6, nb, nn0 = packing(files[k], dp, n0)
        print(f"{t:6.2f}  {count:8d}  {area:9.4f}  {p4:6.3f}  {p6:6.3f}  {nb:16.2f}  {nn0:.4f}", flush=True)


if __name__ == "__main__":
    main()
