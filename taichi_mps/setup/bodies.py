"""Body particles: the box, circle and polygon outlines laid out as wall-ring and dummy particles.

Each ring particle owns the face segment (or arc) of the outline nearest it, so the faces add up to the
perimeter; the fluid load on a body is the face pressure integrated over them (docs/method/bodies.md).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

from taichi_mps.geometry import polygon as pg
from taichi_mps.geometry.lattice import hexagonal_neighbours, hexagonal_sites
from taichi_mps.scene.schema import Body


@dataclass
class BodyParticles:
    """One body's particles in its own frame (relative to G, upright), and its face segments."""
    local: np.ndarray        # (m, 2) offsets from G in the upright pose
    ring: np.ndarray         # (m,) bool, the WALL layer
    face_a: np.ndarray       # (m, 2) outward normal of the first face segment, or 0
    face_b: np.ndarray       # (m, 2) the second (corners), or 0
    nx: float                # the outline is nx dp by ny dp (whole numbers on the square lattice; a circle's diameter)
    ny: float
    #: (m, 6): of face a, then of face b: the segment's length, the particle's depth below the face and
    #: the segment centre's shift from the particle's foot along the tangent (the normal turned +90 deg)
    face_geometry: Optional[np.ndarray] = None


def body_particles(body: Body, dp: float, cell=None) -> BodyParticles:
    """The body's particles in its own frame: :func:`box_particles`, :func:`circle_particles` or
    :func:`polygon_particles`."""
    if body.shape == "circle":
        return circle_particles(body, dp)
    if body.shape == "polygon":
        return polygon_particles(body, dp)
    return box_particles(body, dp, cell)


def polygon_particles(body: Body, dp: float) -> BodyParticles:
    """A convex polygon as layers parallel to its outline: layer ``k`` is the outline moved
    ``(k + 1/2) dp`` inwards (:func:`polygon.inward_offset`), with a particle at each of its corners and
    the rest evenly along each edge, ``round(length / dp)`` intervals to an edge, until nothing is left
    (a box's layers are then exactly :func:`box_particles`' lattice).  A layer thinner than ``0.75 dp``
    becomes the particles of its centre line, and a centre particle fills a hole of more than
    ``0.75 dp`` left inside the last layer.  The outer layer is ``WALL``, the rest ``DUMMY``, on either
    fluid lattice.

    Faces: each wall particle's foot is its projection on the outline edge its layer edge runs along;
    the outline is cut at the midpoints between consecutive feet, so the segments tile the perimeter
    exactly.  A segment that turns a corner gives its particle two faces, one on each edge, each with
    its own length, the particle's depth below that edge's line and the shift of the segment's centre
    along it (the face geometry of the hexagonal box), so the pressure's force and moment follow the
    outline's corners."""

    gx, gy = body.gravity_centre
    poly = body.polygon() - np.array([gx, gy])
    normals, edge_length, offsets = pg.edge_normals(poly)
    outline_ends = np.cumsum(edge_length)
    total = outline_ends[-1]
    points, ring, face_a, face_b, geometry = [], [], [], [], []
    k = 0
    last = None
    while True:
        layer, labels = pg.inward_offset(poly, (k + 0.5) * dp)
        if len(layer) < 3 or pg.area_centroid(layer)[0] <= 0.0 or pg.perimeter(layer) < dp:
            break
        last = layer
        thin = pg.thickness(layer) < 0.75 * dp
        if thin:
            pos = pg.centre_line(layer, dp)
            edge = None
        else:
            pos, edge = pg.corners_and_edges(layer, dp)
        n = len(pos)
        points.append(pos)
        ring.append(np.full(n, k == 0))
        fa, fb, geo = np.zeros((n, 2)), np.zeros((n, 2)), np.zeros((n, 6))
        if k == 0:
            if thin:
                raise ValueError(f"body {body.name}: the polygon is too thin for a spacing of {dp:g} m")
            original = labels[edge]
            foot = _outline_arc_length(poly, outline_ends, edge_length, pos, original)
            order = np.argsort(foot)
            f = foot[order]
            cut = 0.5 * (f + np.roll(f, -1))
            cut[-1] = 0.5 * (f[-1] + f[0] + total)
            starts = np.roll(cut, 1)
            starts[0] -= total
            for i, a_, b_ in zip(order, starts, cut):
                parts = _arc_parts(a_, b_, outline_ends, edge_length)
                if len(parts) > 2:
                    raise ValueError(f"body {body.name}: an edge of the polygon is too short for a spacing of {dp:g} m")
                for slot, (e, lo, hi) in enumerate(parts):
                    nrm = normals[e]
                    tangent = np.array([-nrm[1], nrm[0]])
                    direction = (poly[(e + 1) % len(poly)] - poly[e]) / edge_length[e]
                    centre = poly[e] + direction * 0.5 * (lo + hi)
                    (fa if slot == 0 else fb)[i] = nrm
                    geo[i, 3 * slot:3 * slot + 3] = (hi - lo, offsets[e] - float(nrm @ pos[i]),
                                                     float((centre - pos[i]) @ tangent))
        face_a.append(fa)
        face_b.append(fb)
        geometry.append(geo)
        k += 1
        if thin:
            break
    if last is not None and len(pg.inward_offset(last, 0.75 * dp)[0]) >= 3:
        points.append(pg.area_centroid(last)[1][None, :])      # a hole of more than a spacing in the middle
        ring.append(np.array([False]))
        face_a.append(np.zeros((1, 2)))
        face_b.append(np.zeros((1, 2)))
        geometry.append(np.zeros((1, 6)))
    if not points:
        raise ValueError(f"body {body.name}: the polygon is too thin for a spacing of {dp:g} m")
    width, height = body.extent
    return BodyParticles(np.concatenate(points), np.concatenate(ring), np.concatenate(face_a),
                         np.concatenate(face_b), width / dp, height / dp, np.concatenate(geometry))


def _outline_arc_length(poly, ends, lengths, pos, edge):
    """Arc length along the outline (from vertex 0) of each wall particle's foot: the particle projected
    on its edge's line, clamped to the edge."""
    start = poly[edge]
    direction = (np.roll(poly, -1, axis=0)[edge] - start) / lengths[edge][:, None]
    t = np.clip(((pos - start) * direction).sum(axis=1), 0.0, lengths[edge])
    return ends[edge] - lengths[edge] + t


def _arc_parts(a: float, b: float, ends, lengths):
    """The arc ``[a, b]`` of the outline (arc lengths, modulo the perimeter) split at the vertices:
    ``(edge, from, to)`` in each edge's own arc length, in order."""
    total = ends[-1]
    sm = a % total
    e = min(int(np.searchsorted(ends, sm, side="right")), len(ends) - 1)
    lo = min(max(sm - (ends[e] - lengths[e]), 0.0), lengths[e])
    left = b - a
    parts = []
    while left > 1e-12 * total:
        hi = min(lengths[e], lo + left)
        if hi - lo > 1e-12 * total:
            parts.append((e, lo, hi))
        left -= hi - lo
        e = (e + 1) % len(ends)
        lo = 0.0
    return parts


def circle_particles(body: Body, dp: float) -> BodyParticles:
    """A circular cylinder of radius ``R`` as concentric rings: ring ``k`` at radius ``R - (k + 1/2) dp``
    with ``round(2 pi r_k / dp)`` particles evenly spaced (each ring turned half a spacing from the one
    outside it), down to the last ring of radius at least ``dp/2``.  The outer ring is ``WALL``, the rest
    ``DUMMY``, on either fluid lattice.  Each ring particle owns the arc of the outline between its
    neighbours' bisectors, taken as a face segment of the arc's length ``2 pi R / n_0`` along the radial
    normal, ``dp/2`` outside the particle: the segments add up to the circumference, and their normals
    are the circle's, so a uniform pressure gives no net force and every segment's force passes through
    the centre (a circle feels no moment about its centre from pressure)."""
    R = float(body.radius)
    gx, gy = body.gravity_centre
    cx, cy = body.center[0] - gx, body.center[1] - gy
    points, ring, normals, lengths = [], [], [], []
    k = 0
    while R - (k + 0.5) * dp >= 0.5 * dp - 1e-12:
        r = R - (k + 0.5) * dp
        n = max(3, int(round(2 * math.pi * r / dp)))
        phi = 2 * math.pi * (np.arange(n) + 0.5 * (k % 2)) / n
        points.append(np.column_stack([cx + r * np.cos(phi), cy + r * np.sin(phi)]))
        ring.append(np.full(n, k == 0))
        normals.append(np.column_stack([np.cos(phi), np.sin(phi)]) if k == 0 else np.zeros((n, 2)))
        lengths.append(np.full(n, 2 * math.pi * R / n if k == 0 else 0.0))
        k += 1
    if R - (k - 0.5) * dp > dp:          # a hole of more than a spacing left in the middle
        points.append(np.array([[cx, cy]]))
        ring.append(np.array([False]))
        normals.append(np.zeros((1, 2)))
        lengths.append(np.zeros(1))
    local = np.concatenate(points)
    face_a = np.concatenate(normals)
    length = np.concatenate(lengths)
    geometry = np.zeros((len(local), 6))
    geometry[:, 0] = length
    geometry[length > 0, 1] = 0.5 * dp
    return BodyParticles(local, np.concatenate(ring), face_a, np.zeros_like(face_a), 2 * R / dp, 2 * R / dp, geometry)


def box_particles(body: Body, dp: float, cell=None) -> BodyParticles:
    """Lattice of the box in its frame; the number of particles per side is ``round(size / dp)``.

    With ``cell = (a, h)`` (the hexagonal lattice of :func:`taichi_mps.scene.lattice_geometry`) the box
    is instead made of the fluid lattice's own sites inside its outline, taken in its upright pose at its
    centre (:func:`hexagonal_box_particles`)."""
    if cell is not None:
        return hexagonal_box_particles(body, dp, cell)
    nx = max(3, int(round(body.size[0] / dp)))
    ny = max(3, int(round(body.size[1] / dp)))
    gx, gy = body.gravity_centre
    I, J = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    I, J = I.ravel(), J.ravel()
    # centred on the geometric centre, in a box of nx dp by ny dp
    x = body.center[0] - gx + (I + 0.5 - 0.5 * nx) * dp
    y = body.center[1] - gy + (J + 0.5 - 0.5 * ny) * dp
    face_a = np.zeros((I.size, 2))
    face_b = np.zeros((I.size, 2))
    normals = []
    for cond, n in ((I == 0, (-1.0, 0.0)), (I == nx - 1, (1.0, 0.0)), (J == 0, (0.0, -1.0)), (J == ny - 1, (0.0, 1.0))):
        normals.append((cond, np.array(n)))
    filled = np.zeros(I.size, dtype=int)
    for cond, n in normals:
        first = cond & (filled == 0)
        second = cond & (filled == 1)
        face_a[first] = n
        face_b[second] = n
        filled += cond.astype(int)
    ring = filled > 0
    geometry = np.zeros((I.size, 6))
    geometry[np.abs(face_a).sum(axis=1) > 0, 0:2] = (dp, 0.5 * dp)
    geometry[np.abs(face_b).sum(axis=1) > 0, 3:5] = (dp, 0.5 * dp)
    return BodyParticles(np.column_stack([x, y]), ring, face_a, face_b, nx, ny, geometry)


def hexagonal_box_particles(body: Body, dp: float, cell) -> BodyParticles:
    """The box on the hexagonal lattice: the lattice sites of the upright outline (``B x H`` exactly, at
    ``body.center``), so that an upright box continues the fluid's lattice as the tank walls do.

    The ring (``WALL``) is every site with one of its six nearest lattice positions outside; the rest are
    ``DUMMY``.  Faces: a site of the lowest (highest) row owns the bottom (top) face over its own
    ``a``-wide band along the row (the row's end sites' bands run on to the corners), a row's first
    (last) site owns the left (right) face over its row's ``h``-high band (the lowest and highest rows'
    run on to the corners), so the segments add up to the perimeter.  Each face
    segment keeps the particle's distance to it and the shift of the segment's centre along the face,
    over which :meth:`MPSModel.face_pressure` carries the pressure (on the square lattice always
    ``dp/2`` and 0), and its load acts at that centre.  A heeled box is this lattice rotated, as the square
    box's is."""

    a, h = cell[0] * dp, cell[1] * dp
    B, Hb = body.size
    cx, cy = body.center
    left, right, bottom, top = cx - 0.5 * B, cx + 0.5 * B, cy - 0.5 * Hb, cy + 0.5 * Hb
    pos = hexagonal_sites(left - a, right + a, bottom - h, top + h, a, h)
    pos = pos[(pos[:, 0] >= left) & (pos[:, 0] <= right) & (pos[:, 1] >= bottom) & (pos[:, 1] <= top)]
    x, y = pos[:, 0], pos[:, 1]
    near = hexagonal_neighbours(pos, a, h)
    outside = (near[..., 0] < left) | (near[..., 0] > right) | (near[..., 1] < bottom) | (near[..., 1] > top)
    ring = outside.any(axis=1)
    first_in_row, last_in_row = x - a < left, x + a > right
    lowest, highest = y - h < bottom, y + h > top
    x_lo = np.where(first_in_row, left, np.maximum(x - 0.5 * a, left))
    x_hi = np.where(last_in_row, right, np.minimum(x + 0.5 * a, right))
    y_lo = np.where(lowest, bottom, np.maximum(y - 0.5 * h, bottom))
    y_hi = np.where(highest, top, np.minimum(y + 0.5 * h, top))
    along, across = x_hi - x_lo, y_hi - y_lo
    x_mid, y_mid = 0.5 * (x_lo + x_hi) - x, 0.5 * (y_lo + y_hi) - y
    # (which sites, normal, length, depth, shift along the tangent (-n_y, n_x))
    faces = [(lowest, (0.0, -1.0), along, y - bottom, x_mid), (highest, (0.0, 1.0), along, top - y, -x_mid),
             (first_in_row, (-1.0, 0.0), across, x - left, -y_mid), (last_in_row, (1.0, 0.0), across, right - x, y_mid)]
    face_a = np.zeros((len(pos), 2))
    face_b = np.zeros((len(pos), 2))
    geometry = np.zeros((len(pos), 6))
    filled = np.zeros(len(pos), dtype=int)
    for cond, normal, length, depth, shift in faces:
        first, second = cond & (filled == 0), cond & (filled == 1)
        face_a[first] = normal
        face_b[second] = normal
        geometry[first, 0:3] = np.column_stack([length, depth, shift])[first]
        geometry[second, 3:6] = np.column_stack([length, depth, shift])[second]
        filled += cond.astype(int)
    if np.any(filled > 2) or np.any(ring & (filled == 0)):
        raise ValueError(f"body {body.name}: {Hb} m is too thin for the hexagonal lattice of row {h:.4g} m")
    gx, gy = body.gravity_centre
    return BodyParticles(pos - np.array([gx, gy]), ring, face_a, face_b, B / dp, Hb / dp, geometry)
