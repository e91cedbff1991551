"""Particle kinds, boundary ids and the lattices particles start on (square and hexagonal).

Kinds: ``FLUID``; ``WALL``, the first boundary layer, an unknown of the pressure equation unless it is a
surface particle; ``DUMMY``, the layers behind it, whose pressure is extrapolated from the nearest wall
particle.  Boundary ids: -1 fluid, 0 the tank, 1 the piston, 2 the beach, 3 + k body k.
"""
from __future__ import annotations

import math

import numpy as np

FLUID, WALL, DUMMY = 0, 1, 2


#: boundary ids: -1 for fluid, 0 for the fixed tank walls, 1 for the piston wave-maker, 2 for the beach,
#: 3 + k for body k
TANK = 0


PISTON = 1


BEACH = 2


FIRST_BODY = 3


#: fluid lattice sites closer than this many spacings to a body's outline (or inside it) are removed: the
#: half spacing of an aligned lattice is kept, and a tilted box loses little more water than it displaces
BODY_CLEARANCE = 0.25


def boundary_layers(re_ratio: float) -> int:
    """Layers of wall + dummy particles so that a wall particle sees a full support."""
    return int(math.floor(re_ratio)) + 1


def _lattice(n_lo: int, n_hi: int, dp: float) -> np.ndarray:
    return (np.arange(n_lo, n_hi) + 0.5) * dp


#: the ideal hexagonal lattice of area dp^2 a site: sites HEX_A dp apart along a row, rows HEX_H dp apart
HEX_A = math.sqrt(2.0 / math.sqrt(3.0))


HEX_H = HEX_A * math.sqrt(3.0) / 2.0


def hexagonal_sites(x_lo: float, x_hi: float, y_lo: float, y_hi: float, a: float, h: float) -> np.ndarray:
    """Sites of the hexagonal lattice ``((i + 1/4 + (j mod 2)/2) a, (j + 1/2) h)`` (metres) in the box.

    Row 0 sits ``h/2`` above the tank bottom and its first site ``a/4`` from the left wall's face, so
    the tank's inner region holds ``m`` sites a row, and the lattice runs on into the walls."""
    j = np.arange(int(math.floor(y_lo / h)) - 1, int(math.ceil(y_hi / h)) + 1)
    i = np.arange(int(math.floor(x_lo / a)) - 2, int(math.ceil(x_hi / a)) + 2)
    I, J = np.meshgrid(i, j, indexing="ij")
    x = (I + 0.25 + 0.5 * (J % 2)) * a
    y = (J + 0.5) * h
    keep = (x >= x_lo) & (x < x_hi) & (y >= y_lo) & (y < y_hi)
    return np.column_stack([x[keep], y[keep]])


def hexagonal_neighbours(pos: np.ndarray, a: float, h: float) -> np.ndarray:
    """(N, 6, 2): the six nearest lattice positions of each site."""
    steps = np.array([[a, 0.0], [-a, 0.0], [0.5 * a, h], [-0.5 * a, h], [0.5 * a, -h], [-0.5 * a, -h]])
    return pos[:, None, :] + steps[None, :, :]


def material(kind: np.ndarray, boundary: np.ndarray) -> np.ndarray:
    """Render material per particle: 0 fluid, 1 tank wall, 2 piston, 3 beach, 4 body."""
    out = np.where(boundary >= FIRST_BODY, 4, np.clip(boundary, 0, 2) + 1)
    return np.where(kind == FLUID, 0, out).astype(np.int8)
