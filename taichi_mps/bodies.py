"""Rigid bodies: box and circle geometry in particles, the rigid-body equations of eq. 20 and their coupling.

Choices (DESIGN.md 3.5), stated here and tested in ``tests/test_bodies.py``:

* **Geometry.**  A box is a lattice of spacing ``dp`` aligned with its own outline: particle centres at
  ``(i + 1/2) dp`` from the corner, the outer ring ``WALL`` (PPE unknowns like the tank's wall layer),
  everything inside ``DUMMY`` (pressure extrapolated from the nearest ring particle).  The outline is
  represented exactly: each ring particle owns one face segment of length ``dp`` (two at a corner), so the
  segments add up to the perimeter.  Fluid lattice sites closer than ``dp/4`` to the outline, or inside
  it, are removed (``scene.BODY_CLEARANCE``).  On the hexagonal lattice (``discretisation.lattice``) a
  box is instead the lattice's own sites inside its outline and only the sites inside are removed
  (:func:`hexagonal_box_particles`).  A circular cylinder is concentric rings on either lattice, each
  ring particle owning an arc of the circumference (:func:`circle_particles`).
* **Fluid force: the pressure on the outline.**  ``F = -sum_faces P_face n dp`` and its moment about G.
  The pairwise reaction of the default gradient (``P_j - P_hat_i``) cannot serve: it carries pressure
  *differences* only, so the buoyancy it gives is of order ``rho g dp`` per wetted particle instead of
  ``rho g d`` (measured in ``tests/test_bodies.py``).  ``P_face`` is the ring particle's pressure carried
  to the face point (``dp/2`` outwards) with the normal gradient ``-rho (g n_y + a_n)`` the fluid has at
  a wall whose point accelerates by ``a_n`` along ``n``, plus the half-spacing offset of the discrete free
  surface: MPS sets ``P = 0`` on the centres of the top particles, ``dp/2`` below the water's true
  surface, so every pressure in the water is ``rho g dp/2`` short of the physical one.  Together:
  ``P_face = P_j + rho (dp/2) (g (1 - n_y) - a_n)`` on a wetted face (``P_j > 0`` or a fluid particle
  within 1.1 dp), 0 on a dry one.  Momentum is therefore not exchanged pair by pair: the fluid feels the body
  through the ring and dummy pressures in its own gradient, the body feels the integrated face pressure.
  The viscous force is the exact pairwise reaction of the fluid's viscous term.
* **Coupling: staggered with an added-mass stabiliser.**  The body is known at step ``n`` while the fluid
  step runs; the fluid load then integrates it (symplectic Euler).  A staggered scheme is unstable when
  the added mass ``m_a`` exceeds the body's mass, because the load reacts to the body's previous
  acceleration, ``F ~ -m_a a^n``.  Each free degree of freedom is therefore advanced with
  ``(M + m~) a^{n+1} = Q^{n+1} + m~ a^n``: identical at steady state, with amplification
  ``(m~ - m_a) / (M + m~)`` instead of ``-m_a / M``, so any estimate ``m~`` above ``(m_a - M)/2`` is stable.
  The default estimates are the flat-plate values of a box of half-width ``b`` and draft ``d`` at a free
  surface (heave ``rho pi b^2 / 2``, surge ``rho pi d^2 / 2``, roll ``rho pi b^4 / 16``); ``added_mass:
  [0, 0, 0]`` gives the plain staggered scheme.  (We chose this over the passively-moving-solid model and
  over sub-iterations: it costs nothing per step and needs no second pressure solve.)
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from .config import MOORING_STEP_LIMIT, Body, Scene, mooring_step_number
from .scene import FIRST_BODY  # noqa: F401  (boundary id of body 0; re-exported)
DOFS = ("surge", "heave", "roll")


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
    from . import polygon as pg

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
    from .scene import hexagonal_neighbours, hexagonal_sites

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


def rotation(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def outline_distance(points: np.ndarray, body: Body, nx: int, ny: int, dp: float) -> np.ndarray:
    """Signed distance of ``points`` to the outline in its initial pose (negative inside): the box of
    ``nx dp`` by ``ny dp``, the circle of diameter ``nx dp``, or the polygon."""
    gx, gy = body.gravity_centre
    R = rotation(math.radians(body.initial_roll_deg))
    local = (points - np.array([gx, gy])) @ R          # world -> body frame (R^T p, row vectors)
    cx, cy = body.center[0] - gx, body.center[1] - gy
    if body.shape == "circle":
        return np.hypot(local[:, 0] - cx, local[:, 1] - cy) - 0.5 * nx * dp
    if body.shape == "polygon":
        from .polygon import signed_distance

        return signed_distance(local, body.polygon() - np.array([gx, gy]))
    hx, hy = 0.5 * nx * dp, 0.5 * ny * dp
    qx = np.abs(local[:, 0] - cx) - hx
    qy = np.abs(local[:, 1] - cy) - hy
    outside = np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0))
    inside = np.minimum(np.maximum(qx, qy), 0.0)
    return outside + inside


def default_added_mass(body: Body, scene: Scene) -> tuple[float, float, float]:
    """Flat-plate estimates at a free surface (see the module docstring); only their size matters.  A
    circle: the half-immersed cylinder's ``rho pi R^2 / 2`` in surge and heave, and in roll that surge
    value times the squared distance from G to the centre (a circle turning about its centre moves
    no water)."""
    rho = scene.physics.density
    if body.shape == "circle":
        m = rho * math.pi * body.radius ** 2 / 2
        gx, gy = body.gravity_centre
        return (m, m, m * ((body.center[0] - gx) ** 2 + (body.center[1] - gy) ** 2))
    b = 0.5 * body.extent[0]
    depth = scene.water.depth if scene.water.depth is not None else body.center[1]
    draft = min(max(depth - body.keel, 0.0), body.extent[1])
    return (rho * math.pi * draft ** 2 / 2, rho * math.pi * b * b / 2, rho * math.pi * b ** 4 / 16)


def circle_segment(radius: float, draft: float) -> tuple[float, float, float]:
    """A circle of ``radius`` immersed to ``draft`` (0 to 2R above its lowest point): the immersed area,
    its centroid's height above the lowest point (KB) and the waterline's half-width."""
    d = min(max(draft, 0.0), 2 * radius)
    h = radius - d                                  # the centre above the waterline
    half = math.sqrt(max(radius * radius - h * h, 0.0))
    area = radius * radius * math.acos(max(-1.0, min(1.0, h / radius))) - h * half
    if area <= 0.0:
        return 0.0, 0.0, 0.0
    return area, radius - 2.0 * half ** 3 / (3.0 * area), half


def equilibrium_draft(body: Body, scene: Scene) -> float:
    """Draft at which the upright body's buoyancy carries its weight (may reach its height: then it
    sinks): a box's ``m / (rho B)``; a circle's by bisection on :func:`circle_segment`'s area (the
    volume ratio times the diameter where it is denser than the water)."""
    displaced = body.body_mass / scene.physics.density
    if body.shape == "polygon":
        bottom = body.keel
        Hb = body.extent[1]
        if displaced >= body.area:
            return Hb * displaced / body.area
        lo, hi = 0.0, Hb
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if polygon_section(body, bottom + mid)[0] < displaced else (lo, mid)
        return 0.5 * (lo + hi)
    if body.shape == "circle":
        R = body.radius
        if displaced >= math.pi * R * R:
            return 2 * R * displaced / (math.pi * R * R)
        lo, hi = 0.0, 2 * R
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if circle_segment(R, mid)[0] < displaced else (lo, mid)
        return 0.5 * (lo + hi)
    return displaced / body.extent[0]


def hydrostatics(body: Body, scene: Scene) -> dict:
    """Upright body at the still level: draft, displaced area, buoyancy, KB, BM, GM, C44, the waterline's
    width and KG.  A box is wall-sided; a circle's metacentre is its centre (``KB + BM = R`` at any
    draft), so ``GM`` is the height of the centre above G.

    The draft is the one the body is placed at (``placed_draft``) where it cannot heave (held, forced, or
    heave not free: the paper's cases), and its equilibrium draft where it heaves freely (``draft_from``
    says which), since that is where it rolls; the centre of gravity keeps its height above the keel."""
    rho, g = scene.physics.density, scene.physics.gravity
    _, Hb = body.extent
    bottom = body.keel
    depth = scene.water.depth
    if depth is None:
        return {}
    placed = min(max(depth - bottom, 0.0), Hb)
    d, draft_from = placed, "placement"
    if "heave" in body.free and body.motion is None and 0.0 < equilibrium_draft(body, scene) < Hb:
        d, draft_from = equilibrium_draft(body, scene), "equilibrium"
    kg = body.gravity_centre[1] - bottom           # centre of gravity above the keel
    waterline_centre = body.center[0]
    x_b = body.center[0]                            # the centre of buoyancy's x, upright
    if body.shape == "circle":
        area, kb, half = circle_segment(body.radius, d)
        waterline = 2 * half
    elif body.shape == "polygon":
        area, centroid, ends = polygon_section(body, bottom + d)
        kb = float(centroid[1] - bottom) if area > 0 else 0.0
        x_b = float(centroid[0]) if area > 0 else x_b
        waterline = float(ends[1] - ends[0]) if ends is not None else 0.0
        if ends is not None:
            waterline_centre = float(0.5 * (ends[0] + ends[1]))
    else:
        waterline = body.extent[0]
        area, kb = waterline * d, 0.5 * d
    bm = waterline ** 3 / (12 * area) if area > 0 else math.inf
    # a circle's metacentre is its centre at every draft: GM is G's depth below it, taken directly (as
    # R - KG it came out 2.8e-17 m for G at the centre, a roll period of 3.4e7 s in analyze's free-roll fit)
    gm = body.center[1] - body.gravity_centre[1] if body.shape == "circle" and area > 0 else kb + bm - kg
    if abs(gm) < 1e-12 * max(body.extent):
        gm = 0.0                 # a zero that rounding left (the lopsided triangle's: -1.4e-17 m)
    return {"draft": d, "placed_draft": placed, "draft_from": draft_from, "area": area, "buoyancy": rho * g * area,
            "KB": kb, "BM": bm, "GM": gm, "C44": rho * g * area * gm, "waterline": waterline, "KG": kg,
            "waterline_centre": waterline_centre, "x_B": x_b}


def outline_polygon(body: Body) -> Optional[np.ndarray]:
    """The upright outline as a counter-clockwise polygon in the tank's frame: a box's four corners, a
    polygon's vertices; None for a circle."""
    if body.shape == "polygon":
        return body.polygon()
    if body.shape == "circle":
        return None
    (cx, cy), (w, h) = body.center, body.size
    return np.array([[cx - w / 2, cy - h / 2], [cx + w / 2, cy - h / 2], [cx + w / 2, cy + h / 2],
                     [cx - w / 2, cy + h / 2]])


def polygon_section(body: Body, level: float, theta: float = 0.0):
    """A box or polygon body, rolled by ``theta`` about G (G in place), cut at ``y = level``: the area
    below, its centroid and the waterline's ends ``(x_left, x_right)`` (None where the level misses it)."""
    from . import polygon as pg

    poly = outline_polygon(body)
    if theta:
        poly = pg.rotate(poly, theta, body.gravity_centre)
    part, _ = pg.below(poly, level)
    area, centroid = pg.area_centroid(part) if len(part) else (0.0, np.zeros(2))
    return area, centroid, pg.chord(poly, level)


def wetted_hull(body: Body, scene: Scene) -> Optional[np.ndarray]:
    """The upright body's wetted contour at its draft (``hydrostatics``), as potential flow wants it
    (``potential_flow.FloatingSection``): vertices from the +x waterline end down round the keel to the
    -x one, x from ``center``, z from the still water; None where it does not pierce the surface."""
    from . import polygon as pg

    h = hydrostatics(body, scene)
    if not h or not 0.0 < h["draft"] < body.extent[1]:
        return None
    level = body.keel + h["draft"]
    part, labels = pg.below(body.polygon(), level)
    if len(part) < 3:
        return None
    # counter-clockwise, the waterline edge (label -1) runs from the +x end to the -x end: start after it
    k = int(np.flatnonzero(labels == -1)[0])
    path = np.roll(part, -(k + 1), axis=0)        # from the -x end, down and round, to the +x end
    hull = path[::-1] - np.array([body.center[0], level])
    hull[0, 1] = hull[-1, 1] = 0.0
    return hull




def wall_sided_moment(body: Body, scene: Scene, theta: float) -> float:
    """Restoring moment rho g A sin(theta) (GM + BM tan^2(theta) / 2) about G (REFERENCE.md 3)."""
    h = hydrostatics(body, scene)
    return scene.physics.density * scene.physics.gravity * h["area"] * math.sin(theta) * (
        h["GM"] + 0.5 * h["BM"] * math.tan(theta) ** 2)


def restoring_moment(body: Body, scene: Scene, theta: float) -> float:
    """The hydrostatic restoring moment about G of the body held with G in place and rolled by ``theta``
    (the fluid's moment is its negative).  A circle, exactly: the buoyancy of the segment below the
    still level acts up through the centre ``O``, which the roll moves to ``G + R(theta) (O - G)``, so
    the moment is ``rho g A(d(theta)) (x_G - x_O)`` with the draft ``d`` that the centre's new height
    gives.  A box or a polygon, exactly: the part under the still level of the outline rolled about G,
    its buoyancy acting up through that part's centroid B: ``rho g A (x_G - x_B)``.  For a box with G on
    its centreline, while the waterline stays on its sides, that is :func:`wall_sided_moment`; with G
    off the centreline it also holds the upright moment ``rho g A (x_G - x_centre)``."""
    if body.shape != "circle":
        area, centroid, _ = polygon_section(body, scene.water.depth, theta)
        return scene.physics.density * scene.physics.gravity * area * (body.gravity_centre[0] - centroid[0])
    gx, gy = body.gravity_centre
    ox, oy = body.center[0] - gx, body.center[1] - gy
    c, s = math.cos(theta), math.sin(theta)
    x_o, y_o = gx + c * ox - s * oy, gy + s * ox + c * oy
    area = circle_segment(body.radius, scene.water.depth - (y_o - body.radius))[0]
    return scene.physics.density * scene.physics.gravity * area * (gx - x_o)


def equilibrium_heel(body: Body, scene: Scene, limit_deg: float = 80.0) -> float:
    """The heel (rad) at which the body held with G in place floats in balance, the root of
    :func:`restoring_moment` that a release from upright rolls to: 0 where upright is balanced (G over
    the centre of buoyancy), otherwise found stepping half a degree at a time the way the upright
    moment turns it, then by bisection.  NaN where no balance is found within ``limit_deg`` (it
    capsizes) or the body is not immersed.  Where G is in place, the draft does not adjust: the case of
    the paper's bodies, rolling about a fixed G."""
    if scene.water.depth is None:
        return math.nan
    upright = restoring_moment(body, scene, 0.0)
    scale = scene.physics.density * scene.physics.gravity * body.area * max(body.extent)
    if scale <= 0 or not math.isfinite(upright):
        return math.nan
    if abs(upright) <= 1e-12 * scale:
        return 0.0
    way = -math.copysign(1.0, upright)             # a positive restoring moment turns it to negative heel
    step = math.radians(0.5)
    a, fa = 0.0, upright
    while abs(a) < math.radians(limit_deg):
        b = a + way * step
        fb = restoring_moment(body, scene, b)
        if fb == 0.0:
            return b
        if (fa > 0) != (fb > 0):
            for _ in range(60):
                m = 0.5 * (a + b)
                fm = restoring_moment(body, scene, m)
                if (fm > 0) == (fa > 0):
                    a, fa = m, fm
                else:
                    b = m
            return 0.5 * (a + b)
        a, fa = b, fb
    return math.nan


@dataclass
class RigidBody:
    """State and equations of motion (eq. 20) of one body; ``x``, ``y`` is G, ``theta`` the roll (rad)."""
    spec: Body
    index: int
    start: int                     # its particles: start <= i < end
    end: int
    mass: float
    inertia: float
    gravity: float
    added_mass: tuple[float, float, float]
    state: np.ndarray = field(default_factory=lambda: np.zeros(6))      # x, y, theta, u, v, omega
    acceleration: np.ndarray = field(default_factory=lambda: np.zeros(3))
    load: np.ndarray = field(default_factory=lambda: np.zeros(3))        # Fx, Fy, M_B (fluid only)
    #: the load integrated over the steps since the last row (N s, N m s) and their duration (s)
    load_impulse: np.ndarray = field(default_factory=lambda: np.zeros(3))
    load_time: float = 0.0
    rest: np.ndarray = field(default_factory=lambda: np.zeros(3))        # x, y, theta at t = 0
    #: each mooring line's fairlead relative to G in the upright body frame, and its unstretched length
    fairlead_offsets: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    mooring_rest_lengths: np.ndarray = field(default_factory=lambda: np.zeros(0))
    #: the moorings' load on the body (Fx, Fy, moment about G) in the last step, taken at its start
    mooring_load: np.ndarray = field(default_factory=lambda: np.zeros(3))
    #: per mooring line, a catenary whose taut stiffness EA / L the scene's step cannot carry
    taut_too_stiff: list = field(default_factory=list)

    @property
    def name(self) -> str:
        return self.spec.name

    def is_free(self, dof: int) -> bool:
        return DOFS[dof] in self.spec.free

    def prescribed(self, dof: int, t: float) -> Optional[tuple[float, float]]:
        """(displacement, velocity) of a prescribed dof at ``t`` (rad and rad/s for roll), else None."""
        m = self.spec.motion
        if m is None or m.dof != DOFS[dof]:
            return None
        amp = math.radians(m.amplitude) if dof == 2 else m.amplitude
        w = 2 * math.pi / m.period
        ramp_t = m.ramp_periods * m.period
        if ramp_t > 0 and t < ramp_t:
            r = 0.5 * (1 - math.cos(math.pi * t / ramp_t))
            dr = 0.5 * math.pi / ramp_t * math.sin(math.pi * t / ramp_t)
        else:
            r, dr = 1.0, 0.0
        return amp * r * math.sin(w * t), amp * (dr * math.sin(w * t) + r * w * math.cos(w * t))

    def mooring_lines(self, state: Optional[np.ndarray] = None) -> list[dict]:
        """Each mooring line in ``state`` (default the body's own): its fairlead, length, tension and
        the force it puts on the body.  A line is a linear spring between the anchor and the fairlead
        (which turns with the body about G): ``T = k (l - l0) + c dl/dt`` while stretched and not
        negative (a line cannot push; ``compression: true``, a spring, may), none when slack; the force
        on the body is ``T`` along the line towards the anchor."""
        x, y, th, u, v, om = self.state if state is None else state
        c, s = math.cos(th), math.sin(th)
        out = []
        for line, (ox, oy), rest in zip(self.spec.moorings, self.fairlead_offsets, self.mooring_rest_lengths):
            rx, ry = c * ox - s * oy, s * ox + c * oy              # fairlead - G in the tank's frame
            px, py = x + rx, y + ry
            dx, dy = px - line.anchor[0], py - line.anchor[1]
            length = math.hypot(dx, dy)
            if line.type == "catenary":
                fx, fy, tension = self._catenary_force(
                    line, dx, dy, bool(self.taut_too_stiff) and self.taut_too_stiff[len(out)])
            else:
                ex, ey = (dx / length, dy / length) if length > 0 else (0.0, 0.0)
                rate = (u - om * ry) * ex + (v + om * rx) * ey     # dl/dt: the fairlead's speed along the line
                tension = line.stiffness * (length - rest) + line.damping * rate
                if not line.compression and (length <= rest or tension < 0.0):
                    tension = 0.0
                fx, fy = -tension * ex, -tension * ey
            out.append({"fairlead": (px, py), "length": length, "tension": tension, "force": (fx, fy),
                        "moment": rx * fy - ry * fx})
        return out

    def _catenary_force(self, line, dx: float, dy: float, taut_too_stiff: bool) -> tuple[float, float, float]:
        """(Fx, Fy, tension) of a catenary line on the body, its fairlead ``(dx, dy)`` from the anchor:
        ``(-H sign(dx), -V)`` and ``sqrt(H^2 + V^2)`` (:func:`taichi_mps.catenary.fairlead_tension`,
        solved from Peyrot and Goulois's start every time, so that a resumed run repeats the whole one
        to the bit).  A line pulled taut whose ``EA / L`` the explicit update cannot carry at the scene's
        step (``taut_too_stiff``) stops the run with that diagnosis."""
        from .catenary import fairlead_tension, is_taut
        from .solver import DivergenceError

        if taut_too_stiff and is_taut(dx, dy, line.length):
            raise DivergenceError(
                f"body {self.name!r}: the catenary from ({line.anchor[0]:g}, {line.anchor[1]:g}) was pulled taut "
                f"(chord {math.hypot(dx, dy):.4g} m, length {line.length:g} m); taut, its stiffness EA / L = "
                f"{line.taut_stiffness:.4g} N/m is too stiff for the explicit update at this time step on a body of "
                f"{self.mass:.4g} kg/m: a smaller time.dt, a softer axial_stiffness or a longer line")
        try:
            H, V = fairlead_tension(dx, dy, line.length, line.weight, line.axial_stiffness, line.seabed)
        except ArithmeticError as e:
            raise DivergenceError(f"body {self.name!r}: the mooring line from ({line.anchor[0]:g}, "
                                  f"{line.anchor[1]:g}): {e}") from None
        return (-H if dx >= 0.0 else H), -V, math.hypot(H, V)

    def mooring_force(self, state: Optional[np.ndarray] = None) -> np.ndarray:
        """The moorings' (Fx, Fy, moment about G) on the body in ``state`` (default now)."""
        total = np.zeros(3)
        for line in self.mooring_lines(state):
            total += (line["force"][0], line["force"][1], line["moment"])
        return total

    def advance(self, load: np.ndarray, t1: float, dt: float):
        """One step to ``t1`` under the fluid load (Fx, Fy, M about G) of this step and the moorings'
        load at the step's start (explicit: ``check`` keeps ``dt sqrt(k / m)`` small)."""
        self.load = np.asarray(load, dtype=float)
        self.load_impulse += dt * self.load
        self.load_time += dt
        inertia = (self.mass, self.mass, self.inertia)
        self.mooring_load = self.mooring_force() if self.spec.moorings else np.zeros(3)
        q = (self.load[0] + self.mooring_load[0], self.load[1] - self.mass * self.gravity + self.mooring_load[1],
             self.load[2] + self.mooring_load[2])
        for dof in range(3):
            p = self.prescribed(dof, t1)
            if p is not None:
                disp, vel = p
                self.acceleration[dof] = (vel - self.state[3 + dof]) / dt
                self.state[dof] = self.rest[dof] + disp
                self.state[3 + dof] = vel
            elif self.is_free(dof):
                m_tilde = self.added_mass[dof]
                a = (q[dof] + m_tilde * self.acceleration[dof]) / (inertia[dof] + m_tilde)
                self.acceleration[dof] = a
                self.state[3 + dof] += dt * a
                self.state[dof] += dt * self.state[3 + dof]
            else:
                self.acceleration[dof] = 0.0
                self.state[3 + dof] = 0.0

    def interval_load(self) -> np.ndarray:
        """The fluid load averaged over the steps since the last call (weighted by their durations), or
        the last step's where none was taken; the average restarts.

        ``bodies.csv`` writes this mean over each output interval, not the last step's load: a load that
        swings from step to step (the pressure's period-2 mode under a body, docs/floating-bodies.md)
        would otherwise be sampled in one phase whenever the interval holds an even number of steps.
        The mean over ``(t_prev, t]`` is centred half an interval before the row's ``t``;
        :func:`roll_analysis.loads_at_row_times` puts it back at the row times."""
        if self.load_time > 0.0:
            mean = self.load_impulse / self.load_time
        else:
            mean = self.load.copy()
        self.load_impulse[:] = 0.0
        self.load_time = 0.0
        return mean

    def row(self, t: float) -> dict:
        """One ``bodies.csv`` row: the state at ``t`` and the fluid load over the interval ending at ``t``."""
        x, y, th, u, v, om = (float(q) for q in self.state)
        fx, fy, mb = (float(q) for q in self.interval_load())
        return {"t": t, "body": self.name, "x": x, "y": y, "theta_deg": math.degrees(th), "u": u, "v": v,
                "omega": om, "Fx": fx, "Fy": fy, "M_B": mb}

    def mooring_rows(self, t: float) -> list[dict]:
        """The ``moorings.csv`` rows at ``t``: each line's tension, length and force on the body."""
        return [{"t": t, "body": self.name, "line": j, "tension": line["tension"], "length": line["length"],
                 "Fx": line["force"][0], "Fy": line["force"][1], "M": line["moment"]}
                for j, line in enumerate(self.mooring_lines())]


BODY_COLUMNS = ["t", "body", "x", "y", "theta_deg", "u", "v", "omega", "Fx", "Fy", "M_B"]
#: ``moorings.csv``: tension (N/m, per metre of span), length (m), the line's force on the body (N/m) and
#: its moment about G (N m/m), per line (numbered from 0 in the body's ``moorings``)
MOORING_COLUMNS = ["t", "body", "line", "tension", "length", "Fx", "Fy", "M"]


def _central_difference(body: RigidBody, value, k: int, step: float) -> np.ndarray:
    """d value(state) / d state[k] at the body's present state, by central differences."""
    plus, minus = body.state.copy(), body.state.copy()
    plus[k] += step
    minus[k] -= step
    return (np.asarray(value(plus)) - np.asarray(value(minus))) / (2 * step)


def mooring_matrices(body: RigidBody, step: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
    """The moorings' linearised stiffness ``K`` and damping ``B`` (3 x 3 in surge, heave, roll about G)
    about the body's present state: ``F = F0 - K dq - B dq'`` for small changes of the pose and its
    rate, by central differences of :meth:`RigidBody.mooring_lines` (a pretension's geometric stiffness
    included).  A slack line adds nothing."""
    K = np.zeros((3, 3))
    B = np.zeros((3, 3))
    for j in range(3):
        for matrix, k in ((K, j), (B, 3 + j)):
            matrix[:, j] = -_central_difference(body, body.mooring_force, k, step)
    return K, B


def tension_gradients(body: RigidBody, step: float = 1e-6) -> np.ndarray:
    """d(tension of each line)/d(surge, heave, roll) at the body's present state (lines x 3), by central
    differences: for a catenary, whose tension is smooth in the pose (a spring's has a kink at its rest
    length)."""
    def tensions(state):
        return [line["tension"] for line in body.mooring_lines(state)]

    return np.column_stack([_central_difference(body, tensions, k, step) for k in range(3)])


def start_body(spec: Body, scene: Scene) -> RigidBody:
    """The :class:`RigidBody` of one of a scene's bodies in its start pose (no particles)."""
    [body] = make_bodies(scene.model_copy(update={"bodies": [spec]}), [(0, 0)])
    return body


def spec_mooring_matrices(spec: Body, scene: Scene) -> Optional[tuple[np.ndarray, np.ndarray]]:
    """:func:`mooring_matrices` of a scene's body in its start pose, or None where it has no moorings."""
    return mooring_matrices(start_body(spec, scene)) if spec.moorings else None


def make_bodies(scene: Scene, ranges: list[tuple[int, int]]) -> list[RigidBody]:
    out = []
    for k, (spec, (start, end)) in enumerate(zip(scene.bodies, ranges)):
        gx, gy = spec.gravity_centre
        th = math.radians(spec.initial_roll_deg)
        added = spec.added_mass if spec.added_mass is not None else default_added_mass(spec, scene)
        body = RigidBody(spec=spec, index=k, start=start, end=end, mass=spec.body_mass, inertia=spec.body_inertia,
                         gravity=scene.physics.gravity, added_mass=tuple(float(a) for a in added))
        body.state[:] = (gx, gy, th, 0.0, 0.0, 0.0)
        body.rest[:] = (gx, gy, th)
        p = [body.prescribed(d, 0.0) for d in range(3)]
        for d in range(3):
            if p[d] is not None:
                body.state[d] += p[d][0]
                body.state[3 + d] = p[d][1]
        if spec.moorings:
            body.taut_too_stiff = [m.taut_stiffness is not None and mooring_step_number(
                scene.time.dt, m.taut_stiffness, spec.body_mass) > MOORING_STEP_LIMIT for m in spec.moorings]
            body.fairlead_offsets = np.array([(m.fairlead[0] - gx, m.fairlead[1] - gy) for m in spec.moorings])
            body.mooring_rest_lengths = np.zeros(len(spec.moorings))
            lengths = [line["length"] for line in body.mooring_lines()]      # at the start pose
            body.mooring_rest_lengths = np.array([m.unstretched if m.type == "catenary" or m.rest_length is not None
                                                  else l for m, l in zip(spec.moorings, lengths)])
        out.append(body)
    return out
