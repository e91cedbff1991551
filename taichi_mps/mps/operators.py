"""MPS kernel weights and the normalisation constants of the operators (paper eqs. 4-10, 17-19).

The per-particle sums themselves live in the passes of :mod:`taichi_mps.mps` as Taichi kernels; this module
owns the weight functions they share and the constants taken from the initial full lattice.

PPE Laplacian (eq. 9 with the kernel of eq. 4).  With ``s = 0.85 r + 0.15 re``:
``W = re/s - 1``, ``dW/dr = -0.85 re / s^2``, ``d2W/dr2 = 2 * 0.85^2 re / s^3 = 1.445 re / s^3``, so eq. 9's
weight ``W'' - W'/r`` is ``c(r) = re (1.445 / s^3 + 0.85 / (r s^2))``.  The paper's eq. 10 prints
``2.295 / s^3``: that is ``c`` with ``r`` set to ``s`` (exact only at ``r = re``) and without the factor
``re``.  Normalised with eq. 9's ``1/n0`` neither reproduces ``lap(r^2) = 2D`` on the lattice, so the
default (``laplacian: normalised``) scales like ``lambda`` in eq. 7::

    lap(phi)_i = L0 * sum_j c(r_ij) (phi_j - phi_i),    L0 = 2D / (sum_j c(r_j) r_j^2) on the lattice,

which is exact for quadratic fields on the lattice by construction.  Eq. 10 as printed (with the ``re``
factor restored for dimensional consistency) and its ``1/n0`` survive only in the numpy functions here
(``paper_form``, ``LatticeConstants.compute(..., "paper")``), for the test that shows them inconsistent.
"""

import math
from dataclasses import dataclass

import numpy as np
import taichi as ti

DIM = 2


@ti.func
def kernel_weight(r: ti.f64, re: ti.f64) -> ti.f64:
    """Non-singular kernel, eq. 4."""
    w = 0.0
    if r < re:
        w = re / (0.85 * r + 0.15 * re) - 1.0
    return w


@ti.func
def pair_reciprocals(r: ti.f64, re: ti.f64):
    """(1/r, 1/s) with ``s = 0.85 r + 0.15 re`` (the kernel's denominator), from one division: a pair
    loop's divisions and square root are most of its cost (the PPE fill went from 15.9 to 11.4 ms a
    step at the paper size with its four divisions a pair made one)."""
    s = 0.85 * r + 0.15 * re
    q = 1.0 / (r * s)
    return s * q, r * q


@ti.func
def kernel_weight_from(inv_s: ti.f64, re: ti.f64) -> ti.f64:
    """Eq. 4 for a pair within re, from :func:`pair_reciprocals`' ``1/s``."""
    return re * inv_s - 1.0


@ti.func
def laplacian_weight_from(inv_r: ti.f64, inv_s: ti.f64, re: ti.f64) -> ti.f64:
    """Eq. 9's exact weight ``c(r) = re (1.445 / s^3 + 0.85 / (r s^2))`` for a pair within re, from
    :func:`pair_reciprocals`."""
    return re * inv_s * inv_s * (1.445 * inv_s + 0.85 * inv_r)


def kernel_weight_np(r, re):
    r = np.asarray(r, dtype=np.float64)
    return np.where(r < re, re / (0.85 * r + 0.15 * re) - 1.0, 0.0)


def laplacian_weight_np(r, re, paper_form=False):
    r = np.asarray(r, dtype=np.float64)
    s = 0.85 * r + 0.15 * re
    with np.errstate(divide="ignore", invalid="ignore"):
        c = 2.295 * re / s**3 if paper_form else re * (1.445 / s**3 + 0.85 / (r * s**2))
    return np.where(r < re, c, 0.0)


def lattice_offsets(re_ratio: float, half_plane: bool = False, cell=None) -> np.ndarray:
    """Offsets (in spacings) of the neighbours of a lattice site within ``re``; optionally only y <= 0.

    ``cell = None``: the square lattice.  ``cell = (a, h)``: the hexagonal lattice of
    :func:`taichi_mps.scene.lattice_geometry`, rows ``h`` apart with sites ``a`` apart along a row and
    every other row shifted by ``a/2``."""
    if cell is None:
        m = int(math.ceil(re_ratio)) + 1
        i, j = np.meshgrid(np.arange(-m, m + 1), np.arange(-m, m + 1), indexing="ij")
        off = np.column_stack([i.ravel(), j.ravel()]).astype(np.float64)
    else:
        a, h = cell
        mi, mj = int(math.ceil(re_ratio / a)) + 2, int(math.ceil(re_ratio / h)) + 2
        i, j = np.meshgrid(np.arange(-mi, mi + 1), np.arange(-mj, mj + 1), indexing="ij")
        off = np.column_stack([(a * (i + 0.5 * (j % 2))).ravel(), (h * j).ravel()]).astype(np.float64)
    r = np.hypot(off[:, 0], off[:, 1])
    keep = (r > 0) & (r < re_ratio)
    if half_plane:
        keep &= off[:, 1] <= 0
    return off[keep]


@dataclass(frozen=True)
class LatticeConstants:
    """Normalisation constants of the full initial lattice (computed once per scene)."""

    n0: float                 # particle number density, eq. 6
    lam: float                # lambda of eq. 8
    laplacian_scale: float    # L0 (normalised) or 1/n0 (paper form)
    surface_asymmetry0: float # |F|0, eq. 18, for a particle on a flat free surface
    gradient_norm_inverse_distance: float  # N = sum_j W(r_j) r_j, normaliser of the W/r gradient
    neighbours: int = 0       # a lattice particle's neighbours within re

    @classmethod
    def compute(cls, spacing: float, re_ratio: float, laplacian: str = "normalised", cell=None):
        """The constants of the square lattice, or of the hexagonal one with ``cell = (a, h)`` in
        spacings (:func:`lattice_offsets`)."""
        re = re_ratio * spacing
        off = lattice_offsets(re_ratio, cell=cell) * spacing
        r = np.hypot(off[:, 0], off[:, 1])
        w = kernel_weight_np(r, re)
        n0 = float(w.sum())
        lam = float((w * r**2).sum() / w.sum())
        paper = laplacian == "paper"
        c = laplacian_weight_np(r, re, paper)
        scale = 1.0 / n0 if paper else 2.0 * DIM / float((c * r**2).sum())
        half = lattice_offsets(re_ratio, half_plane=True, cell=cell) * spacing
        rh = np.hypot(half[:, 0], half[:, 1])
        F = DIM / n0 * ((-half) / rh[:, None] * kernel_weight_np(rh, re)[:, None]).sum(axis=0)
        return cls(n0=n0, lam=lam, laplacian_scale=scale, surface_asymmetry0=float(np.hypot(*F)),
                   gradient_norm_inverse_distance=float((w * r).sum()), neighbours=int(len(off)))
