"""Body outlines: a body spec's polygon (box, circle, polygon) at a pose, its horizontal extent, and the
signed distance of points to it.  A body spec is any object with the schema's body fields.
"""
from __future__ import annotations

import math
from typing import Optional

import numpy as np

from taichi_mps.geometry import polygon as pg
from taichi_mps.geometry.polygon import signed_distance


def outline_offsets(body, points: int = 64) -> list[tuple[float, float]]:
    """The upright outline relative to G: a box's four corners, a polygon's, or ``points`` points on a circle."""
    gx, gy = body.gravity_centre
    cx, cy = body.center[0] - gx, body.center[1] - gy
    if body.shape == "polygon":
        return [(float(x - gx), float(y - gy)) for x, y in body.polygon()]
    if body.shape == "circle":
        r = body.radius
        return [(cx + r * math.cos(2 * math.pi * k / points), cy + r * math.sin(2 * math.pi * k / points))
                for k in range(points)]
    w, h = body.extent
    return [(cx + 0.5 * sx * w, cy + 0.5 * sy * h) for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]


def body_outline(body, x: Optional[float] = None, y: Optional[float] = None,
                 roll: Optional[float] = None, points: int = 64) -> list[tuple[float, float]]:
    """The outline (:func:`outline_offsets`) with G at ``(x, y)`` rolled by ``roll`` radians; by default
    the initial pose (G where the scene puts it, rotated by ``initial_roll_deg``)."""
    gx, gy = body.gravity_centre
    x = gx if x is None else x
    y = gy if y is None else y
    th = math.radians(body.initial_roll_deg) if roll is None else roll
    c, s = math.cos(th), math.sin(th)
    return [(x + c * lx - s * ly, y + s * lx + c * ly) for lx, ly in outline_offsets(body, points)]


def rotation(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def outline_distance(points: np.ndarray, body, nx: int, ny: int, dp: float) -> np.ndarray:
    """Signed distance of ``points`` to the outline in its initial pose (negative inside): the box of
    ``nx dp`` by ``ny dp``, the circle of diameter ``nx dp``, or the polygon."""
    gx, gy = body.gravity_centre
    R = rotation(math.radians(body.initial_roll_deg))
    local = (points - np.array([gx, gy])) @ R          # world -> body frame (R^T p, row vectors)
    cx, cy = body.center[0] - gx, body.center[1] - gy
    if body.shape == "circle":
        return np.hypot(local[:, 0] - cx, local[:, 1] - cy) - 0.5 * nx * dp
    if body.shape == "polygon":

        return signed_distance(local, body.polygon() - np.array([gx, gy]))
    hx, hy = 0.5 * nx * dp, 0.5 * ny * dp
    qx = np.abs(local[:, 0] - cx) - hx
    qy = np.abs(local[:, 1] - cy) - hy
    outside = np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0))
    inside = np.minimum(np.maximum(qx, qy), 0.0)
    return outside + inside


def outline_polygon(body) -> Optional[np.ndarray]:
    """The upright outline as a counter-clockwise polygon in the tank's frame: a box's four corners, a
    polygon's vertices; None for a circle."""
    if body.shape == "polygon":
        return body.polygon()
    if body.shape == "circle":
        return None
    (cx, cy), (w, h) = body.center, body.size
    return np.array([[cx - w / 2, cy - h / 2], [cx + w / 2, cy - h / 2], [cx + w / 2, cy + h / 2],
                     [cx - w / 2, cy + h / 2]])


def polygon_section(body, level: float, theta: float = 0.0):
    """A box or polygon body, rolled by ``theta`` about G (G in place), cut at ``y = level``: the area
    below, its centroid and the waterline's ends ``(x_left, x_right)`` (None where the level misses it)."""

    poly = outline_polygon(body)
    if theta:
        poly = pg.rotate(poly, theta, body.gravity_centre)
    part, _ = pg.below(poly, level)
    area, centroid = pg.area_centroid(part) if len(part) else (0.0, np.zeros(2))
    return area, centroid, pg.chord(poly, level)


def body_x_span(body) -> tuple[float, float]:
    """The x-interval a body can cover at any roll: its geometric centre +- half its outline's diagonal."""
    w, h = body.extent
    half = 0.5 * math.hypot(w, h)
    return body.center[0] - half, body.center[0] + half


def body_x_extent(body, x, y, theta_deg) -> tuple[np.ndarray, np.ndarray]:
    """The x-interval (lo, hi) the body's outline covers with G at ``(x, y)`` rolled by ``theta_deg``
    (arrays of a ``bodies.csv`` record)."""

    x, y, th = (np.atleast_1d(np.asarray(v, float)) for v in (x, y, theta_deg))
    gx, gy = body.gravity_centre
    poly = outline_polygon(body)
    if poly is None:                                   # a circle: its centre rotates about G
        poly, r = np.array([body.center], float), body.radius
    else:
        r = 0.0
    rel = poly - np.array([gx, gy])
    c, s = np.cos(np.radians(th)), np.sin(np.radians(th))
    xs = x[:, None] + c[:, None] * rel[None, :, 0] - s[:, None] * rel[None, :, 1]
    return xs.min(axis=1) - r, xs.max(axis=1) + r
