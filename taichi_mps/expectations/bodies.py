"""Potential-flow theory for a scene's body: the open-water or tank boundary-element model it is compared with."""
from __future__ import annotations

from taichi_mps.expectations.hydrostatics import hydrostatics, wetted_hull
from taichi_mps.theory.potential_flow import FloatingBox, FloatingSection


def tank_applies(scene) -> bool:
    """The tank form of the theory (:func:`body_theory` with ``tank=True``) assumes a reflecting paddle or
    wall at x = 0 (no left sponge, no absorbing paddle) and a far end that absorbs (a beach or a right
    sponge).  With an absorbing paddle and an absorbing far end the outgoing condition holds at both ends:
    open water's theory is the tank's."""
    sides = {s.side for s in scene.sponges}
    absorbing_paddle = scene.wavemaker is not None and scene.wavemaker.absorption
    return "left" not in sides and not absorbing_paddle and ("right" in sides or scene.beach is not None)


def body_theory(spec, scene, modes: int = 40, tank: bool = False):
    """The linear potential-flow model of a body upright at its draft (``bodies.hydrostatics``: placed,
    or floating where heave is free), G where the scene puts it: a box by eigenfunction matching
    (``potential_flow.FloatingBox``), any other shape by the hybrid boundary-element solution
    (``potential_flow.FloatingSection``: a circle's wetted arc, a polygon's wetted contour).  None where there is none: water given as
    blocks, or a body that does not pierce the surface.

    ``tank``: in the scene's tank instead of open water, the wave-maker (piston or flap, or the plain
    wall at x = 0 where there is none) at its rest position reflecting the body's waves and the far end
    absorbing them; the exciting loads are then those the paddle's motion makes, per unit amplitude of
    the open-water wave it would make.  None where :func:`tank_applies` says the tank is not of that
    kind, and where the tank holds other bodies: their scattering (the waves they reflect back, the
    shelter they give) is not in the model, so it would describe a tank that is not the scene's."""

    if scene.water.depth is None or (tank and (not tank_applies(scene) or len(scene.bodies) > 1)):
        return None
    hydro = hydrostatics(spec, scene)
    d = hydro["draft"]
    height = spec.extent[1]
    if not 0.0 < d < height:
        return None
    gx, gy = spec.gravity_centre
    bottom = spec.keel
    z_g = -d + (gy - bottom)                          # G above the still water, the keel at -d
    common = {"x_g": gx - spec.center[0], "z_g": z_g, "density": scene.physics.density,
              "gravity": scene.physics.gravity}
    extra = {}
    if tank:
        w = scene.wavemaker
        extra = {"paddle_distance": spec.center[0],
                 "paddle_hinge": w.hinge_height if w is not None and w.type == "flap" else None}
    if spec.shape == "polygon":

        hull = wetted_hull(spec, scene)
        if hull is None or (tank and not extra["paddle_distance"] > -hull[-1, 0]):
            return None
        return FloatingSection(hull, scene.water.depth, **common, **extra)
    if spec.shape == "circle":
        half = hydro["waterline"] / 2
        if tank and not extra["paddle_distance"] > half:
            return None
        return FloatingSection.circle(spec.radius, d - spec.radius, scene.water.depth, **common, **extra)
    if tank and not extra["paddle_distance"] > 0.5 * spec.size[0]:
        return None
    return FloatingBox(spec.size[0], d, scene.water.depth, modes=modes, **common, **extra)
