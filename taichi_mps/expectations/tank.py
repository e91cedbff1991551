"""Linear sloshing theory for a scene's moving tank (:mod:`taichi_mps.theory.sloshing` with its numbers)."""
from __future__ import annotations

import math
from typing import Optional

from taichi_mps.theory.sloshing import reference_point, roll_response, sway_response


def linear_response(scene, at: Optional[float] = None) -> Optional[dict]:
    """Linear theory for a scene's moving tank (``sway_response`` or ``roll_response``, the elevation at
    ``at``), or None where it does not apply (water given as blocks)."""
    m = scene.tank.motion
    if m is None or scene.water.depth is None:
        return None
    L, h, g, rho = scene.tank.length, scene.water.depth, scene.physics.gravity, scene.physics.density
    if m.type == "sway":
        return sway_response(L, h, m.amplitude, m.period, g, rho, at=at)
    axis = reference_point(scene)
    return roll_response(L, h, axis[1], math.radians(m.amplitude), m.period, g, rho, at=at, axis_x=axis[0])


