"""Plane geometry of convex polygons (numpy only): the outlines of ``shape: polygon`` bodies.

A polygon is an ``(n, 2)`` array of vertices in counter-clockwise order (:func:`counter_clockwise` puts
them so); edge ``i`` runs from vertex ``i`` to vertex ``i + 1``.  Everything here is exact for straight
edges: areas, centroids and second moments by the shoelace sums, the part below a level (the immersed
section) and the inward offsets (the layers of a body's particles) by clipping with half-planes.
"""
from __future__ import annotations

import math

import numpy as np


def signed_area(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def counter_clockwise(poly) -> np.ndarray:
    poly = np.asarray(poly, dtype=float)
    return poly[::-1].copy() if signed_area(poly) < 0 else poly.copy()


def area_centroid(poly: np.ndarray) -> tuple[float, np.ndarray]:
    """Area and centroid of a counter-clockwise polygon (0 and the vertices' mean if degenerate)."""
    if len(poly) < 3:
        return 0.0, poly.mean(axis=0) if len(poly) else np.zeros(2)
    x, y = poly[:, 0], poly[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    a = 0.5 * float(cross.sum())
    if abs(a) < 1e-300:
        return 0.0, poly.mean(axis=0)
    cx = float(((x + xn) * cross).sum()) / (6 * a)
    cy = float(((y + yn) * cross).sum()) / (6 * a)
    return a, np.array([cx, cy])


def polar_moment(poly: np.ndarray, about) -> float:
    """Second moment of area ``Int (x^2 + y^2) dA`` about the point ``about``."""
    p = poly - np.asarray(about, dtype=float)
    x, y = p[:, 0], p[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    ixx = float(((y * y + y * yn + yn * yn) * cross).sum()) / 12
    iyy = float(((x * x + x * xn + xn * xn) * cross).sum()) / 12
    return ixx + iyy


def edge_normals(poly: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Outward unit normals, lengths and offsets ``c`` (the edge's line is ``n . x = c``) of each edge."""
    d = np.roll(poly, -1, axis=0) - poly
    length = np.hypot(d[:, 0], d[:, 1])
    n = np.column_stack([d[:, 1], -d[:, 0]]) / length[:, None]
    return n, length, (n * poly).sum(axis=1)


def is_convex(poly: np.ndarray) -> bool:
    """Strictly convex and counter-clockwise: every turn to the left."""
    d = np.roll(poly, -1, axis=0) - poly
    turn = d[:, 0] * np.roll(d[:, 1], -1) - d[:, 1] * np.roll(d[:, 0], -1)
    scale = np.hypot(d[:, 0], d[:, 1])
    return bool(np.all(turn > 1e-9 * scale * np.roll(scale, -1)))


def clip(poly: np.ndarray, normal, offset: float, labels=None, label: int = -1):
    """The part of ``poly`` with ``normal . x <= offset`` (Sutherland-Hodgman).  ``labels[i]`` names the
    line that edge ``i`` lies on; the new edge along the clipping line gets ``label``.  Returns the
    clipped vertices and their edges' labels."""
    normal = np.asarray(normal, dtype=float)
    n = len(poly)
    if labels is None:
        labels = np.arange(n)
    side = poly @ normal - offset
    out, out_labels = [], []
    for i in range(n):
        j = (i + 1) % n
        a, b = poly[i], poly[j]
        sa, sb = side[i], side[j]
        if sa <= 0:
            out.append(a)
            # the edge from a keeps its line if it stays inside up to b or the crossing; a vertex on the
            # clipping line with b outside starts the edge along that line
            out_labels.append(label if sa == 0 and sb > 0 else labels[i])
        if (sa < 0 < sb) or (sb < 0 < sa):                      # a crossing strictly between a and b
            t = sa / (sa - sb)
            out.append(a + t * (b - a))
            out_labels.append(label if sa < 0 else labels[i])
    if len(out) < 3:
        return np.zeros((0, 2)), np.zeros(0, dtype=int)
    return np.array(out), np.array(out_labels, dtype=int)


def below(poly: np.ndarray, level: float) -> tuple[np.ndarray, np.ndarray]:
    """The part of ``poly`` under ``y = level`` and its edge labels (the waterline edge labelled -1)."""
    return clip(poly, (0.0, 1.0), level)


def chord(poly: np.ndarray, level: float) -> tuple[float, float] | None:
    """Where the line ``y = level`` crosses a convex polygon: ``(x_left, x_right)``, or None."""
    xs = []
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        if (a[1] - level) * (b[1] - level) <= 0 and a[1] != b[1]:
            t = (level - a[1]) / (b[1] - a[1])
            xs.append(a[0] + t * (b[0] - a[0]))
    if len(xs) < 2:
        return None
    return min(xs), max(xs)


def inward_offset(poly: np.ndarray, distance: float) -> tuple[np.ndarray, np.ndarray]:
    """The convex polygon moved ``distance`` inwards (every edge's line shifted along its normal), as the
    intersection of the shifted half-planes; edge labels name the original edge each lies along (edges
    shorter than the shift vanish).  Empty where nothing is left."""
    n, _, c = edge_normals(poly)
    lo, hi = poly.min(axis=0) - 1.0, poly.max(axis=0) + 1.0
    out = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])
    labels = np.full(4, -1)
    for i in range(len(poly)):
        out, labels = clip(out, n[i], c[i] - distance, labels, i)
        if len(out) == 0:
            break
    return out, labels


def perimeter(poly: np.ndarray) -> float:
    d = np.roll(poly, -1, axis=0) - poly
    return float(np.hypot(d[:, 0], d[:, 1]).sum())


def signed_distance(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Distance of ``points`` to the convex polygon's outline, negative inside."""
    n, _, c = edge_normals(poly)
    inside_depth = (points @ n.T - c[None, :]).max(axis=1)          # <= 0 inside: minus the depth
    a = poly[None, :, :]
    d = (np.roll(poly, -1, axis=0) - poly)[None, :, :]
    rel = points[:, None, :] - a
    t = np.clip((rel * d).sum(axis=2) / (d * d).sum(axis=2), 0.0, 1.0)
    nearest = np.sqrt(((rel - t[..., None] * d) ** 2).sum(axis=2)).min(axis=1)
    return np.where(inside_depth <= 0.0, -nearest, nearest)


def convex_gap(a: np.ndarray, b: np.ndarray) -> float:
    """The distance between two counter-clockwise convex polygons where they are apart; where they
    overlap, a negative number, minus the overlap along the best separating axis.  By the separating-axis
    theorem two convex polygons are apart exactly when all of one lies outside the line of some edge of
    either; apart, the nearest points are a vertex of one and an edge of the other."""
    separation = -math.inf
    for p, q in ((a, b), (b, a)):
        n, _, c = edge_normals(p)
        separation = max(separation, float((q @ n.T - c[None, :]).min(axis=0).max()))
    if separation < 0.0:
        return separation
    return float(min(signed_distance(a, b).min(), signed_distance(b, a).min()))


def rotate(poly: np.ndarray, theta: float, about) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    about = np.asarray(about, dtype=float)
    return (poly - about) @ np.array([[c, s], [-s, c]]) + about


def thickness(poly: np.ndarray) -> float:
    """The convex polygon's smallest width: over its edges, the farthest vertex from the edge's line."""
    n, _, c = edge_normals(poly)
    return float((c[:, None] - n @ poly.T).max(axis=1).min())


def corners_and_edges(poly: np.ndarray, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """Points on the outline: each vertex, then ``round(length / spacing)`` equal intervals along each
    edge; and the edge each point starts (a vertex belongs to the edge that leaves it).  Of points closer
    than half a spacing (the corners of a very short edge) only the first is kept."""
    pts, edges = [], []
    m = len(poly)
    for i in range(m):
        a, b = poly[i], poly[(i + 1) % m]
        count = max(1, int(round(float(np.hypot(*(b - a))) / spacing)))
        t = np.arange(count) / count
        pts.append(a[None, :] + t[:, None] * (b - a)[None, :])
        edges.append(np.full(count, i))
    pts, edges = np.vstack(pts), np.concatenate(edges)
    # an edge much shorter than the spacing (one that the offset almost removed) would put its two
    # corners' points on top of each other: keep the first of any points closer than half a spacing
    keep = [0]
    for j in range(1, len(pts)):
        if np.hypot(*(pts[j] - pts[keep[-1]])) >= 0.5 * spacing:
            keep.append(j)
    if len(keep) > 1 and np.hypot(*(pts[keep[-1]] - pts[0])) < 0.5 * spacing:
        keep.pop()
    return pts[keep], edges[keep]


def centre_line(poly: np.ndarray, spacing: float) -> np.ndarray:
    """Points a ``spacing`` apart along a thin polygon's long axis (its vertices' principal direction
    through the centroid), over the polygon's length."""
    _, c = area_centroid(poly)
    rel = poly - c
    _, _, vt = np.linalg.svd(rel, full_matrices=False)
    axis = vt[0]
    t = rel @ axis
    count = max(1, int(round((t.max() - t.min()) / spacing)))
    s = np.linspace(t.min(), t.max(), count + 1) if count > 1 else np.array([0.5 * (t.min() + t.max())])
    return c[None, :] + s[:, None] * axis[None, :]
