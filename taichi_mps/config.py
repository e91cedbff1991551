"""Scene schema: typed, validated sections, YAML loading and dotted ``--set`` overrides.

A scene is one YAML file (DESIGN.md section 5).  Every problem is collected and reported at once as a
:class:`ConfigError` whose lines name the dotted key, the offending value and what would be valid; the
command line turns it into exit code 2 before any kernel is compiled.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Literal, Optional

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator


class ConfigError(ValueError):
    """Invalid scene.  ``problems`` is a list of ``(dotted_key, value, message)``."""

    def __init__(self, problems: list[tuple[str, Any, str]]):
        self.problems = problems
        lines = [f"  {key} = {value!r}: {msg}" for key, value, msg in problems]
        super().__init__("invalid scene:\n" + "\n".join(lines))


class _Section(BaseModel):
    #: inf and NaN are refused everywhere ("Input should be a finite number", naming the key)
    model_config = ConfigDict(extra="forbid", validate_assignment=True, allow_inf_nan=False)


class Physics(_Section):
    gravity: float = Field(9.81, gt=0)
    density: float = Field(1000.0, gt=0)
    viscosity: float = Field(1.0e-6, ge=0, description="kinematic viscosity, m^2/s")


class Discretisation(_Section):
    spacing: float = Field(gt=0, description="initial particle spacing dp, m")
    re_ratio: float = Field(2.3, gt=1.0, le=4.5, description="cutoff radius re = re_ratio * spacing")
    gamma: float = Field(0.01, ge=0, le=1, description="mixed-source blending parameter of eq. 12")
    lattice: Literal["square", "hexagonal"] = Field(
        "square", description="initial particle lattice of the fluid, tank walls and beach: square (the "
        "paper's), or hexagonal, the packing a stirred fluid recrystallises into (docs/floating-bodies.md)")
    laplacian: Literal["normalised", "paper"] = Field(
        "normalised", description="PPE Laplacian: exact eq.-9 weight normalised on the lattice, or eq. 10 as printed")
    pressure_gradient: Literal["min_reference", "conservative"] = Field(
        "min_reference", description="gradient stencil: (P_j - P_hat_i) or the momentum-conservative (P_i + P_j) of eq. 5")
    gradient_weight: Literal["inverse_distance", "inverse_square"] = Field(
        "inverse_distance", description="pair weight of the gradient: W/r (stable shear), or eq. 5's W/r^2")
    gradient_correction: bool = Field(
        True, description="correct the gradient with each particle's moment matrix (exact for linear fields)")
    gradient_dry_boundary: bool = Field(
        True, description="dry wall, dummy and body particles (zero pressure: above the free surface) in the "
        "(P_j - P_hat_i) gradient's sums and moment matrix; false leaves them out (docs/stability.md, round 5)")
    collision_distance: float = Field(
        0.98, ge=0, lt=1, description="collision model on pairs closer than this many spacings; 0 turns it off")
    collision_restitution: float = Field(0.2, ge=0, le=1, description="restitution of the collision model")
    collision_load: bool = Field(
        False, description="add the pair collisions' reaction on body particles to the body's load (momentum "
        "balanced); off: the load is the face pressures and the viscous reaction alone")
    wall_collision_distance: float = Field(
        0.9, ge=0, lt=1, description="after the pair collisions, no fluid particle closer than this many spacings "
        "to a tank-wall, dummy, wave-maker or beach particle still approaches it (the wall has the last word; "
        "body particles are left out); 0 turns it off")
    fluid_rows_see_boundary_velocity: Literal["none", "bodies", "all"] = Field(
        "bodies", description="whose velocities the fluid rows' div(u*) sums besides the fluid's: no boundary's "
        "(the wall rows alone carry them), the bodies' particles (their Neumann condition counted in both rows of "
        "a fluid-body pair), or every wall's too")
    gradient_density: Literal["local", "n0"] = Field(
        "local", description="number density dividing the gradient: the particle's own n_i, or eq. 5's n0")
    free_surface: Literal["particles", "half_row"] = Field(
        "half_row", description="where P = 0 holds: half a row beyond the surface particles, which solve the "
        "PPE with that condition extrapolated into their empty support (the default since 2026-12-23: still "
        "water stays within 1 % of sqrt(gh); docs/stability.md, round 10), or at the surface particles "
        "themselves, as Dirichlet rows (particles: the paper's, and every figure measured before then)")
    surface_beta: float = Field(0.97, gt=0, lt=1, description="n > beta n0: interior (eq. 17)")
    surface_beta_low: float = Field(0.8, gt=0, lt=1, description="n < this * n0: surface")
    surface_alpha: float = Field(0.9, gt=0, description="|F| > alpha |F|0: surface (eq. 19)")


class Solver(_Section):
    preconditioner: Literal["jacobi", "multigrid"] = Field(
        "jacobi", description="Jacobi (the reference) or the cell-aggregation multigrid V-cycle (multigrid.py)")
    tolerance: float = Field(1.0e-8, gt=0, lt=1, description="CG residual relative to ||b||")
    max_iterations: int = Field(5000, gt=0)
    warm_start: Literal["projection", "previous"] = Field(
        "projection", description="CG's first guess: the combination of the last two pressures closest to "
        "the solution in the A-norm, or the last pressure")


class Time(_Section):
    """``dt`` is the step; with ``adaptive`` it is the largest step and each step is
    ``min(dt, courant * dp / max speed)``, cut to land on every output time (off by default: the paper
    fixes dt).  ``dt_min`` is the step below which an adaptive run stops as diverging."""
    dt: float = Field(gt=0)
    end: float = Field(gt=0)
    adaptive: bool = Field(False, description="Courant-limited step, time.dt the largest")
    courant: float = Field(0.2, gt=0, le=0.5, description="target Courant number of the adaptive step")
    dt_min: Optional[float] = Field(None, gt=0, description="adaptive: stop below this step (default dt / 1000)")

    @property
    def smallest_step(self) -> float:
        """``dt_min``, or ``dt / 1000`` where it is not given."""
        return self.dt_min if self.dt_min is not None else 1e-3 * self.dt


class TankMotion(_Section):
    """The whole tank moved, for sloshing (``taichi_mps/sloshing.py``): a harmonic sway ``x(t) = r(t) A
    sin(omega t)`` or roll ``theta(t) = r(t) A sin(omega t)`` about ``axis``, with the wave-maker's
    half-cosine ramp ``r`` over ``ramp_periods`` periods.  The fluid is solved in the tank's frame."""
    type: Literal["sway", "roll"]
    amplitude: float = Field(gt=0, description="sway: m; roll: deg")
    period: float = Field(gt=0, description="s")
    ramp_periods: float = Field(2.0, ge=0, description="periods of the half-cosine ramp (0: none)")
    axis: Optional[tuple[float, float]] = Field(
        None, description="roll: the axis in the tank's coordinates, m (default: the floor's centre)")
    cycles: Optional[float] = Field(
        None, gt=0, description="the motion stops after this many periods, ramped down over ramp_periods as it "
                                "was ramped up, and the water then sloshes freely (default: it goes on)")


class Tank(_Section):
    length: float = Field(gt=0)
    height: float = Field(gt=0)
    motion: Optional[TankMotion] = None


class WaterBlock(_Section):
    x: tuple[float, float]
    y: tuple[float, float]


class Water(_Section):
    depth: Optional[float] = Field(None, gt=0)
    blocks: Optional[list[WaterBlock]] = None

    @model_validator(mode="after")
    def _one_of(self):
        if (self.depth is None) == (self.blocks is None):
            raise ValueError("give exactly one of water.depth or water.blocks")
        return self


#: the keys only irregular waves take
IRREGULAR_KEYS = ("gamma", "components", "band", "seed")


class Wavemaker(_Section):
    """A regular wave of ``period`` and ``height`` (piston or flap); with ``wave: solitary`` one
    solitary wave of ``height`` from a piston (Goring's motion, ``wavemaker.SolitaryMotion``; no period);
    with ``wave: irregular`` a JONSWAP sea of significant height ``height`` (H_m0) and peak period
    ``period`` (T_p), ``components`` linear waves over ``band`` times the peak frequency with random
    phases from ``seed`` (``wavemaker.IrregularMotion``)."""
    type: Literal["piston", "flap"] = "piston"
    wave: Literal["regular", "solitary", "irregular"] = Field(
        "regular", description="regular waves, one solitary wave, or an irregular (JONSWAP) sea")
    period: Optional[float] = Field(None, gt=0, description="target wave period, s (regular waves; the peak "
                                    "period T_p of irregular ones)")
    height: float = Field(gt=0, description="target wave height, m (the significant height H_m0 of irregular "
                          "waves)")
    ramp_periods: float = Field(2.0, ge=0, description="periods over which the stroke ramps up")
    hinge_height: float = Field(0.0, ge=0, description="flap: its hinge above the bottom, m (0: bottom-hinged)")
    gamma: float = Field(3.3, ge=1.0, le=20.0, description="irregular: JONSWAP peak enhancement (1: "
                         "Pierson-Moskowitz)")
    components: int = Field(128, ge=8, le=4096, description="irregular: frequency components")
    band: tuple[float, float] = Field((0.5, 2.5), description="irregular: lowest and highest component "
                                      "frequency, multiples of the peak frequency")
    seed: int = Field(1, ge=0, description="irregular: seed of the components' random phases")


class Beach(_Section):
    """A plane slope from the bottom at ``start`` up to the right wall.  ``surface``: ``steps`` builds it
    from the lattice's own sites under the line, a staircase one row high; ``plane`` from layers parallel
    to the slope, ``(k + 1/2) dp`` below it (the fluid is the lattice's sites above the line either
    way).  ``steps`` is the default the stored results were made with; ``plane`` reflects a wave the
    way a plane slope does (docs/wave-tank.md, "Runup on the beach")."""
    start: float = Field(gt=0, description="x where the slope leaves the bottom, m")
    slope: float = Field(gt=0, description="rise over run")
    surface: Literal["steps", "plane"] = Field("steps", description="the lattice's sites under the line "
                                                "(a staircase) or layers parallel to the slope")


class Sponge(_Section):
    side: Literal["left", "right"]
    length: float = Field(gt=0)
    strength: float = Field(ge=0, description="phi at the outer end, 1/s (eq. 21)")


class BodyMotion(_Section):
    """A prescribed sinusoid ``amplitude sin(2 pi t / period)`` of one degree of freedom, ramped in
    with a half-cosine over ``ramp_periods`` (the forced-roll and forced-heave experiments)."""
    dof: Literal["surge", "heave", "roll"]
    amplitude: float = Field(gt=0, description="m for surge and heave, degrees for roll")
    period: float = Field(gt=0, description="s")
    ramp_periods: float = Field(1.0, ge=0)


class Mooring(_Section):
    """A mooring line from a fixed ``anchor`` to a ``fairlead`` on the body (both in the tank's frame, the
    fairlead in the body's upright pose at its start: it turns and moves with the body), per metre of
    span like the body's mass.

    ``type: spring`` (the default): a massless linear spring along the line (a taut line: the usual
    model of a model-scale mooring of a floating body in a wave flume).  Tension ``T = stiffness (l -
    rest_length) + damping dl/dt`` for a stretched line, none for a slack one (``compression: true``
    makes it a spring that pushes too).  ``rest_length`` defaults to the anchor-fairlead distance in the
    body's start pose (initial roll included): no pretension.

    ``type: catenary``: a chain or cable of unstretched ``length``, submerged ``weight`` a metre of line
    and axial stiffness ``axial_stiffness`` (EA) hanging in static equilibrium at every step
    (:mod:`taichi_mps.catenary`: the elastic catenary, with the part that lies on a frictionless seabed
    through the anchor where ``on_seabed``, by default an anchor on the floor, y = 0)."""
    anchor: tuple[float, float]
    fairlead: tuple[float, float]
    type: Literal["spring", "catenary"] = "spring"
    stiffness: Optional[float] = Field(None, gt=0, description="spring: N/m per metre of span (EA / length of the line)")
    rest_length: Optional[float] = Field(None, gt=0, description="spring: unstretched length, m (default: the start pose's)")
    damping: float = Field(0.0, ge=0, description="spring: N s/m per metre of span, along the line")
    compression: bool = Field(False, description="spring: the line pushes when shorter than its rest length")
    length: Optional[float] = Field(None, gt=0, description="catenary: unstretched length of the line, m")
    weight: Optional[float] = Field(None, gt=0, description="catenary: submerged weight, N per metre of line and of span")
    axial_stiffness: Optional[float] = Field(None, gt=0, description="catenary: EA, N per metre of span")
    on_seabed: Optional[bool] = Field(None, description="catenary: the line may lie on a seabed through the anchor "
                                                        "(default: where the anchor is on the floor, y = 0)")

    def start_length(self) -> float:
        return math.hypot(self.fairlead[0] - self.anchor[0], self.fairlead[1] - self.anchor[1])

    @property
    def unstretched(self) -> float:
        if self.type == "catenary":
            return self.length
        return self.rest_length if self.rest_length is not None else self.start_length()

    @property
    def seabed(self) -> bool:
        """A catenary's line may lie on the seabed (a horizontal one through the anchor)."""
        return self.on_seabed if self.on_seabed is not None else abs(self.anchor[1]) < 1e-9

    @property
    def taut_stiffness(self) -> Optional[float]:
        """A catenary's stiffness once pulled taut, ``EA / L`` (N/m per metre of span)."""
        if self.type == "catenary" and self.axial_stiffness and self.length:
            return self.axial_stiffness / self.length
        return None


class Body(_Section):
    """A rigid body of wall + dummy particles (DESIGN.md 3.5): a box (``size``), a circular cylinder
    (``shape: circle``, ``radius``) or any convex section (``shape: polygon``, ``vertices`` relative to
    ``center``, either turning sense).  ``center`` is the geometric centre of a box or circle and a
    polygon's reference point; ``center_of_gravity`` is G (by default the centre, a polygon's centroid),
    both in the upright pose; the body is then rotated by ``initial_roll_deg`` about G.  Mass from
    ``mass`` or ``density`` (per metre of span); ``inertia`` about G defaults to a uniform body's."""
    name: str = Field(min_length=1)
    shape: Literal["box", "circle", "polygon"] = "box"
    size: Optional[tuple[float, float]] = Field(None, description="box: width, height, m")
    radius: Optional[float] = Field(None, gt=0, description="circle: radius, m")
    vertices: Optional[list[tuple[float, float]]] = Field(
        None, description="polygon: the corners relative to center, m (convex)")
    center: tuple[float, float]
    center_of_gravity: Optional[tuple[float, float]] = None
    mass: Optional[float] = Field(None, gt=0, description="kg per metre of span")
    density: Optional[float] = Field(None, gt=0, description="kg/m^3")
    inertia: Optional[float] = Field(None, gt=0, description="kg m^2 per metre, about G")
    initial_roll_deg: float = Field(0.0, ge=-60, le=60)
    free: list[Literal["surge", "heave", "roll"]] = []
    motion: Optional[BodyMotion] = None
    added_mass: Optional[tuple[float, float, float]] = Field(
        None, description="surge, heave, roll added-mass estimates of the coupling (auto if omitted; 0 0 0 off)")
    moorings: list[Mooring] = Field([], description="lines from anchors to the body (linear springs or catenaries)")

    def polygon(self):
        """A polygon's vertices in the tank's frame (upright pose), counter-clockwise; None otherwise."""
        if self.shape != "polygon" or not self.vertices or len(self.vertices) < 3:
            return None
        from .polygon import counter_clockwise

        return counter_clockwise([(self.center[0] + x, self.center[1] + y) for x, y in self.vertices])

    @property
    def extent(self) -> tuple[float, float]:
        """Width and height of the upright outline (a circle's: its diameter twice; a polygon's bounding box)."""
        if self.shape == "circle":
            d = 2.0 * (self.radius or 0.0)
            return d, d
        if self.shape == "polygon":
            poly = self.polygon()
            if poly is None:
                return 0.0, 0.0
            span = poly.max(axis=0) - poly.min(axis=0)
            return float(span[0]), float(span[1])
        return tuple(self.size) if self.size is not None else (0.0, 0.0)

    @property
    def x_range(self) -> tuple[float, float]:
        """Leftmost and rightmost x of the upright outline."""
        poly = self.polygon()
        if poly is not None:
            return float(poly[:, 0].min()), float(poly[:, 0].max())
        half = 0.5 * self.extent[0]
        return self.center[0] - half, self.center[0] + half

    @property
    def keel(self) -> float:
        """Height of the upright outline's lowest point."""
        if self.shape == "polygon" and self.polygon() is not None:
            return float(self.polygon()[:, 1].min())
        return self.center[1] - 0.5 * self.extent[1]

    @property
    def area(self) -> float:
        if self.shape == "circle":
            return math.pi * (self.radius or 0.0) ** 2
        if self.shape == "polygon":
            from .polygon import area_centroid

            poly = self.polygon()
            return area_centroid(poly)[0] if poly is not None else 0.0
        return self.extent[0] * self.extent[1]

    @property
    def body_mass(self) -> float:
        return self.mass if self.mass is not None else self.density * self.area

    @property
    def gravity_centre(self) -> tuple[float, float]:
        if self.center_of_gravity is not None:
            return tuple(self.center_of_gravity)
        if self.shape == "polygon" and self.polygon() is not None:
            from .polygon import area_centroid

            c = area_centroid(self.polygon())[1]
            return float(c[0]), float(c[1])
        return tuple(self.center)

    @property
    def body_inertia(self) -> float:
        if self.inertia is not None:
            return self.inertia
        gx, gy = self.gravity_centre
        if self.shape == "polygon":
            from .polygon import polar_moment

            return self.body_mass / self.area * polar_moment(self.polygon(), (gx, gy))
        off2 = (gx - self.center[0]) ** 2 + (gy - self.center[1]) ** 2
        if self.shape == "circle":
            return self.body_mass * (0.5 * self.radius ** 2 + off2)
        b, h = self.extent
        return self.body_mass * ((b * b + h * h) / 12.0 + off2)


class Gauge(_Section):
    name: str
    type: Literal["elevation", "front", "column_height", "pressure", "runup"]
    x: Optional[float] = None
    point: Optional[tuple[float, float]] = None
    radius: Optional[float] = Field(None, gt=0)
    direction: Optional[Literal["right", "left"]] = Field(
        None, description="front gauges: the way the front runs (default right, +x)")
    level: Optional[float] = Field(
        None, ge=0, description="front gauges: the height above the floor, m, at which the front is read "
                                "(default 0, on the floor); over a wet bed, one above the bed reads the bore; "
                                "runup gauges: the water's least thickness above the slope, m (default one spacing)")


class Frames(_Section):
    interval: float = Field(0.04, gt=0)
    width: int = Field(1280, gt=0)


class Output(_Section):
    interval: float = Field(0.01, gt=0)
    frames: Frames = Frames()
    checkpoint_interval: float = Field(1.0, gt=0)
    progress_interval_s: float = Field(2.0, gt=0, description="seconds of wall time between progress lines")


class Scene(_Section):
    name: str = Field(min_length=1)
    physics: Physics = Physics()
    discretisation: Discretisation
    solver: Solver = Solver()
    time: Time
    tank: Tank
    water: Water
    wavemaker: Optional[Wavemaker] = None
    beach: Optional[Beach] = None
    sponges: list[Sponge] = []
    bodies: list[Body] = []
    gauges: list[Gauge] = []
    output: Output = Output()

    # --- derived quantities -------------------------------------------------------------------------
    @property
    def spacing(self) -> float:
        return self.discretisation.spacing

    @property
    def cutoff_radius(self) -> float:
        return self.discretisation.re_ratio * self.discretisation.spacing

    @property
    def still_water_level(self) -> Optional[float]:
        return self.water.depth


# ----------------------------------------------------------------------------------------------------
def _a(word: str) -> str:
    """``word`` with its indefinite article ("an elevation", "a pressure")."""
    return ("an " if word[:1] in "aeiou" else "a ") + word


def _dotted(loc: tuple) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def _parse_value(text: str) -> Any:
    """Parse the right-hand side of ``--set key=value`` as YAML (numbers, lists, booleans, strings)."""
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError:
        return text


def apply_overrides(data: dict, overrides: dict[str, Any]) -> dict:
    """Set dotted keys (``a.b.c``, ``bodies[0].mass`` or ``bodies.0.mass``) in a nested dict; returns a
    new dict.  A part of digits alone is a list index, as ``[index]`` is."""
    import copy
    import re

    data = copy.deepcopy(data)
    problems = []
    for key, value in overrides.items():
        parts: list[Any] = []
        for token in key.split("."):
            if token.isdigit() and parts:
                parts.append(int(token))
                continue
            m = re.fullmatch(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)", token)
            if not m:
                problems.append((key, value, "not a dotted key (use section.key, list[index].key or list.index.key)"))
                parts = []
                break
            parts.append(m.group(1))
            parts.extend(int(i) for i in re.findall(r"\[(\d+)\]", m.group(2)))
        if not parts:
            continue
        cur = data
        ok = True
        for part in parts[:-1]:
            if isinstance(part, int):
                if not isinstance(cur, list) or part >= len(cur):
                    ok = False
                    break
                cur = cur[part]
            else:
                if not isinstance(cur, dict):
                    ok = False
                    break
                cur = cur.setdefault(part, {})
        last = parts[-1]
        if ok and isinstance(last, int):
            ok = isinstance(cur, list) and last < len(cur)
        elif ok:
            ok = isinstance(cur, dict)
        if not ok:
            problems.append((key, value, "no such place in the scene to set"))
            continue
        cur[last] = _parse_value(value) if isinstance(value, str) else value
    if problems:
        raise ConfigError(problems)
    return data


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
    if d.free_surface == "half_row":
        if d.pressure_gradient != "min_reference":
            problems.append(("discretisation.pressure_gradient", d.pressure_gradient,
                             "free_surface: half_row fills the surface particles' empty support in the (P_j - P_hat_i) "
                             "gradient; use pressure_gradient: min_reference, or free_surface: particles"))
        if not d.gradient_correction:
            problems.append(("discretisation.gradient_correction", d.gradient_correction,
                             "free_surface: half_row completes the surface particles' moment matrix; it needs "
                             "gradient_correction: true, or free_surface: particles"))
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
        from .wavemaker import wavenumber

        w = scene.wavemaker
        if scene.water.depth is None:
            problems.append(("wavemaker", w.type, "a wave-maker needs water.depth (a still water level)"))
        elif w.type == "flap" and w.hinge_height > scene.water.depth - 2 * dp:
            problems.append(("wavemaker.hinge_height", w.hinge_height,
                             f"the flap's hinge must lie at least two spacings below the still water level "
                             f"(water.depth = {scene.water.depth}, spacing = {dp})"))
        elif w.type == "piston" and w.hinge_height != 0.0:
            problems.append(("wavemaker.hinge_height", w.hinge_height, "only a flap has a hinge (wavemaker.type: flap)"))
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


def outline_offsets(body: Body, points: int = 64) -> list[tuple[float, float]]:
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


def body_outline(body: Body, x: Optional[float] = None, y: Optional[float] = None,
                 roll: Optional[float] = None, points: int = 64) -> list[tuple[float, float]]:
    """The outline (:func:`outline_offsets`) with G at ``(x, y)`` rolled by ``roll`` radians; by default
    the initial pose (G where the scene puts it, rotated by ``initial_roll_deg``)."""
    gx, gy = body.gravity_centre
    x = gx if x is None else x
    y = gy if y is None else y
    th = math.radians(body.initial_roll_deg) if roll is None else roll
    c, s = math.cos(th), math.sin(th)
    return [(x + c * lx - s * ly, y + s * lx + c * ly) for lx, ly in outline_offsets(body, points)]


def _polygon_problems(b: Body, dp: float) -> list[tuple[str, Any, str]]:
    """What is wrong with a polygon body's outline (key under the body, value, reason)."""
    from .polygon import counter_clockwise, edge_normals, is_convex, signed_area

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


#: the mooring's explicit update is kept well inside its stability limit: dt sqrt(k / m) below this
MOORING_STEP_LIMIT = 0.5
def mooring_step_number(dt: float, stiffness: float, mass: float) -> float:
    """``dt sqrt(k / m)``: the explicit mooring update's step against the line's own period, at most
    ``MOORING_STEP_LIMIT``."""
    return dt * math.sqrt(stiffness / mass)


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
                from .catenary import line_stiffness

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


def paddle_gaps(scene: Scene, outlines: Optional[dict] = None) -> list[tuple[int, float, float]]:
    """``(i, gap, reach)`` for each body: how far its initial outline stays clear of the wave-maker at
    full stroke (negative: the paddle would sweep through it), ``reach`` the paddle's largest excursion
    from x = 0 at the body's nearest vertex.  A piston moves ``S/2`` at every height; a flap's face,
    turned about its hinge ``l`` by ``atan(S / 2 / (h - l))``, reaches ``(y - l) S / 2 / (h - l)`` at
    height ``y`` (nothing below the hinge).  None without a wave-maker or where its stroke is undefined."""
    w = scene.wavemaker
    if w is None or scene.water.depth is None:
        return []
    try:
        from .wavemaker import paddle_motion

        half = paddle_motion(scene).advance
    except (ValueError, ArithmeticError):
        return []
    h, l = scene.water.depth, w.hinge_height

    def reach(y):
        return half if w.type == "piston" else half * max(0.0, y - l) / (h - l)

    out = []
    for i, poly in _outline_polygons(scene, outlines).items():
        x, y = min(poly, key=lambda p: p[0] - reach(p[1]))
        out.append((i, x - reach(y), reach(y)))
    return out


def beach_gaps(scene: Scene, outlines: Optional[dict] = None) -> list[tuple[int, float]]:
    """``(i, gap)`` for each body: the distance from its initial outline to the beach
    (:func:`_beach_wedge`), negative where it reaches into it; none without a beach."""
    from .polygon import convex_gap

    wedge = _beach_wedge(scene)
    if wedge is None:
        return []
    return [(i, convex_gap(poly, wedge)) for i, poly in _outline_polygons(scene, outlines).items()]


def _beach_wedge(scene: Scene) -> Optional[np.ndarray]:
    """The beach's solid as a counter-clockwise polygon: the wedge under ``y = slope (x - start)`` in the
    tank; None without a beach."""
    from .polygon import counter_clockwise

    beach = scene.beach
    if beach is None or beach.start >= scene.tank.length:
        return None
    L, H = scene.tank.length, scene.tank.height
    top = beach.slope * (L - beach.start)
    if top < 1e-9 * H:                 # no wedge to measure a gap to (the consistency check names the slope)
        return None
    wedge = ([(beach.start, 0.0), (L, 0.0), (L, top)] if top <= H else
             [(beach.start, 0.0), (L, 0.0), (L, H), (beach.start + H / beach.slope, H)])
    return counter_clockwise(np.asarray(wedge, dtype=float))


def body_gaps(scene: Scene, outlines: Optional[dict] = None) -> list[tuple[int, int, float]]:
    """``(j, i, gap)`` for each pair of bodies ``i < j``: the distance between their initial outlines
    (:func:`body_outline`; a circle's is its inscribed 64-gon), negative where they overlap
    (:func:`polygon.convex_gap`)."""
    from .polygon import convex_gap

    polys = _outline_polygons(scene, outlines)
    keys = sorted(polys)
    return [(j, i, convex_gap(polys[i], polys[j])) for a, i in enumerate(keys) for j in keys[a + 1:]]


def _outline_polygons(scene: Scene, outlines: Optional[dict] = None) -> dict[int, np.ndarray]:
    """Each body's initial outline (``outlines``, else :func:`body_outline`) as a counter-clockwise array."""
    from .polygon import counter_clockwise

    if outlines is None:
        outlines = {i: body_outline(b) for i, b in enumerate(scene.bodies)}
    return {i: counter_clockwise(np.asarray(o, dtype=float)) for i, o in sorted(outlines.items())}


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
    from .sloshing import natural_frequencies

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
    if scene.beach is not None and scene.beach.surface == "steps" and any(g.type == "runup" for g in scene.gauges):
        out.append("beach.surface = steps with a runup gauge: the staircase of lattice sites takes much of a wave's "
                   "energy (reflection 0.20 against a plane slope's 0.65, docs/wave-tank.md, \"Runup on the beach\"); "
                   "beach.surface: plane builds the slope from layers parallel to it")
    if scene.wavemaker is not None and scene.water.depth is not None and scene.wavemaker.wave == "solitary":
        out.extend(_solitary_warnings(scene))
    elif scene.wavemaker is not None and scene.water.depth is not None:
        from .wavemaker import wavenumber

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
            from .analysis import GODA_SUZUKI_RANGE, reflection_gauge_pairs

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
                           f"of the wave and one of 1.02 wavelengths 7.3 % (docs/wave-tank.md), so under "
                           f"{SPONGE_WAVELENGTHS} wavelengths it may reflect more than 10 %")
        if not any(sp.side == "right" and sp.strength > 0 for sp in scene.sponges):
            from .wavemaker import group_velocity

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


#: an irregular sea's record after the waves reach the farthest gauge, in peak periods, below which its
#: spectrum is a rough estimate (Welch segments of 8 peak periods, half overlapping: three of them)
IRREGULAR_RECORD_PERIODS = 16


def _irregular_warnings(scene: Scene) -> list[str]:
    """An irregular sea whose band's shortest components are under ten spacings long (MPS damps them),
    and a record too short after the waves reach the farthest gauge for a spectral estimate."""
    from .analysis import irregular_arrival
    from .wavemaker import paddle_motion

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
    from .analysis import resolved_variance_fraction
    from .wavemaker import paddle_motion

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
    from .wavemaker import SolitaryMotion, synolakis_runup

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
    """A pressure gauge whose whole disc (``point``, ``radius``: probes.mean_pressure) lies inside one of
    ``solids`` (``(where, polygon, how)``: the bodies' initial outlines, the beach's wedge) holds no fluid
    particle, so it reads NaN."""
    from .polygon import signed_distance

    radius = g.radius or 2.0 * scene.spacing
    point = np.asarray([g.point], dtype=float)
    return [f"gauges[{i}].point = {list(g.point)}: {where} (its disc of radius {radius:g} m {how}), where no fluid "
            "particle is, so it reads NaN" for where, poly, how in solids if signed_distance(point, poly)[0] <= -radius]


def _front_band_bed(scene: Scene, level: float, direction: str) -> Optional[float]:
    """Where a front gauge's band (``level`` to ``level + 2 dp``, probes.front_position) holds water that
    runs, with no gap the probe's walk stops at, from the release side to the far wall at the start: the
    shallowest top of that water (the bed's depth), else None."""
    from .probes import GAP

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
"""``check`` warns of a body whose draft is under this many spacings (the paper's box at the demo's
dp = 0.02 has 2.5; its density-150 variant, 0.75, heaved 10.8 mm in a wave that moved the water 29 mm)."""


def _floating_body_warnings(scene: Scene) -> list[str]:
    """A body whose draft is under :data:`MIN_DRAFT_SPACINGS` spacings is coarsely resolved.
    A body free to heave that is placed far from its floating draft starts with a drop (or a jump),
    one heavier than the water it can displace sinks, and one free to roll, released upright, whose
    centre of buoyancy is not under G heels at once."""
    from .bodies import hydrostatics, equilibrium_draft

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
                from .bodies import equilibrium_heel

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


def validate(data: Any) -> Scene:
    """Validate a scene mapping; raise :class:`ConfigError` listing every problem."""
    if not isinstance(data, dict):
        raise ConfigError([("<scene>", type(data).__name__, "a scene file must be a YAML mapping")])
    try:
        scene = Scene.model_validate(data)
    except ValidationError as exc:
        problems = []
        for err in exc.errors():
            loc = tuple(err["loc"])
            key = _dotted(loc) or "<scene>"
            value = err.get("input") if err["type"] != "missing" else None
            msg = err["msg"]
            if err["type"] == "extra_forbidden":
                msg = "unknown key"
            elif err["type"] == "missing":
                msg = "required key is missing"
            problems.append((key, value, msg))
        raise ConfigError(problems) from None
    problems = _check_consistency(scene)
    if problems:
        raise ConfigError(problems)
    return scene


def load_scene(source: str | Path | dict, overrides: Optional[dict[str, Any]] = None) -> Scene:
    """Load a scene from a YAML path (or an already-parsed mapping) and apply dotted overrides."""
    if isinstance(source, dict):
        data = source
    elif not isinstance(source, (str, Path)):
        raise ConfigError([("<scene>", type(source).__name__, "a scene is a YAML file path or a mapping")])
    else:
        path = Path(source)
        if not path.is_file():
            raise ConfigError([("<scene>", str(path), "no such scene file")])
        try:
            data = yaml.safe_load(path.read_text())
        except yaml.YAMLError as exc:
            raise ConfigError([("<scene>", str(path), f"not valid YAML: {exc}")]) from None
    if overrides:
        if not isinstance(data, dict):
            raise ConfigError([("<scene>", type(data).__name__, "a scene file must be a YAML mapping")])
        data = apply_overrides(data, overrides)
    return validate(data)


def parse_set_arguments(items: list[str]) -> dict[str, Any]:
    """``["a.b=1", ...]`` -> ``{"a.b": "1"}``; values are parsed as YAML when applied."""
    out = {}
    problems = []
    for item in items or []:
        if "=" not in item:
            problems.append(("--set", item, "expected key=value"))
            continue
        k, v = item.split("=", 1)
        out[k.strip()] = v
    if problems:
        raise ConfigError(problems)
    return out
