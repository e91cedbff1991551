"""Scene errors: the cross-field checks that a single field's type cannot express, and ``load_scene``.

Every problem is collected and reported at once as a :class:`~taichi_mps.errors.ConfigError` whose lines name
the dotted key, the offending value and what would be valid; the command line turns it into exit code 2
before any kernel is compiled.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Optional

import numpy as np

from taichi_mps.errors import ConfigError
from taichi_mps.geometry.outline import body_outline
from taichi_mps.geometry.polygon import counter_clockwise, edge_normals, is_convex, signed_area
from taichi_mps.scene.parse import parse, read_scene_data
from taichi_mps.scene.schema import GAUGE_KEYS, IRREGULAR_KEYS, Body, Scene, Wavemaker
from taichi_mps.scene_checks.gaps import beach_gaps, body_gaps, paddle_gaps
from taichi_mps.scene_checks.warnings import SOLITARY_LIMIT
from taichi_mps.theory.catenary import MOORING_STEP_LIMIT, line_stiffness, mooring_step_number
from taichi_mps.theory.waves import wavenumber


# ----------------------------------------------------------------------------------------------------
def _a(word: str) -> str:
    """``word`` with its indefinite article ("an elevation", "a pressure")."""
    return ("an " if word[:1] in "aeiou" else "a ") + word


def _check_tank_motion(scene: Scene) -> list[tuple[str, Any, str]]:
    """A moving tank carries only water (and a beach): the bodies' equations, the wave-maker's paddle
    and the sponges' damping are written in a frame at rest."""
    motion = scene.tank.motion
    if motion is None:
        return []
    problems = []
    given = (("bodies", f"{len(scene.bodies)} bodies" if scene.bodies else None),
             ("wavemaker", scene.wavemaker.type if scene.wavemaker is not None else None),
             ("sponges", f"{len(scene.sponges)} sponges" if scene.sponges else None))
    for key, value in given:
        if value is not None:
            problems.append((key, value, f"a moving tank (tank.motion: {motion.type}) takes no {key}: they "
                             "are written for a tank at rest"))
    if motion.type == "roll":
        if motion.amplitude >= 30.0:
            problems.append(("tank.motion.amplitude", motion.amplitude, "a roll amplitude must be below 30 deg"))
    elif motion.axis is not None:
        problems.append(("tank.motion.axis", list(motion.axis), "only a rolling tank has an axis"))
    if motion.period < 20 * scene.time.dt:
        problems.append(("tank.motion.period", motion.period, f"must span at least 20 steps (time.dt = "
                         f"{scene.time.dt} s) for the motion to be resolved"))
    if motion.cycles is not None and motion.cycles < 2 * motion.ramp_periods:
        problems.append(("tank.motion.cycles", motion.cycles, f"must be at least twice tank.motion.ramp_periods "
                         f"({motion.ramp_periods}): the motion is ramped up and down over that many periods"))
    if motion.type == "sway" and motion.amplitude >= 0.5 * scene.tank.length:
        problems.append(("tank.motion.amplitude", motion.amplitude,
                         f"a sway amplitude must be below half the tank's length ({scene.tank.length} m)"))
    return problems


def _check_consistency(scene: Scene) -> list[tuple[str, Any, str]]:
    """Cross-field checks that a single field's type cannot express."""
    problems = []
    L, H = scene.tank.length, scene.tank.height
    dp = scene.spacing
    if scene.time.end < scene.time.dt and not scene.time.adaptive:
        problems.append(("time.end", scene.time.end, f"must be at least one step (time.dt = {scene.time.dt})"))
    if scene.time.dt_min is not None and scene.time.dt_min >= scene.time.dt:
        problems.append(("time.dt_min", scene.time.dt_min, f"must be below time.dt = {scene.time.dt}"))
    problems += _check_tank_motion(scene)
    d = scene.discretisation
    if d.surface_beta_low >= d.surface_beta:
        problems.append(("discretisation.surface_beta_low", d.surface_beta_low,
                         f"must be below discretisation.surface_beta = {d.surface_beta} (eq. 17's n < beta_low n0 "
                         "marks a particle surface outright, n > beta n0 interior, and the |F| test decides between)"))
    if 4 * dp > min(L, H):
        problems.append(("discretisation.spacing", dp, f"must be at most a quarter of the tank's smaller side ({min(L, H)})"))
        return problems          # the checks below scale with dp and mean nothing (or overflow) beyond this
    if dp < 1e-4 * min(L, H):
        problems.append(("discretisation.spacing", dp, f"must be at least 1e-4 of the tank's smaller side ({min(L, H)}): "
                         "finer would be over 10^8 particles"))
        return problems
    if (L / dp) * (H / dp) > MAX_LATTICE_SITES:
        key, value = ("tank.length", L) if L >= H else ("tank.height", H)
        problems.append((key, value, f"a tank of {L:.4g} m x {H:.4g} m at spacing {dp:g} m holds "
                         f"{(L / dp) * (H / dp):.3g} lattice sites, over {MAX_LATTICE_SITES:.0e}: a coarser spacing or a "
                         "smaller tank"))
        return problems
    if scene.water.depth is not None:
        if scene.water.depth > H:
            problems.append(("water.depth", scene.water.depth, f"must not exceed tank.height = {H}"))
        elif scene.water.depth < 2 * dp:
            problems.append(("water.depth", scene.water.depth, f"must be at least two spacings (2 x {dp})"))
    for i, b in enumerate(scene.water.blocks or []):
        for axis, (lo, hi), top in (("x", b.x, L), ("y", b.y, H)):
            key = f"water.blocks[{i}].{axis}"
            if not (0.0 <= lo < hi <= top + 1e-12):
                problems.append((key, [lo, hi], f"must satisfy 0 <= lo < hi <= {top} (inside the tank)"))
            elif hi - lo < dp:
                problems.append((key, [lo, hi], f"narrower than one spacing ({dp})"))
    if scene.wavemaker is not None:

        w = scene.wavemaker
        if scene.water.depth is None:
            problems.append(("wavemaker", w.type, "a wave-maker needs water.depth (a still water level)"))
        elif w.type == "flap" and w.hinge_height > scene.water.depth - 2 * dp:
            problems.append(("wavemaker.hinge_height", w.hinge_height,
                             f"the flap's hinge must lie at least two spacings below the still water level "
                             f"(water.depth = {scene.water.depth}, spacing = {dp})"))
        elif w.type == "piston" and w.hinge_height != 0.0:
            problems.append(("wavemaker.hinge_height", w.hinge_height, "only a flap has a hinge (wavemaker.type: flap)"))
        elif w.height == 0 and not (w.absorption and w.wave == "regular" and w.period is not None):
            problems.append(("wavemaker.height", w.height, "a paddle of height 0 makes no wave: it only absorbs, "
                             "so it needs absorption: true, wave: regular and the period of the waves to absorb"))
        elif w.height == 0:
            pass                                   # an absorber only: none of the checks of a wave's height
        elif w.wave == "solitary":
            if w.type != "piston":
                problems.append(("wavemaker.type", w.type, "a solitary wave is made by a piston (Goring's motion)"))
            if w.period is not None:
                problems.append(("wavemaker.period", w.period, "a solitary wave has no period (wave: solitary)"))
            if w.height >= SOLITARY_LIMIT * scene.water.depth:
                problems.append(("wavemaker.height", w.height, f"at or above the solitary wave's limit "
                                 f"{SOLITARY_LIMIT} h = {SOLITARY_LIMIT * scene.water.depth:.4g} m "
                                 f"(water.depth = {scene.water.depth})"))
            if w.height < 2 * dp:
                problems.append(("wavemaker.height", w.height, f"less than two spacings ({2 * dp} m): "
                                 "the wave would not be resolved"))
        elif w.period is None:
            problems.append(("wavemaker.period", None, "required key is missing (regular waves need a period, "
                             "irregular ones a peak period; wave: solitary makes one solitary wave)"))
        else:
            k = wavenumber(w.period, scene.water.depth, scene.physics.gravity)
            limit = 0.142 * math.tanh(k * scene.water.depth) * 2 * math.pi / k     # Miche's breaking limit
            if w.height >= limit:
                what = "period" if w.wave == "regular" else "peak period"
                problems.append(("wavemaker.height", w.height, f"at or above the breaking limit {limit:.4g} m "
                                 f"(H/L = 0.142 tanh kh) for {what} {w.period} s at depth {scene.water.depth} m"))
            if w.height < 2 * dp:
                problems.append(("wavemaker.height", w.height, f"less than two spacings ({2 * dp} m): "
                                 "the wave would not be resolved"))
    if scene.wavemaker is not None:
        w = scene.wavemaker
        if w.wave != "irregular":
            for key in IRREGULAR_KEYS:      # a resolved scene (summary.json) holds the defaults too
                if key in w.model_fields_set and getattr(w, key) != Wavemaker.model_fields[key].default:
                    problems.append((f"wavemaker.{key}", getattr(w, key), f"only irregular waves take it "
                                     f"(wavemaker.wave: irregular; this is {w.wave})"))
        elif not 0.0 < w.band[0] < 1.0 < w.band[1]:
            problems.append(("wavemaker.band", list(w.band), "must satisfy 0 < lowest < 1 < highest (multiples "
                             "of the peak frequency)"))
    if scene.beach is not None:
        if not 0.0 < scene.beach.start < L:
            problems.append(("beach.start", scene.beach.start, f"must lie inside the tank, 0 < start < {L}"))
        elif scene.beach.slope * (L - scene.beach.start) < dp:
            problems.append(("beach.slope", scene.beach.slope, f"the beach rises {scene.beach.slope * (L - scene.beach.start):.3g} m "
                             f"by the far wall, under one spacing ({dp:g} m): the lattice cannot hold it (a steeper "
                             "slope, an earlier start, or no beach)"))
    total = 0.0
    for i, sp in enumerate(scene.sponges):
        total += sp.length
        if sp.length > L:
            problems.append((f"sponges[{i}].length", sp.length, f"longer than the tank ({L})"))
        if sp.strength * scene.time.dt >= 1.0:
            problems.append((f"sponges[{i}].strength", sp.strength,
                             f"strength x dt must be below 1 (dt = {scene.time.dt}); use strength < {1 / scene.time.dt:.4g}"))
    if total > L:
        problems.append(("sponges", total, f"sponge layers overlap: total length above the tank's {L}"))
    problems += _check_bodies(scene)
    names = set()
    for i, g in enumerate(scene.gauges):
        if g.name in names or g.name in ("t",):
            problems.append((f"gauges[{i}].name", g.name, "gauge names must be unique and not 't'"))
        names.add(g.name)
        if g.type in ("elevation", "column_height"):
            if g.x is None:
                problems.append((f"gauges[{i}].x", None, f"required for a {g.type} gauge"))
            elif not 0.0 <= g.x <= L:
                problems.append((f"gauges[{i}].x", g.x, f"must lie inside the tank, 0 <= x <= {L}"))
        if g.type == "runup":
            if scene.beach is None or scene.water.depth is None:
                problems.append((f"gauges[{i}].type", g.type, "a runup gauge reads the water's edge on a beach: it "
                                 "needs a beach and water.depth (the still level it is measured from)"))
            elif scene.beach.start + scene.water.depth / scene.beach.slope >= L:
                problems.append((f"gauges[{i}].type", g.type, "the beach meets the right wall under the still "
                                 f"water (at y = {scene.beach.slope * (L - scene.beach.start):.4g} m): no shoreline"))
            if g.x is not None or g.point is not None:
                problems.append((f"gauges[{i}].{'x' if g.x is not None else 'point'}",
                                 g.x if g.x is not None else list(g.point),
                                 "a runup gauge has no place: it follows the water's edge on the beach"))
        for key in ("x", "point", "radius"):
            value = getattr(g, key)
            if value is not None and key not in GAUGE_KEYS[g.type] and g.type != "runup":
                problems.append((f"gauges[{i}].{key}", list(value) if key == "point" else value,
                                 f"not a key of {_a(g.type)} gauge (it takes {', '.join(GAUGE_KEYS[g.type])})"))
        if g.direction is not None and g.type != "front":
            problems.append((f"gauges[{i}].direction", g.direction, f"only a front gauge has a direction, not {_a(g.type)} gauge"))
        if g.level is not None and g.type not in ("front", "runup"):
            problems.append((f"gauges[{i}].level", g.level, f"only a front or runup gauge has a level, not {_a(g.type)} gauge"))
        elif g.level is not None and g.level >= scene.tank.height:
            problems.append((f"gauges[{i}].level", g.level, f"must be below tank.height = {scene.tank.height}"))
        if g.type == "pressure":
            if g.point is None:
                problems.append((f"gauges[{i}].point", None, "required for a pressure gauge"))
            elif not (0.0 <= g.point[0] <= L and 0.0 <= g.point[1] <= H):
                problems.append((f"gauges[{i}].point", list(g.point), f"must lie inside the tank [0, {L}] x [0, {H}]"))
    c_visc = scene.physics.viscosity * scene.time.dt / dp**2
    if c_visc > 0.1:
        problems.append(("time.dt", scene.time.dt,
                         f"viscous number nu dt / dp^2 = {c_visc:.3g} exceeds 0.1; use dt <= {0.1 * dp**2 / scene.physics.viscosity:.3g}"))
    if scene.water.depth is not None:
        courant = math.sqrt(scene.physics.gravity * scene.water.depth) * scene.time.dt / dp
        if courant > 1.0:
            problems.append(("time.dt", scene.time.dt,
                             f"Courant number sqrt(g h) dt / dp = {courant:.3g} exceeds 1; use dt <= {dp / math.sqrt(scene.physics.gravity * scene.water.depth):.3g}"))
    return problems


def _polygon_problems(b: Body, dp: float) -> list[tuple[str, Any, str]]:
    """What is wrong with a polygon body's outline (key under the body, value, reason)."""

    if b.vertices is None or len(b.vertices) < 3:
        return [("vertices", b.vertices, "a polygon needs at least three vertices [[x, y], ...] relative to center")]
    out = []
    if b.size is not None:
        out.append(("size", list(b.size), "a polygon has vertices, not a size (or shape: box)"))
    if b.radius is not None:
        out.append(("radius", b.radius, "a polygon has vertices, not a radius (or shape: circle)"))
    poly = np.asarray(b.vertices, dtype=float)
    if abs(signed_area(poly)) < 1e-12:
        return out + [("vertices", b.vertices, "the polygon has no area")]
    poly = counter_clockwise(poly)
    if not is_convex(poly):
        return out + [("vertices", b.vertices, "the polygon must be convex, its vertices in order round it "
                                                "(a concave section is not supported)")]
    _, length, _ = edge_normals(poly)
    if length.min() < 2 * dp:
        k = int(np.argmin(length))
        out.append(("vertices", b.vertices, f"the edge from {poly[k].tolist()} is {length[k]:.4g} m long, "
                                            f"under two spacings ({2 * dp:g} m)"))
    span = poly.max(axis=0) - poly.min(axis=0)
    if span.min() < 3 * dp:
        out.append(("vertices", b.vertices, f"the polygon is {span[0]:.4g} x {span[1]:.4g} m, under three "
                                            f"spacings ({3 * dp:g} m) across"))
    return out


def _check_bodies(scene: Scene) -> list[tuple[str, Any, str]]:
    problems = []
    L, H = scene.tank.length, scene.tank.height
    dp = scene.spacing
    names = set()
    outlines = {}                                   # the bodies whose outline is well defined
    for i, b in enumerate(scene.bodies):
        key = f"bodies[{i}]"
        if b.name in names:
            problems.append((f"{key}.name", b.name, "body names must be unique"))
        names.add(b.name)
        if (b.mass is None) == (b.density is None):
            problems.append((f"{key}.mass", b.mass, "give exactly one of mass or density"))
        if b.shape == "box":
            if b.size is None:
                hint = (" (a radius is given: shape: circle?)" if b.radius is not None
                        else " (vertices are given: shape: polygon?)" if b.vertices is not None else "")
                problems.append((f"{key}.size", None, "a box (the default shape) needs its size [width, height]" + hint))
                continue
            if b.radius is not None:
                problems.append((f"{key}.radius", b.radius, "a box has a size, not a radius (or shape: circle)"))
            thin = [(axis, size) for axis, size in zip(("width", "height"), b.size) if size < 3 * dp]
            problems.extend((f"{key}.size", list(b.size), f"{axis} {size} is under three spacings ({3 * dp} m)")
                            for axis, size in thin)
            if thin:
                continue                 # no outline to measure gaps from (a zero width divides by zero)
        elif b.shape == "circle":
            if b.radius is None:
                problems.append((f"{key}.radius", None, "a circle needs its radius"))
                continue
            if b.size is not None:
                problems.append((f"{key}.size", list(b.size), "a circle has a radius, not a size (or shape: box)"))
            if b.radius < 3 * dp:
                problems.append((f"{key}.radius", b.radius, f"under three spacings ({3 * dp} m)"))
        else:
            bad = _polygon_problems(b, dp)
            if bad:
                problems.extend((f"{key}.{k}", v, why) for k, v, why in bad)
                continue
        if b.shape != "polygon" and b.vertices is not None:
            problems.append((f"{key}.vertices", b.vertices, f"a {b.shape} has no vertices (or shape: polygon)"))
        width, height = b.extent
        if width > L or height > H:
            extent_key = {"box": "size", "circle": "radius", "polygon": "vertices"}[b.shape]
            problems.append((f"{key}.{extent_key}", getattr(b, extent_key), f"the {b.shape} is {width:.4g} m x "
                             f"{height:.4g} m, larger than the tank ({L} m x {H} m)"))
            continue
        corners = body_outline(b)
        outlines[i] = corners
        if not all(-1e-12 <= x <= L + 1e-12 and -1e-12 <= y <= H + 1e-12 for x, y in corners):
            problems.append((f"{key}.center", list(b.center), f"the {b.shape} (initial pose) leaves the tank [0, {L}] x [0, {H}]"))
        if len(set(b.free)) != len(b.free):
            problems.append((f"{key}.free", list(b.free), "each degree of freedom at most once"))
        if b.motion is not None and b.motion.dof in b.free:
            problems.append((f"{key}.motion.dof", b.motion.dof, "a prescribed degree of freedom cannot also be free"))
        problems.extend(_mooring_problems(b, key, scene))
        if b.added_mass is not None and any(v < 0 for v in b.added_mass):
            problems.append((f"{key}.added_mass", list(b.added_mass), "estimates must be >= 0"))
        if b.center_of_gravity is not None:
            gx, gy = b.center_of_gravity
            if abs(gx - b.center[0]) > b.extent[0] or abs(gy - b.center[1]) > b.extent[1]:
                problems.append((f"{key}.center_of_gravity", list(b.center_of_gravity),
                                 "more than a body size away from the geometric centre"))
        for j, sp in enumerate(scene.sponges):
            lo, hi = (0.0, sp.length) if sp.side == "left" else (L - sp.length, L)
            xs = [x for x, _ in corners]
            if max(xs) > lo and min(xs) < hi and sp.strength > 0:
                problems.append((f"{key}.center", list(b.center), f"the {b.shape} overlaps sponges[{j}] ({lo:g} to {hi:g} m)"))
    for j, i, gap in body_gaps(scene, outlines):
        if gap < 0.0:
            b = scene.bodies[j]
            problems.append((f"bodies[{j}].center", list(b.center),
                             f"the {b.shape} (initial pose) overlaps bodies[{i}] ('{scene.bodies[i].name}')"))
    for i, gap, reach in paddle_gaps(scene, outlines):
        if gap < 0.0:
            b = scene.bodies[i]
            problems.append((f"bodies[{i}].center", list(b.center),
                             f"the {b.shape} (initial pose) is within the wave-maker's reach: the {scene.wavemaker.type} "
                             f"moves {1000 * reach:.3g} mm out from x = 0 at full stroke"))
    for i, gap in beach_gaps(scene, outlines):
        if gap < 0.0:
            b = scene.bodies[i]
            problems.append((f"bodies[{i}].center", list(b.center),
                             f"the {b.shape} (initial pose) reaches into the beach (beach.start = {scene.beach.start:g} m, "
                             f"slope {scene.beach.slope:g})"))
    return problems


#: the most lattice sites (tank area / dp^2) a scene may hold: 10^8 particles do not fit in this
#: machine's memory (about 1 kB each, docs/performance.md), and beyond it the checks' arithmetic overflows
MAX_LATTICE_SITES = 1e8


SPRING_ONLY = ("stiffness", "rest_length", "compression", "damping")


CATENARY_ONLY = ("length", "weight", "axial_stiffness", "on_seabed")


def _mooring_problems(b: Body, key: str, scene: Scene) -> list:
    """A mooring on a body with no free degree of freedom, a line of no length, a key of the other type of
    line or a missing one, a catenary with no equilibrium at the start, or a line too stiff or too damped
    for the explicit update at this time step (``dt sqrt(k / m)`` at most ``MOORING_STEP_LIMIT``, k a
    spring's stiffness or a catenary's at the start pose, the larger of ``dH/dx`` and ``dV/dz``; ``dt c /
    m`` at most 1: the line's force is taken at the start of the step).  A catenary that would be too
    stiff once pulled taut (``EA / L``) is left to the run, which stops if it gets there
    (:meth:`taichi_mps.bodies.RigidBody.mooring_lines`)."""
    out = []
    if b.moorings and not b.free:
        out.append((f"{key}.moorings", len(b.moorings), "a mooring acts only on free degrees of freedom, and "
                    f"{key}.free is empty"))
    L, H = scene.tank.length, scene.tank.height
    mass = b.body_mass if (b.mass is not None) != (b.density is not None) else None
    for j, m in enumerate(b.moorings):
        k = f"{key}.moorings[{j}]"
        if m.start_length() < 1e-9:
            out.append((f"{k}.fairlead", list(m.fairlead), "the fairlead is on the anchor: a line needs a length"))
        if not (0.0 <= m.anchor[0] <= L and 0.0 <= m.anchor[1] <= H):
            out.append((f"{k}.anchor", list(m.anchor), f"outside the tank [0, {L}] x [0, {H}]"))
        given = m.model_fields_set
        if m.type == "spring":
            wrong = [f for f in CATENARY_ONLY if f in given and getattr(m, f) is not None]
            out += [(f"{k}.{f}", getattr(m, f), "a key of catenary lines; this one is a spring (type: catenary?)")
                    for f in wrong]
            if m.stiffness is None:
                out.append((f"{k}.stiffness", None, "a spring line needs its stiffness (N/m per metre of span)"))
        else:
            out += [(f"{k}.{f}", getattr(m, f), "a key of spring lines; a catenary takes length, weight and "
                     "axial_stiffness") for f in SPRING_ONLY if f in given and getattr(m, f) not in (None, False, 0.0)]
            missing = [f for f in ("length", "weight", "axial_stiffness") if getattr(m, f) is None]
            out += [(f"{k}.{f}", None, "a catenary line needs its length (m), weight (N/m per metre of span) "
                     "and axial_stiffness (EA, N per metre of span)") for f in missing]
            start_stiffness = None
            if not missing and m.start_length() >= 1e-9:

                dx, dz = m.fairlead[0] - m.anchor[0], m.fairlead[1] - m.anchor[1]
                try:
                    start_stiffness = max(line_stiffness(dx, dz, m.length, m.weight, m.axial_stiffness, m.seabed))
                except ArithmeticError as e:
                    if m.seabed and dz < 0:
                        out.append((f"{k}.fairlead", list(m.fairlead), f"{e} (on_seabed: the seabed runs through "
                                    "the anchor)"))
                    else:
                        out.append((f"{k}.length", m.length, f"no equilibrium of the line at the start pose: {e}"))
        stiff = m.stiffness if m.type == "spring" else start_stiffness
        if mass is None or mass <= 0 or stiff is None:
            continue
        dt = scene.time.dt
        name = "stiffness" if m.type == "spring" else "axial_stiffness"
        if mooring_step_number(dt, stiff, mass) > MOORING_STEP_LIMIT:
            out.append((f"{k}.{name}", getattr(m, name), f"too stiff for time.dt = {dt:g} s on a body of {mass:.4g} "
                        f"kg/m: dt sqrt(k / m) = {mooring_step_number(dt, stiff, mass):.3g} with k = {stiff:.4g} N/m"
                        f"{' (the line at the start pose)' if m.type == 'catenary' else ''}, at most "
                        f"{MOORING_STEP_LIMIT} (the line's force is explicit)"))
        if dt * m.damping / mass > 1.0:
            out.append((f"{k}.damping", m.damping, f"too damped for time.dt = {dt:g} s on a body of {mass:.4g} kg/m: "
                        f"dt c / m = {dt * m.damping / mass:.3g}, at most 1"))
    return out


def validate(data: Any) -> Scene:
    """Validate a scene mapping: the schema (:func:`~taichi_mps.scene.parse.parse`), then the cross-field
    checks; raise :class:`ConfigError` listing every problem."""
    scene = parse(data)
    problems = _check_consistency(scene)
    if problems:
        raise ConfigError(problems)
    return scene


def load_scene(source: str | Path | dict, overrides: Optional[dict[str, Any]] = None) -> Scene:
    """Load a scene from a YAML path (or an already-parsed mapping), apply dotted overrides and check it."""
    return validate(read_scene_data(source, overrides))
