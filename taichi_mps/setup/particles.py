"""Geometry builders: scene -> numpy particle arrays.

Conventions (docs/method/mps-step.md): x = 0 at the left wall's inner face, y = 0 at the tank bottom, the tank's inner
region is ``[0, length] x [0, height]`` and its walls lie outside it.  Every lattice site sits at
``(i + 1/2) dp``, so a still surface of ``depth`` has its top particle centres at ``depth - dp/2``.

Particle kinds:

* ``FLUID``;
* ``WALL``: the first boundary layer, an unknown of the pressure equation unless it is a surface particle;
* ``DUMMY``: the layers behind it (``floor(re/dp) + 1`` layers in all, so that a wall particle as well as a
  fluid particle touching the wall sees a full support).  Dummies are not unknowns; their pressure is
  extrapolated hydrostatically from the nearest wall particle (``dummy_wall``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from taichi_mps.geometry import polygon as pg
from taichi_mps.geometry.lattice import (
    BEACH,
    BODY_CLEARANCE,
    DUMMY,
    FIRST_BODY,
    FLUID,
    HEX_A,
    HEX_H,
    PISTON,
    TANK,
    WALL,
    _lattice,
    boundary_layers,
    hexagonal_neighbours,
    hexagonal_sites,
)
from taichi_mps.geometry.outline import body_outline, outline_distance, rotation
from taichi_mps.scene.schema import Scene
from taichi_mps.setup.bodies import body_particles
from taichi_mps.theory.waves import paddle_motion


@dataclass
class ParticleSet:
    position: np.ndarray          # (N, 2) float64
    velocity: np.ndarray          # (N, 2) float64
    kind: np.ndarray              # (N,) int32, FLUID / WALL / DUMMY
    boundary: np.ndarray          # (N,) int32, -1 for fluid
    dummy_wall: np.ndarray        # (N,) int32, index of the nearest wall particle for dummies, else -1
    spacing: float
    #: per body: (start, end) of its particles (contiguous, after every other particle)
    body_ranges: list = field(default_factory=list)
    body_local: Optional[np.ndarray] = None     # (M, 2) offsets from G, upright, for the M body particles
    face_a: Optional[np.ndarray] = None         # (M, 2) outward normals of the ring's face segments
    face_b: Optional[np.ndarray] = None
    face_geometry: Optional[np.ndarray] = None  # (M, 4) length and depth of face a, then of face b

    @property
    def count(self) -> dict:
        return {
            "fluid": int(np.sum(self.kind == FLUID)),
            "wall": int(np.sum(self.kind == WALL)),
            "dummy": int(np.sum(self.kind == DUMMY)),
            "total": int(self.kind.size),
        }


def lattice_geometry(scene: Scene) -> Optional[tuple[float, float]]:
    """``None`` for the square lattice; for the hexagonal one ``(a, h)`` in spacings: sites ``a dp``
    apart along a row, rows ``h dp`` apart, every other row shifted by ``a dp / 2``.

    The lattice is fitted to the scene, as the square one is: a whole number ``m`` of sites spans the
    tank length (``a = length / (m dp)``) and a whole number ``k`` of rows the water depth (for blocks,
    the highest block's top), so that still water fills its depth exactly.  Of the ``(m, k)`` within
    six of the ideal lattice's (``a = 1.0746``, ``h = 0.9306``, area ``dp^2``) and with an area ``a h``
    within 5 % of ``dp^2``, the pair that minimises ``|aspect error| + 0.1 |a h - 1|`` is taken, the
    aspect error being that of ``h / a`` against the ideal ``sqrt(3)/2``: the operators' normalisations
    are computed on this lattice (:class:`~taichi_mps.operators.LatticeConstants`), but a stretched
    lattice is anisotropic, and the normalised Laplacian of ``x^2`` is then off by about 0.4 times the
    aspect error (tested).  A particle stands for ``a h dp^2`` of water."""
    if scene.discretisation.lattice == "square":
        return None
    dp = scene.spacing
    L = scene.tank.length
    top = scene.water.depth if scene.water.depth is not None else max(b.y[1] for b in scene.water.blocks)
    m0 = max(1, round(L / (HEX_A * dp)))
    k0 = max(1, round(top / (HEX_H * dp)))
    best = None
    for m in range(max(1, m0 - 6), m0 + 7):
        for k in range(max(1, k0 - 6), k0 + 7):
            a, h = L / (m * dp), top / (k * dp)
            if abs(a * h - 1.0) > 0.05:
                continue
            score = abs(h / a / (math.sqrt(3.0) / 2.0) - 1.0) + 0.1 * abs(a * h - 1.0)
            if best is None or score < best[0]:
                best = (score, a, h)
    if best is None:        # a tank only a few sites long or a film a few rows deep
        return L / (m0 * dp), top / (k0 * dp)
    return best[1], best[2]


def fluid_lattice(scene: Scene) -> np.ndarray:
    """Fluid particle centres for ``water.depth`` or each of ``water.blocks``."""
    dp = scene.spacing
    cell = lattice_geometry(scene)
    if cell is not None:
        a, h = cell[0] * dp, cell[1] * dp
        L = scene.tank.length
        if scene.water.depth is not None:
            blocks = [((0.0, L), (0.0, scene.water.depth))]
        else:
            blocks = [(b.x, b.y) for b in scene.water.blocks]
        lo_x, hi_x = min(b[0][0] for b in blocks), max(b[0][1] for b in blocks)
        lo_y, hi_y = min(b[1][0] for b in blocks), max(b[1][1] for b in blocks)
        p = hexagonal_sites(lo_x, hi_x, lo_y, hi_y, a, h)
        inside = np.zeros(len(p), bool)
        for (x0, x1), (y0, y1) in blocks:       # each site once, however the blocks overlap
            inside |= (p[:, 0] > x0) & (p[:, 0] < x1) & (p[:, 1] > y0) & (p[:, 1] < y1)
        return p[inside]
    L = scene.tank.length
    eps = 1e-9 * dp
    if scene.water.depth is not None:
        blocks = [((0.0, L), (0.0, scene.water.depth))]
    else:
        blocks = [(b.x, b.y) for b in scene.water.blocks]
    pts = []
    for (x0, x1), (y0, y1) in blocks:
        xs = _lattice(int(math.floor(x0 / dp)), int(math.ceil(x1 / dp)), dp)
        ys = _lattice(int(math.floor(y0 / dp)), int(math.ceil(y1 / dp)), dp)
        xs = xs[(xs > x0 + eps) & (xs < x1 - eps)]
        ys = ys[(ys > y0 + eps) & (ys < y1 - eps)]
        X, Y = np.meshgrid(xs, ys, indexing="ij")
        pts.append(np.column_stack([X.ravel(), Y.ravel()]))
    p = np.concatenate(pts) if pts else np.zeros((0, 2))
    # overlapping blocks: keep each lattice site once
    keys = np.round(p / dp - 0.5).astype(np.int64)
    _, first = np.unique(keys, axis=0, return_index=True)
    return p[np.sort(first)]


def piston_reach(scene: Scene) -> int:
    """Extra bottom columns under the piston's retreat (half its stroke; none for a solitary wave's
    piston, which only advances, beyond the one every paddle has; an absorbing paddle's adds twice its
    largest excursion), in spacings."""
    if scene.wavemaker is None or scene.water.depth is None:
        return 0

    motion = paddle_motion(scene)
    retreat = motion.retreat
    if scene.wavemaker.absorption:        # absorbing returning waves and long ones: twice its excursion again
        retreat += 2.0 * max(motion.retreat, motion.advance)
    return int(math.ceil(retreat / scene.spacing)) + 1


def tank_walls(scene: Scene) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Left, right and bottom walls of the open-topped tank: positions, kinds (WALL / DUMMY) and
    boundary ids.  With a wave-maker the left wall is the piston (above the bottom), and the bottom
    runs on under its retreat."""
    dp = scene.spacing
    if lattice_geometry(scene) is not None:
        return _hexagonal_tank_walls(scene)
    nl = boundary_layers(scene.discretisation.re_ratio)
    nx = int(round(scene.tank.length / dp))
    ny = int(round(scene.tank.height / dp))
    reach = piston_reach(scene)
    i = np.arange(-nl - reach, nx + nl)
    j = np.arange(-nl, ny)
    I, J = np.meshgrid(i, j, indexing="ij")
    I, J = I.ravel(), J.ravel()
    piston = reach > 0
    if piston:     # the left wall is the piston, nl columns thick above the bottom; the bottom runs on
        keep = ((I >= -nl) & (I < 0) & (J >= 0)) | (I >= nx) | (J < 0)
    else:
        keep = (I >= -nl) & ((I < 0) | (I >= nx) | (J < 0))
    I, J = I[keep], J[keep]
    # Chebyshev layer index: 0 for the wall layer touching the inner region
    if piston:
        layer_x = np.where((I < 0) & (J >= 0), -I - 1, np.where(I >= nx, I - nx, -1))
    else:
        layer_x = np.where(I < 0, -I - 1, np.where(I >= nx, I - nx, -1))
    layer_y = np.where(J < 0, -J - 1, -1)
    layer = np.maximum(layer_x, layer_y)
    pos = np.column_stack([(I + 0.5) * dp, (J + 0.5) * dp])
    kind = np.where(layer == 0, WALL, DUMMY).astype(np.int32)
    boundary = np.where(piston & (I < 0) & (pos[:, 1] > paddle_bottom(scene)), PISTON, TANK).astype(np.int32)
    return pos, kind, boundary


def paddle_bottom(scene: Scene) -> float:
    """Height of the wave-maker's lowest moving point: 0 for a piston and a bottom-hinged flap, the hinge
    for a flap hinged higher (the wall below it stays put)."""
    w = scene.wavemaker
    return w.hinge_height if (w is not None and w.type == "flap") else 0.0


def _hexagonal_tank_walls(scene: Scene) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`tank_walls` on the hexagonal lattice of the fluid, continued into the walls: the sites
    within ``floor(re/dp) + 1`` spacings (Chebyshev) of the inner region, a side wall's face a zigzag of
    half a site.  WALL are the sites with one of their six nearest lattice positions in the inner
    region (under a piston, in its columns), DUMMY the rest."""
    dp = scene.spacing
    a, h = (c * dp for c in lattice_geometry(scene))
    L, H = scene.tank.length, scene.tank.height
    thick = boundary_layers(scene.discretisation.re_ratio) * dp
    reach = piston_reach(scene)
    piston = reach > 0
    floor_left = -thick - reach * dp if piston else -thick
    pos = hexagonal_sites(floor_left, L + thick, -thick, H, a, h)
    x, y = pos[:, 0], pos[:, 1]
    inner = (x > 0) & (x < L) & (y > 0)
    side = (x < 0) | (x > L)
    keep = ~inner & ((y < 0) | (side & (np.maximum(-x, x - L) < thick)))
    pos, x, y = pos[keep], x[keep], y[keep]
    near = hexagonal_neighbours(pos, a, h)
    nx_, ny_ = near[..., 0], near[..., 1]
    fluid_side = (nx_ > 0) & (nx_ < L) & (ny_ > 0)
    in_piston = piston & (x < 0) & (y > paddle_bottom(scene))
    if piston:      # the bottom under the piston's retreat faces the piston's columns
        fluid_side_floor = fluid_side | ((nx_ < 0) & (ny_ > 0))
        fluid_side = np.where(in_piston[:, None], fluid_side, fluid_side_floor)
    kind = np.where(fluid_side.any(axis=1), WALL, DUMMY).astype(np.int32)
    boundary = np.where(in_piston, PISTON, TANK).astype(np.int32)
    return pos, kind, boundary


def _hexagonal_beach(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """:func:`beach_particles` on the hexagonal lattice: the sites below the slope within
    ``floor(re/dp) + 1`` spacings of it; WALL where a nearest lattice position lies above it."""
    dp = scene.spacing
    a, h = (c * dp for c in lattice_geometry(scene))
    b = scene.beach
    L, H = scene.tank.length, scene.tank.height
    thick = boundary_layers(scene.discretisation.re_ratio) * dp
    pos = hexagonal_sites(0.0, L, 0.0, H, a, h)
    depth = (b.slope * (pos[:, 0] - b.start) - pos[:, 1]) / math.hypot(1.0, b.slope)
    pos = pos[(depth > 0) & (depth < thick)]
    near = hexagonal_neighbours(pos, a, h)
    above = (near[..., 1] > b.slope * (near[..., 0] - b.start)) & (near[..., 0] > 0) & (near[..., 0] < L)
    kind = np.where(above.any(axis=1), WALL, DUMMY).astype(np.int32)
    return pos, kind


def _plane_beach(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """:func:`beach_particles` as layers parallel to the slope: layer ``k`` on the line moved
    ``(k + 1/2) dp`` below it, a particle every ``dp`` along it (the slope's toe halfway between two),
    layer 0 WALL, the others DUMMY.  A particle inside the tank's bottom or right wall (below ``y = 0``,
    beyond ``x = L``) or nearer than ``0.75 dp`` to one of their particles is left out: the walls own
    the corners.

    The fluid keeps the lattice sites above the line, as on the staircase, so a fluid particle starts
    between 0.5 and 1.5 spacings from the wall layer (about one on average).  Measured in still water
    (``scenes/beach_runup.yaml`` without its wave-maker, dp = 0.012, 3 s), the mean kinetic energy per
    metre over 0.5-1.5 and 1.5-3 s: 0.78 / 0.88e-2 J/m against the staircase's 0.05 / 0.19e-2 (the
    irregular gaps start a slow slosh), the most in the first 0.5 s 0.031 J/m against 0.017; keeping
    the fluid a quarter spacing clear of the line instead, a body's rule, gave 1.7 / 1.2e-2 J/m and
    0.28 J/m at the start (half a spacing: 4.1 / 2.4e-2, 0.97)."""
    dp = scene.spacing
    b = scene.beach
    L, H = scene.tank.length, scene.tank.height
    nl = boundary_layers(scene.discretisation.re_ratio)
    c, s = 1.0 / math.hypot(1.0, b.slope), b.slope / math.hypot(1.0, b.slope)
    tangent, normal = np.array([c, s]), np.array([-s, c])
    top = min(H, b.slope * (L - b.start))
    length = math.hypot(top / b.slope, top)
    along = (np.arange(-nl - 1, int(math.ceil(length / dp)) + nl + 1) + 0.5) * dp
    pos, kind = [], []
    for k in range(nl):
        layer = np.array([b.start, 0.0]) + along[:, None] * tangent - (k + 0.5) * dp * normal
        pos.append(layer)
        kind.append(np.full(len(layer), WALL if k == 0 else DUMMY, np.int32))
    pos, kind = np.concatenate(pos), np.concatenate(kind)
    inside = (pos[:, 1] > 0.0) & (pos[:, 0] < L) & (pos[:, 1] < H)
    pos, kind = pos[inside], kind[inside]
    walls, _, _ = tank_walls(scene)
    walls = walls[(walls[:, 0] > b.start - 2 * nl * dp) & ((walls[:, 1] < 0) | (walls[:, 0] > L))]
    if len(walls) == 0:
        return pos, kind
    _, d2 = _nearest(pos, walls)
    keep = d2 >= (0.75 * dp) ** 2
    return pos[keep], kind[keep]


def beach_particles(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """A slope y = slope (x - start) from the bottom to the right wall: lattice sites below the line,
    the first layer (a fluid-side lattice neighbour) WALL, the next ones DUMMY, deeper ones dropped;
    with ``surface: plane``, :func:`_plane_beach`."""
    if scene.beach is None:
        return np.zeros((0, 2)), np.zeros(0, np.int32)
    if scene.beach.surface == "plane":
        return _plane_beach(scene)
    if lattice_geometry(scene) is not None:
        return _hexagonal_beach(scene)
    dp = scene.spacing
    nl = boundary_layers(scene.discretisation.re_ratio)
    nx = int(round(scene.tank.length / dp))
    ny = int(round(scene.tank.height / dp))
    b = scene.beach
    I, J = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    x, y = (I + 0.5) * dp, (J + 0.5) * dp
    surface = b.slope * (x - b.start)
    solid = y < surface
    # depth below the line in lattice layers (Chebyshev distance to the nearest fluid-side site)
    depth = np.full(solid.shape, nl + 1)
    fluid_side = ~solid
    for layer in range(nl):
        grown = np.zeros_like(fluid_side)
        grown[1:, :] |= fluid_side[:-1, :]
        grown[:-1, :] |= fluid_side[1:, :]
        grown[:, 1:] |= fluid_side[:, :-1]
        grown[:, :-1] |= fluid_side[:, 1:]
        grown[1:, 1:] |= fluid_side[:-1, :-1]
        grown[:-1, :-1] |= fluid_side[1:, 1:]
        grown[1:, :-1] |= fluid_side[:-1, 1:]
        grown[:-1, 1:] |= fluid_side[1:, :-1]
        newly = grown & solid & (depth > nl)
        depth[newly] = layer
        fluid_side = fluid_side | grown
    sel = solid & (depth < nl)
    pos = np.column_stack([x[sel], y[sel]])
    kind = np.where(depth[sel] == 0, WALL, DUMMY).astype(np.int32)
    return pos, kind


def nearest_wall(position: np.ndarray, kind: np.ndarray, boundary: np.ndarray) -> np.ndarray:
    """For each dummy, the index of the nearest wall particle of the same boundary (chunked numpy)."""
    out = np.full(kind.size, -1, dtype=np.int32)
    for b in np.unique(boundary[boundary >= 0]):
        walls = np.flatnonzero((kind == WALL) & (boundary == b))
        dummies = np.flatnonzero((kind == DUMMY) & (boundary == b))
        if dummies.size == 0:
            continue
        if walls.size == 0:
            raise ValueError(f"boundary {b} has dummy particles but no wall layer")
        nearest, _ = _nearest(position[dummies], position[walls])
        out[dummies] = walls[nearest]
    return out


def _nearest(points: np.ndarray, others: np.ndarray, chunk: int = 512) -> tuple[np.ndarray, np.ndarray]:
    """For each point, the index of the nearest of ``others`` and the squared distance to it (numpy,
    ``chunk`` points at a time so that memory stays at ``chunk x len(others)`` distances)."""
    index = np.empty(len(points), np.int64)
    d2 = np.empty(len(points))
    for start in range(0, len(points), chunk):
        block = ((points[start:start + chunk, None, :] - others[None, :, :]) ** 2).sum(axis=2)
        index[start:start + chunk] = np.argmin(block, axis=1)
        d2[start:start + chunk] = block[np.arange(len(block)), index[start:start + chunk]]
    return index, d2


def build_particles(scene: Scene) -> ParticleSet:
    """All particles of the scene, fluid first, then boundaries."""
    fluid = fluid_lattice(scene)
    if scene.beach is not None:
        fluid = fluid[fluid[:, 1] > scene.beach.slope * (fluid[:, 0] - scene.beach.start)]
    body_sets = []
    if scene.bodies:

        cell = lattice_geometry(scene)
        for body in scene.bodies:
            bp = body_particles(body, scene.spacing, cell)
            distance = outline_distance(fluid, body, bp.nx, bp.ny, scene.spacing)
            if cell is not None and body.shape == "box":
                fluid = fluid[distance > 0.0]      # the box's own sites are the lattice's: no gap to keep
            else:
                fluid = fluid[distance >= BODY_CLEARANCE * scene.spacing - 1e-9]
            body_sets.append(bp)
    wall_pos, wall_kind, wall_boundary = tank_walls(scene)
    beach_pos, beach_kind = beach_particles(scene)
    position = [fluid, wall_pos, beach_pos]
    kind = [np.full(len(fluid), FLUID, np.int32), wall_kind, beach_kind]
    boundary = [np.full(len(fluid), -1, np.int32), wall_boundary, np.full(len(beach_pos), BEACH, np.int32)]
    start = sum(len(p) for p in position)
    ranges = []
    for k, (body, bp) in enumerate(zip(scene.bodies, body_sets)):

        R = rotation(np.radians(body.initial_roll_deg))
        position.append(np.asarray(body.gravity_centre) + bp.local @ R.T)
        kind.append(np.where(bp.ring, WALL, DUMMY).astype(np.int32))
        boundary.append(np.full(len(bp.local), FIRST_BODY + k, np.int32))
        ranges.append((start, start + len(bp.local)))
        start += len(bp.local)
    position = np.concatenate(position).astype(np.float64)
    kind = np.concatenate(kind)
    boundary = np.concatenate(boundary)
    # the beach and the tank are one fixed boundary for the dummies' nearest wall particle
    dummy_wall = nearest_wall(position, kind, np.where(boundary == BEACH, TANK, boundary))
    cat = (lambda name: np.concatenate([getattr(bp, name) for bp in body_sets])) if body_sets else (lambda name: None)
    return ParticleSet(
        position=position,
        velocity=np.zeros_like(position),
        kind=kind,
        boundary=boundary,
        dummy_wall=dummy_wall,
        spacing=scene.spacing,
        body_ranges=ranges,
        body_local=cat("local"),
        face_a=cat("face_a"),
        face_b=cat("face_b"),
        face_geometry=cat("face_geometry"),
    )


def particle_fill_level(scene: Scene, particles: ParticleSet) -> Optional[dict]:
    """The still level the fluid particles actually fill, against the scene's ``water.depth``.

    Removing the fluid lattice's sites inside and next to a body (``BODY_CLEARANCE``) and under a beach
    takes whole sites, so the water's volume is not exactly the nominal one: by up to half a row over a
    body's flat face.  In a small tank that moves the level, and with it a floating body's buoyancy, by
    per cent (measured in the docs/journal/floating-bodies.md).  Returns ``{"level", "offset", "volume",
    "nominal_volume"}`` (m and m^2 per metre), the level from ``(V_particles - V_nominal) / free-surface
    length``; None for water given as blocks."""

    depth = scene.water.depth
    if depth is None:
        return None
    L = scene.tank.length
    cell = lattice_geometry(scene)
    per_particle = scene.spacing ** 2 * (cell[0] * cell[1] if cell is not None else 1.0)
    volume = float(np.count_nonzero(particles.kind == FLUID)) * per_particle
    water = np.array([[0.0, 0.0], [L, 0.0], [L, depth], [0.0, depth]])
    surface = L
    if scene.beach is not None:
        b = scene.beach
        water, _ = pg.clip(water, (b.slope, -1.0), b.slope * b.start)        # above the slope
        surface = min(L, b.start + depth / b.slope)
    nominal = pg.area_centroid(water)[0]
    for body in scene.bodies:
        outline = pg.counter_clockwise(np.array(body_outline(body, points=720)))
        part, _ = pg.below(outline, depth)
        if len(part):
            nominal -= pg.area_centroid(part)[0]
        ends = pg.chord(outline, depth)
        if ends is not None:
            surface -= ends[1] - ends[0]
    offset = (volume - nominal) / surface if surface > 0 else 0.0
    return {"level": float(depth + offset), "offset": float(offset), "volume": volume, "nominal_volume": float(nominal)}
