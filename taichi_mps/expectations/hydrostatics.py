"""Hydrostatics of a scene's bodies: displacement, floating draft, metacentric height, restoring moment, heel.

A body spec and its scene in, numbers out (:mod:`taichi_mps.geometry.outline` gives the wetted hull).
"""
from __future__ import annotations

import math
from typing import Optional

import numpy as np

from taichi_mps.geometry import polygon as pg
from taichi_mps.geometry.outline import polygon_section
from taichi_mps.scene.schema import Body, Scene

DOFS = ("surge", "heave", "roll")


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


def wetted_hull(body: Body, scene: Scene) -> Optional[np.ndarray]:
    """The upright body's wetted contour at its draft (``hydrostatics``), as potential flow wants it
    (``potential_flow.FloatingSection``): vertices from the +x waterline end down round the keel to the
    -x one, x from ``center``, z from the still water; None where it does not pierce the surface."""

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
    """Restoring moment rho g A sin(theta) (GM + BM tan^2(theta) / 2) about G (docs/validation/references.md#hydrostatics)."""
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
