"""Scene warnings: settings that run but give doubtful results (resolution, placement, clearances, theory's range).

:func:`scene_warnings` returns one line a doubt, naming the key and the value; ``check`` and ``run`` print them
and ``summary.json`` keeps them.
"""
from __future__ import annotations

import math
from typing import Optional

import numpy as np

from taichi_mps.expectations.hydrostatics import equilibrium_draft, equilibrium_heel, hydrostatics
from taichi_mps.geometry.polygon import signed_distance
from taichi_mps.geometry.surface import GAP
from taichi_mps.scene.schema import Gauge, Scene
from taichi_mps.scene_checks.gaps import _beach_wedge, _outline_polygons, beach_gaps, body_gaps, paddle_gaps
from taichi_mps.theory.sloshing import natural_frequencies
from taichi_mps.theory.waves import (
    GODA_SUZUKI_RANGE,
    SolitaryMotion,
    group_velocity,
    irregular_arrival,
    paddle_motion,
    reflection_gauge_pairs,
    resolved_variance_fraction,
    synolakis_runup,
    wavenumber,
)


def _clearance_warnings(scene: Scene) -> list[str]:
    """A body less than one spacing clear of another body, the floor, a side wall, the wave-maker at full
    stroke or the beach (the overlaps are errors, :func:`_check_bodies`)."""
    near = [(j, f"bodies[{i}] ('{scene.bodies[i].name}')", gap,
             "; bodies do not collide with each other here, so free ones that meet pass through")
            for j, i, gap in body_gaps(scene)]
    for i, poly in _outline_polygons(scene).items():
        near += [(i, "the floor", poly[:, 1].min(), ""), (i, "the right wall", scene.tank.length - poly[:, 0].max(), "")]
        if scene.wavemaker is None:                  # with one, paddle_gaps measures from its full stroke
            near.append((i, "the left wall", poly[:, 0].min(), ""))
    near += [(i, "the wave-maker at full stroke", gap, "") for i, gap, _ in paddle_gaps(scene)]
    near += [(i, "the beach", gap, "") for i, gap in beach_gaps(scene)]
    return [f"bodies[{i}].center = {list(scene.bodies[i].center)}: {gap:.3g} m from {what}, under one spacing, so "
            f"no fluid particle fits between them{extra}" for i, what, gap, extra in near if 0.0 <= gap < scene.spacing]


#: A far-end sponge shorter than this many wavelengths warns: bench/wave_conditions.py measured a
#: reflection of 0.130 with a 0.68-wavelength sponge over a beach and 0.073 with a 1.02-wavelength one
#: (T = 1.5 s, h = 0.3 m, strength 10 1/s); interpolated, 10 % falls near 0.85 wavelengths.
SPONGE_WAVELENGTHS = 0.85


def _tank_motion_warnings(scene: Scene) -> list[str]:
    """A moving tank forced near one of the modes it excites (the odd ones): linear theory's response is
    unbounded there, the water's may break or hit the lid; and water so shallow or a sway so large that
    the linear theory `analyze` compares with does not hold."""
    m = scene.tank.motion
    if m is None or scene.water.depth is None:
        return []

    out = []
    periods = 2 * math.pi / natural_frequencies(scene.tank.length, scene.water.depth, 5, scene.physics.gravity)
    for n, T in enumerate(periods, start=1):
        if n % 2 == 1 and abs(m.period / T - 1) < 0.05:
            ordinal = {1: "first", 3: "third", 5: "fifth"}[n]
            out.append(f"tank.motion.period = {m.period} s: within 5 % of the {ordinal} natural sloshing period ({T:.4g} s); "
                       "the response there is set by damping and nonlinearity (linear theory's is unbounded) and "
                       "the water may break or reach the tank's top")
    return out


def scene_warnings(scene: Scene) -> list[str]:
    """Legal but doubtful settings: printed by ``check`` and kept in ``summary.json``."""
    out = []
    dp = scene.spacing
    out.extend(_clearance_warnings(scene))
    out.extend(_tank_motion_warnings(scene))
    if scene.discretisation.collision_distance == 0.0:
        out.append("discretisation.collision_distance = 0: the collision model is off, and nothing keeps particles "
                   "apart where the pressure cannot (scenes/dam_break.yaml diverges at t = 0.28 s without it)")
    out.extend(_collision_time_warnings(scene))
    if scene.beach is not None and scene.beach.surface == "steps" and any(g.type == "runup" for g in scene.gauges):
        out.append("beach.surface = steps with a runup gauge: the staircase of lattice sites takes much of a wave's "
                   "energy (reflection 0.20 against a plane slope's 0.65, docs/journal/wave-tank.md, \"Runup on the beach\"); "
                   "beach.surface: plane builds the slope from layers parallel to it")
    if scene.wavemaker is not None and scene.water.depth is not None and scene.wavemaker.wave == "solitary":
        out.extend(_solitary_warnings(scene))
    elif scene.incident_waves is not None and scene.water.depth is not None:

        w = scene.wavemaker
        k = wavenumber(w.period, scene.water.depth, scene.physics.gravity)
        limit = 0.142 * math.tanh(k * scene.water.depth) * 2 * math.pi / k
        if w.wave == "regular" and w.height > 0.8 * limit:
            out.append(f"wavemaker.height = {w.height}: {w.height / limit:.0%} of the breaking limit {limit:.4g} m")
        elif w.wave == "irregular" and 2 * w.height > 0.8 * limit:
            out.append(f"wavemaker.height = {w.height}: the sea's highest waves, about 2 H_m0, reach "
                       f"{2 * w.height / limit:.0%} of the breaking limit {limit:.4g} m at the peak period")
        wavelength = 2 * math.pi / k
        ursell = w.height * wavelength ** 2 / scene.water.depth ** 3
        if ursell > 26:
            out.append(f"wavemaker.height = {w.height}: Ursell number H L^2 / h^3 = {ursell:.3g} (L = {wavelength:.4g} m), "
                       "above 26, where shallow-water waves are cnoidal rather than linear: the paddle's linear "
                       "stroke and analyze's linear theory will not describe them")
        if w.height < 5 * dp:
            out.append(f"wavemaker.height = {w.height}: only {w.height / dp:.3g} spacings high (5 or more resolve it)")
        if 2 * math.pi / k < 20 * dp:
            out.append(f"wavemaker.period = {w.period}: the wavelength is only {2 * math.pi / k / dp:.3g} spacings")
        if w.wave == "irregular":
            out.extend(_irregular_warnings(scene))
        elevation = [g for g in scene.gauges if g.type == "elevation" and g.x is not None]
        if len(elevation) >= 2:

            pairs = reflection_gauge_pairs(elevation, scene.bodies)
            apart = [abs(b.x - a.x) * k / (2 * math.pi) for a, b in pairs]
            if not pairs:
                out.append("gauges: a body lies between every two elevation gauges, so analyze gives no "
                           "reflection coefficient (the two-gauge method needs open water between them)")
            elif w.wave == "irregular":
                out.extend(_irregular_pair_warning(scene, pairs, wavelength))
            elif not any(GODA_SUZUKI_RANGE[0] <= d % 0.5 <= GODA_SUZUKI_RANGE[1] for d in apart):
                out.append(f"gauges: no two elevation gauges are {GODA_SUZUKI_RANGE[0]}-{GODA_SUZUKI_RANGE[1]} "
                           f"wavelengths apart (modulo a half; the wavelength is {wavelength:.4g} m)"
                           + (" with no body between them" if scene.bodies else "")
                           + ", so analyze gives no reflection coefficient")
        for i, sp in enumerate(scene.sponges):
            if sp.side == "right" and sp.strength > 0 and sp.length < SPONGE_WAVELENGTHS * wavelength:
                out.append(f"sponges[{i}].length = {sp.length}: {sp.length / wavelength:.2g} of the wavelength "
                           f"{wavelength:.4g} m; measured, a far-end sponge of 0.68 wavelengths reflected 13 % "
                           f"of the wave and one of 1.02 wavelengths 7.3 % (docs/journal/wave-tank.md), so under "
                           f"{SPONGE_WAVELENGTHS} wavelengths it may reflect more than 10 %")
        if not any(sp.side == "right" and sp.strength > 0 for sp in scene.sponges):

            far_end = "beach" if scene.beach is not None else "wall"
            back = 2 * scene.tank.length / group_velocity(w.period, scene.water.depth, scene.physics.gravity)
            if back < scene.time.end:
                out.append(f"sponges: none on the right, so the far end ({far_end}) sends the waves back; the "
                           f"reflection reaches the paddle after about {back:.3g} s of the {scene.time.end:g} s run")
    if scene.water.depth is not None:
        courant = math.sqrt(scene.physics.gravity * scene.water.depth) * scene.time.dt / dp
        if courant > 0.5:
            out.append(f"time.dt = {scene.time.dt}: long-wave Courant number {courant:.3g} above 0.5")
        out.extend(_floating_body_warnings(scene))
    out.extend(_gauge_placement_warnings(scene))
    return out


def _collision_time_warnings(scene: Scene) -> list[str]:
    """A step longer than the collision time ``dp / collision_speed`` (docs/method/mps-step.md, step 5): the
    collision model takes its whole share each such step, so it removes less a second than at shorter
    steps, and the results move with the step (docs/validation/README.md#the-time-step)."""
    d, t = scene.discretisation, scene.time
    tau = scene.collision_time
    if d.collision_distance == 0.0 or t.dt <= tau * (1.0 + 1e-9):
        return []
    step = "the adaptive step's largest, time.dt" if t.adaptive else "the step"
    return [f"time.dt = {t.dt}: {step} is longer than the collision time dp / collision_speed = {tau:.3g} s, "
            f"where the results no longer converge in dt (a shorter dt, or a collision_speed of "
            f"{scene.spacing / t.dt:.3g} m/s or less, keeps them converging)"]


#: an irregular sea's record after the waves reach the farthest gauge, in peak periods, below which its
#: spectrum is a rough estimate (Welch segments of 8 peak periods, half overlapping: three of them)
IRREGULAR_RECORD_PERIODS = 16


def _irregular_warnings(scene: Scene) -> list[str]:
    """An irregular sea whose band's shortest components are under ten spacings long (MPS damps them),
    and a record too short after the waves reach the farthest gauge for a spectral estimate."""

    w, dp = scene.wavemaker, scene.spacing
    motion = paddle_motion(scene)
    out = []
    shortest = 2 * math.pi / float(motion.wavenumbers[-1])
    if shortest < 10 * dp:
        out.append(f"wavemaker.band = {list(w.band)}: its shortest components (f = {motion.frequencies[-1]:.3g} Hz) "
                   f"are only {shortest / dp:.3g} spacings long, and MPS damps waves that short")
    far = [g.x for g in scene.gauges if g.type == "elevation" and g.x is not None]
    if far:
        record = scene.time.end - irregular_arrival(motion, max(far))
        if record < IRREGULAR_RECORD_PERIODS * w.period:
            out.append(f"time.end = {scene.time.end}: {max(0.0, record):.3g} s of record after the waves reach "
                       f"x = {max(far):g} m, {max(0.0, record) / w.period:.2g} peak periods; the spectra want "
                       f"{IRREGULAR_RECORD_PERIODS} or more")
    return out


#: the share of an irregular sea's target variance below which check warns that no gauge pair separates
#: the incident and reflected seas well
IRREGULAR_RESOLVED_FRACTION = 0.8


def _irregular_pair_warning(scene: Scene, pairs, peak_wavelength: float) -> list[str]:
    """The best pair of elevation gauges separating under ``IRREGULAR_RESOLVED_FRACTION`` of the target's
    variance (:func:`analysis.resolved_variance_fraction`): gauges a whole number of half peak
    wavelengths apart leave the peak out."""

    motion = paddle_motion(scene)
    shares = [resolved_variance_fraction(b.x - a.x, motion) for a, b in pairs]
    share = max(shares)
    a, b = pairs[shares.index(share)]
    if share >= IRREGULAR_RESOLVED_FRACTION:
        return []
    return [f"gauges: the best pair for the reflection, {a.name} and {b.name} ({abs(b.x - a.x):g} m apart, "
            f"{abs(b.x - a.x) / peak_wavelength:.2g} peak wavelengths), separates only {share:.0%} of the sea's "
            f"variance; two gauges about a quarter of the peak wavelength ({0.25 * peak_wavelength:.3g} m) apart "
            "separate most of it"]


def _solitary_warnings(scene: Scene) -> list[str]:
    """A solitary wave under five spacings high, one that breaks on the beach (Synolakis's criterion,
    beyond which his runup law does not hold), and a run that ends before the crest reaches the beach's
    toe or the last gauge."""

    w, dp, h = scene.wavemaker, scene.spacing, scene.water.depth
    motion = SolitaryMotion(w.height, h, scene.physics.gravity)
    out = []
    if w.height < 5 * dp:
        out.append(f"wavemaker.height = {w.height}: only {w.height / dp:.3g} spacings high (5 or more resolve it)")
    if scene.beach is not None:
        law = synolakis_runup(w.height, h, scene.beach.slope)
        if law["breaks"]:
            out.append(f"wavemaker.height = {w.height}: H/h = {w.height / h:.3g}, at or above Synolakis's breaking "
                       f"criterion {law['breaking_limit_height_ratio']:.3g} for this 1:{1 / scene.beach.slope:.3g} "
                       "beach, so the wave breaks on it and his runup law does not hold")
    far = [g.x for g in scene.gauges if g.x is not None] + ([scene.beach.start] if scene.beach is not None else [])
    if far and motion.arrival(max(far)) > scene.time.end:
        out.append(f"time.end = {scene.time.end}: the crest reaches x = {max(far):g} m only at about "
                   f"{motion.arrival(max(far)):.3g} s")
    return out


def _gauge_placement_warnings(scene: Scene) -> list[str]:
    """An elevation or column-height gauge that reads no free surface at the start: one over a body
    (it reads the water under the hull) or over a beach that rises above the still water (dry); a front
    gauge whose band holds water to the far wall from the start (:func:`_front_band_bed`)."""
    out = []
    depth = scene.water.depth
    for i, g in enumerate(scene.gauges):
        if depth is None or g.type not in ("elevation", "column_height") or g.x is None:
            continue
        for b in scene.bodies:
            left, right = b.x_range
            if left <= g.x <= right:
                out.append(f"gauges[{i}].x = {g.x}: under body '{b.name}' (x {left:.4g} to {right:.4g} m at the "
                           "start), where the gauge reads the water under the hull, not a free surface")
        beach = scene.beach
        if beach is not None and (g.x - beach.start) * beach.slope >= depth:
            shore = beach.start + depth / beach.slope
            out.append(f"gauges[{i}].x = {g.x}: beyond the still shoreline at x = {shore:.4g} m (the beach is "
                       "above the still water there), so it reads NaN where the beach is dry")
    solids = [(f"inside body '{scene.bodies[k].name}'", poly, "within the hull at the start")
              for k, poly in _outline_polygons(scene).items()]
    wedge = _beach_wedge(scene)
    if wedge is not None:
        solids.append(("under the beach's surface", wedge, "inside the slope"))
    for i, g in enumerate(scene.gauges):
        if g.type == "pressure" and g.point is not None:
            out.extend(_pressure_gauge_inside_a_solid(scene, i, g, solids))
    for i, g in enumerate(scene.gauges):
        if g.type == "front":
            bed = _front_band_bed(scene, g.level or 0.0, g.direction or "right")
            if bed is not None:
                out.append(f"gauges[{i}]: the front gauge's band ({g.level or 0.0:g} to {(g.level or 0.0) + 2 * scene.spacing:.4g} m "
                           "above the floor) holds water from the start to the far wall (a wet bed, or water over the "
                           f"whole floor), so it reads the tank's end; gauges[{i}].level above {bed:.4g} m reads the "
                           "front of the water deeper than that")
    return out


def _pressure_gauge_inside_a_solid(scene: Scene, i: int, g: Gauge, solids) -> list[str]:
    """A pressure gauge whose whole disc (``point``, ``radius``: mps.pressure_sensors) lies inside one of
    ``solids`` (``(where, polygon, how)``: the bodies' initial outlines, the beach's wedge) deeper than the
    solid's wall layer holds no fluid or wall particle, so it reads NaN."""

    radius = g.radius or 2.0 * scene.spacing
    point = np.asarray([g.point], dtype=float)
    return [f"gauges[{i}].point = {list(g.point)}: {where} (its disc of radius {radius:g} m {how}), where no fluid "
            "or wall particle is, so it reads NaN" for where, poly, how in solids
            if signed_distance(point, poly)[0] <= -(radius + scene.spacing)]


def _front_band_bed(scene: Scene, level: float, direction: str) -> Optional[float]:
    """Where a front gauge's band (``level`` to ``level + 2 dp``, probes.front_position) holds water that
    runs, with no gap the probe's walk stops at, from the release side to the far wall at the start: the
    shallowest top of that water (the bed's depth), else None."""

    dp, length = scene.spacing, scene.tank.length
    top = level + 2.0 * dp
    if scene.water.depth is not None:
        spans = [(0.0, length, scene.water.depth)] if scene.water.depth > level else []
    else:
        spans = [(b.x[0], b.x[1], b.y[1]) for b in scene.water.blocks if b.y[0] < top and b.y[1] > level]
    if direction == "left":
        spans = [(length - x1, length - x0, y1) for x0, x1, y1 in spans]
    spans.sort()
    if not spans:
        return None
    reach, bed = spans[0][1], spans[0][2]
    for x0, x1, y1 in spans[1:]:
        if x0 - reach > GAP * dp:
            break
        reach, bed = max(reach, x1), min(bed, y1)
    return bed if reach >= length - 2.0 * dp else None


#: the highest solitary wave over the depth (McCowan 1894: H/h = 0.78 at breaking)
SOLITARY_LIMIT = 0.78


MIN_DRAFT_SPACINGS = 2.0


def _floating_body_warnings(scene: Scene) -> list[str]:
    """A body whose draft is under :data:`MIN_DRAFT_SPACINGS` spacings is coarsely resolved.
    A body free to heave that is placed far from its floating draft starts with a drop (or a jump),
    one heavier than the water it can displace sinks, and one free to roll, released upright, whose
    centre of buoyancy is not under G heels at once."""

    out = []
    for i, b in enumerate(scene.bodies):
        if b.motion is not None and scene.wavemaker is not None:
            out.append(f"bodies[{i}].motion: a prescribed {b.motion.dof} in waves: the load then holds the waves' "
                       "exciting force too, so analyze's added inertia and damping are not still water's (run "
                       "the forced motion without the wave-maker for those)")
        h = hydrostatics(b, scene) if "roll" in b.free and b.motion is None else {}
        immersed = bool(h) and h["area"] > 0
        if immersed and b.initial_roll_deg == 0.0:
            arm = h["x_B"] - b.gravity_centre[0]
            if abs(arm) > 0.1 * scene.spacing:

                heel = equilibrium_heel(b, scene)
                to = (f" towards its balance at {math.degrees(heel):.3g} deg (G in place)" if math.isfinite(heel)
                      else ", and finds no balance within 80 deg (G in place): it capsizes")
                out.append(f"bodies[{i}].center_of_gravity = {list(b.gravity_centre)}: upright, its centre of "
                           f"buoyancy is {abs(arm) * 1000:.3g} mm to the {'right' if arm > 0 else 'left'} of G, so "
                           f"it heels as soon as it is released (free to roll){to}")
        if immersed:
            gm = h["GM"]
            if gm < 0.0:
                out.append(f"bodies[{i}].center_of_gravity = {list(b.gravity_centre)}: GM = {gm:.4g} m, G above "
                           "the metacentre, so the body is unstable upright and, free to roll, heels over "
                           "(no natural roll period or roll theory applies)")
            elif gm == 0.0:
                out.append(f"bodies[{i}].center_of_gravity = {list(b.gravity_centre)}: GM = 0, neutral in roll "
                           "(no restoring moment, no natural roll period)")
        floats = "heave" in b.free and b.motion is None
        draft = equilibrium_draft(b, scene) if floats else hydrostatics(b, scene)["placed_draft"]
        if 0.0 < draft < min(MIN_DRAFT_SPACINGS * scene.spacing, b.extent[1]):
            out.append(f"bodies[{i}]: its {'floating' if floats else 'placed'} draft, {draft:.4g} m, is only "
                       f"{draft / scene.spacing:.2g} spacings: fewer than {MIN_DRAFT_SPACINGS:g} rows of particles "
                       f"lie along its immersed sides, too few to resolve the load on it (discretisation.spacing "
                       f"<= {draft / MIN_DRAFT_SPACINGS:.3g} gives {MIN_DRAFT_SPACINGS:g})")
        if not floats:
            continue
        Hb = b.extent[1]
        floating = equilibrium_draft(b, scene)
        placed = hydrostatics(b, scene)["placed_draft"]
        if floating >= Hb:
            out.append(f"bodies[{i}].density = {b.body_mass / b.area:.4g} kg/m^3 (mass {b.body_mass:.4g} kg/m): "
                       f"not less than the water's {scene.physics.density:g}, so the {b.shape}, free to heave, sinks")
        elif abs(placed - floating) > scene.spacing:
            y = scene.water.depth - floating + (b.center[1] - b.keel)
            out.append(f"bodies[{i}].center = {list(b.center)}: placed at a draft of {placed:.4g} m, its floating "
                       f"draft is {floating:.4g} m, so it starts by heaving; center y = {y:.4g} starts it at rest")
    return out
