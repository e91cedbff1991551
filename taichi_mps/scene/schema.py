"""Scene schema: typed, validated sections of one YAML scene file (pydantic models, data only).

A field's type, range and description live here; :mod:`taichi_mps.scene_checks` adds the cross-field
checks, and ``docs/guide/scene-reference.md`` is generated from the field descriptions.
"""
from __future__ import annotations

import math
from typing import Literal, Optional

from pydantic import BaseModel, ConfigDict, Field, model_validator

from taichi_mps.geometry.polygon import area_centroid, counter_clockwise, polar_moment


class _Section(BaseModel):
    #: inf and NaN are refused everywhere ("Input should be a finite number", naming the key)
    model_config = ConfigDict(extra="forbid", validate_assignment=True, allow_inf_nan=False)


class Physics(_Section):
    gravity: float = Field(9.81, gt=0, description="gravitational acceleration, m/s^2")
    density: float = Field(1000.0, gt=0, description="water density, kg/m^3")
    viscosity: float = Field(1.0e-6, ge=0, description="kinematic viscosity, m^2/s")


class Discretisation(_Section):
    spacing: float = Field(gt=0, description="initial particle spacing dp, m")
    re_ratio: float = Field(2.3, gt=1.0, le=4.5, description="cutoff radius re = re_ratio * spacing")
    gamma: float = Field(0.01, ge=0, le=1, description="mixed-source blending parameter of eq. 12")
    lattice: Literal["square", "hexagonal"] = Field(
        "square", description="initial particle lattice of the fluid, tank walls and beach: square (the "
        "paper's), or hexagonal, the packing a stirred fluid recrystallises into (docs/journal/floating-bodies.md)")
    collision_distance: float = Field(
        0.98, ge=0, lt=1, description="collision model on pairs closer than this many spacings; 0 turns it off")
    collision_restitution: float = Field(0.2, ge=0, le=1, description="restitution of the collision model")
    collision_speed: float = Field(
        10.0, gt=0, description="m/s: the collision model removes a close pair's approach over dp / collision_speed "
        "(1 ms at dp = 0.01), a share min(1, dt / that) each step, so what it removes a second does not depend "
        "on dt (all of it each step at dt >= 0.1 dp s/m, the scenes' steps)")
    wall_collision_distance: float = Field(
        0.9, ge=0, lt=1, description="after the pair collisions, no fluid particle closer than this many spacings "
        "to a tank-wall, dummy, wave-maker or beach particle still approaches it (the wall has the last word; "
        "body particles are left out); 0 turns it off")
    surface_beta: float = Field(0.97, gt=0, lt=1, description="n > beta n0: interior (eq. 17)")
    surface_beta_low: float = Field(0.8, gt=0, lt=1, description="n < this * n0: surface")
    surface_alpha: float = Field(0.9, gt=0, description="|F| > alpha |F|0: surface (eq. 19)")


class Solver(_Section):
    preconditioner: Literal["multigrid", "jacobi"] = Field(
        "multigrid", description="the cell-aggregation multigrid V-cycle (10-20 CG iterations a step whatever "
        "the size), or Jacobi, the reference (about 1.5 sqrt(N) iterations a step)")
    tolerance: float = Field(1.0e-8, gt=0, lt=1, description="CG residual relative to ||b||")
    max_iterations: int = Field(5000, gt=0, description="CG iterations a step before it gives up (a warning)")


class Time(_Section):
    """``dt`` is the step; with ``adaptive`` it is the largest step and each step is
    ``min(dt, courant * dp / max speed)``, cut to land on every output time (off by default: the paper
    fixes dt).  ``dt_min`` is the step below which an adaptive run stops as diverging."""
    dt: float = Field(gt=0, description="time step, s (with adaptive: the largest step)")
    end: float = Field(gt=0, description="simulated time to run to, s")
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
    type: Literal["sway", "roll"] = Field(description="a harmonic sway (x) or roll (about axis)")
    amplitude: float = Field(gt=0, description="sway: m; roll: deg")
    period: float = Field(gt=0, description="s")
    ramp_periods: float = Field(2.0, ge=0, description="periods of the half-cosine ramp (0: none)")
    axis: Optional[tuple[float, float]] = Field(
        None, description="roll: the axis in the tank's coordinates, m (default: the floor's centre)")
    cycles: Optional[float] = Field(
        None, gt=0, description="the motion stops after this many periods, ramped down over ramp_periods as it "
                                "was ramped up, and the water then sloshes freely (default: it goes on)")


class Tank(_Section):
    length: float = Field(gt=0, description="inner length, m (x from 0 at the left wall)")
    height: float = Field(gt=0, description="inner height, m (y from 0 at the floor)")
    motion: Optional[TankMotion] = Field(None, description="the whole tank swayed or rolled (sloshing)")


class WaterBlock(_Section):
    x: tuple[float, float] = Field(description="x range of the block, m")
    y: tuple[float, float] = Field(description="y range of the block, m")


class Water(_Section):
    depth: Optional[float] = Field(None, gt=0, description="still water depth, m (or give blocks)")
    blocks: Optional[list[WaterBlock]] = Field(None, description="rectangles of water (a dam break), instead of a depth")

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
    type: Literal["piston", "flap"] = Field("piston", description="the paddle: a piston, or a flap hinged at hinge_height")
    wave: Literal["regular", "solitary", "irregular"] = Field(
        "regular", description="regular waves, one solitary wave, or an irregular (JONSWAP) sea")
    period: Optional[float] = Field(None, gt=0, description="target wave period, s (regular waves; the peak "
                                    "period T_p of irregular ones)")
    height: float = Field(ge=0, description="target wave height, m (the significant height H_m0 of irregular "
                          "waves); 0 with absorption: true and regular waves: the paddle makes no wave and only "
                          "absorbs what arrives, its gains set at period (e.g. a body's roll period in a free decay)")
    ramp_periods: float = Field(2.0, ge=0, description="periods over which the stroke ramps up")
    hinge_height: float = Field(0.0, ge=0, description="flap: its hinge above the bottom, m (0: bottom-hinged)")
    gamma: float = Field(3.3, ge=1.0, le=20.0, description="irregular: JONSWAP peak enhancement (1: "
                         "Pierson-Moskowitz)")
    components: int = Field(128, ge=8, le=4096, description="irregular: frequency components")
    band: tuple[float, float] = Field((0.5, 2.5), description="irregular: lowest and highest component "
                                      "frequency, multiples of the peak frequency")
    seed: int = Field(1, ge=0, description="irregular: seed of the components' random phases")
    absorption: bool = Field(False, description="active absorption: the paddle's velocity corrected each step "
                             "from the surface measured three spacings ahead of it, so that waves arriving from the "
                             "tank are not reflected (docs/method/wave-maker.md); false: the paper's rigid paddle")
    absorption_drift_periods: float = Field(16.0, gt=1.0, description="absorption: periods over which the "
                                            "paddle's correction returns to its target mean position (and "
                                            "twice those over which a mean level is taken from the measured "
                                            "surface)")


class Beach(_Section):
    """A plane slope from the bottom at ``start`` up to the right wall.  ``surface``: ``steps`` builds it
    from the lattice's own sites under the line, a staircase one row high; ``plane`` from layers parallel
    to the slope, ``(k + 1/2) dp`` below it (the fluid is the lattice's sites above the line either
    way).  ``steps`` is the default the stored results were made with; ``plane`` reflects a wave the
    way a plane slope does (docs/journal/wave-tank.md, "Runup on the beach")."""
    start: float = Field(gt=0, description="x where the slope leaves the bottom, m")
    slope: float = Field(gt=0, description="rise over run")
    surface: Literal["steps", "plane"] = Field("steps", description="the lattice's sites under the line "
                                                "(a staircase) or layers parallel to the slope")


class Sponge(_Section):
    side: Literal["left", "right"] = Field(description="the tank end the layer starts from")
    length: float = Field(gt=0, description="length of the layer, m")
    strength: float = Field(ge=0, description="phi at the outer end, 1/s (eq. 21)")


class BodyMotion(_Section):
    """A prescribed sinusoid ``amplitude sin(2 pi t / period)`` of one degree of freedom, ramped in
    with a half-cosine over ``ramp_periods`` (the forced-roll and forced-heave experiments)."""
    dof: Literal["surge", "heave", "roll"] = Field(description="the degree of freedom prescribed")
    amplitude: float = Field(gt=0, description="m for surge and heave, degrees for roll")
    period: float = Field(gt=0, description="s")
    ramp_periods: float = Field(1.0, ge=0, description="periods of the half-cosine ramp (0: none)")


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
    anchor: tuple[float, float] = Field(description="the line's fixed end, m")
    fairlead: tuple[float, float] = Field(description="where it holds the body, m, in the upright start pose")
    type: Literal["spring", "catenary"] = Field("spring", description="a linear spring, or an elastic catenary")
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
    """A rigid body of wall + dummy particles (docs/method/bodies.md): a box (``size``), a circular cylinder
    (``shape: circle``, ``radius``) or any convex section (``shape: polygon``, ``vertices`` relative to
    ``center``, either turning sense).  ``center`` is the geometric centre of a box or circle and a
    polygon's reference point; ``center_of_gravity`` is G (by default the centre, a polygon's centroid),
    both in the upright pose; the body is then rotated by ``initial_roll_deg`` about G.  Mass from
    ``mass`` or ``density`` (per metre of span); ``inertia`` about G defaults to a uniform body's."""
    name: str = Field(min_length=1, description="names its rows in bodies.csv and its plots")
    shape: Literal["box", "circle", "polygon"] = Field("box", description="box (size), circle (radius) or convex polygon (vertices)")
    size: Optional[tuple[float, float]] = Field(None, description="box: width, height, m")
    radius: Optional[float] = Field(None, gt=0, description="circle: radius, m")
    vertices: Optional[list[tuple[float, float]]] = Field(
        None, description="polygon: the corners relative to center, m (convex)")
    center: tuple[float, float] = Field(description="geometric centre in the upright pose, m")
    center_of_gravity: Optional[tuple[float, float]] = Field(None, description="G in the upright pose, m (default: the centroid)")
    mass: Optional[float] = Field(None, gt=0, description="kg per metre of span")
    density: Optional[float] = Field(None, gt=0, description="kg/m^3")
    inertia: Optional[float] = Field(None, gt=0, description="kg m^2 per metre, about G")
    initial_roll_deg: float = Field(0.0, ge=-60, le=60, description="start heel about G, deg, positive anticlockwise")
    free: list[Literal["surge", "heave", "roll"]] = Field([], description="degrees of freedom left free ([]: held)")
    motion: Optional[BodyMotion] = Field(None, description="one degree of freedom prescribed harmonically (forced motion)")
    added_mass: Optional[tuple[float, float, float]] = Field(
        None, description="surge, heave, roll added-mass estimates of the coupling (auto if omitted; 0 0 0 off)")
    moorings: list[Mooring] = Field([], description="lines from anchors to the body (linear springs or catenaries)")

    def polygon(self):
        """A polygon's vertices in the tank's frame (upright pose), counter-clockwise; None otherwise."""
        if self.shape != "polygon" or not self.vertices or len(self.vertices) < 3:
            return None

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

            c = area_centroid(self.polygon())[1]
            return float(c[0]), float(c[1])
        return tuple(self.center)

    @property
    def body_inertia(self) -> float:
        if self.inertia is not None:
            return self.inertia
        gx, gy = self.gravity_centre
        if self.shape == "polygon":

            return self.body_mass / self.area * polar_moment(self.polygon(), (gx, gy))
        off2 = (gx - self.center[0]) ** 2 + (gy - self.center[1]) ** 2
        if self.shape == "circle":
            return self.body_mass * (0.5 * self.radius ** 2 + off2)
        b, h = self.extent
        return self.body_mass * ((b * b + h * h) / 12.0 + off2)


#: the keys each type of gauge takes besides name and type
GAUGE_KEYS = {"elevation": ("x",), "column_height": ("x",), "front": ("direction", "level"),
              "pressure": ("point", "radius"), "runup": ("level",)}


class Gauge(_Section):
    name: str = Field(description="the column of gauges.csv")
    type: Literal["elevation", "front", "column_height", "pressure", "runup"] = Field(
        description="surface elevation or water column height at x, the front, the pressure at point (a sensor: "
                    "fitted to the disc's particles every step, averaged over the output interval), the run-up edge")
    x: Optional[float] = Field(None, description="elevation, column_height: where, m")
    point: Optional[tuple[float, float]] = Field(None, description="pressure: the sensor's point and its disc's "
                                                 "centre, m (on a wall's face for a wall sensor)")
    radius: Optional[float] = Field(None, gt=0, description="pressure: the disc's radius, m (default two spacings)")
    direction: Optional[Literal["right", "left"]] = Field(
        None, description="front gauges: the way the front runs (default right, +x)")
    level: Optional[float] = Field(
        None, ge=0, description="front gauges: the height above the floor, m, at which the front is read "
                                "(default 0, on the floor); over a wet bed, one above the bed reads the bore; "
                                "runup gauges: the water's least thickness above the slope, m (default one spacing)")


class Frames(_Section):
    interval: float = Field(0.04, gt=0, description="simulated time between frames and snapshots, s")
    width: int = Field(1280, gt=0, description="frame width, pixels")
    keep: bool = Field(True, description="keep frames/*.png once the video is made (false deletes them; "
                                         "taichi-mps render redraws them from the snapshots)")


class Output(_Section):
    interval: float = Field(0.01, gt=0, description="simulated time between CSV rows, s")
    frames: Frames = Field(Frames(), description="frames and snapshots")
    checkpoint_interval: float = Field(1.0, gt=0, description="simulated time between checkpoints, s")
    progress_interval_s: float = Field(2.0, gt=0, description="seconds of wall time between progress lines")


class Scene(_Section):
    name: str = Field(min_length=1, description="the scene's name; the default run directory is renders/<name>/")
    physics: Physics = Field(Physics(), description="the water's properties")
    discretisation: Discretisation = Field(description="particle spacing and the method's parameters")
    solver: Solver = Field(Solver(), description="the pressure equation's solver")
    time: Time = Field(description="the step and the end")
    tank: Tank = Field(description="the tank's inner size, and its motion")
    water: Water = Field(description="where the water starts")
    wavemaker: Optional[Wavemaker] = Field(None, description="a paddle at the left wall")
    beach: Optional[Beach] = Field(None, description="a slope at the right end")
    sponges: list[Sponge] = Field([], description="damping layers (eq. 21)")
    bodies: list[Body] = Field([], description="rigid bodies, held, free or forced")
    gauges: list[Gauge] = Field([], description="probes written to gauges.csv")
    output: Output = Field(Output(), description="what is written, and how often")

    # --- derived quantities -------------------------------------------------------------------------
    @property
    def spacing(self) -> float:
        return self.discretisation.spacing

    @property
    def cutoff_radius(self) -> float:
        return self.discretisation.re_ratio * self.discretisation.spacing

    @property
    def incident_waves(self) -> Optional[Wavemaker]:
        """The wave-maker where it makes waves; None without one or where it only absorbs (height 0)."""
        w = self.wavemaker
        return w if w is not None and w.height > 0 else None

    @property
    def collision_time(self) -> float:
        """tau_c = dp / collision_speed, s: the collision model spreads a close pair's loss over it."""
        return self.discretisation.spacing / self.discretisation.collision_speed

    @property
    def still_water_level(self) -> Optional[float]:
        return self.water.depth
