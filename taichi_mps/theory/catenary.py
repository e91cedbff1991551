"""Quasi-static elastic catenary mooring lines (``bodies[i].moorings[j].type: catenary``).

A line of unstretched length ``L``, submerged weight ``w`` a metre of line and axial stiffness ``EA`` (all
per metre of span, like the body's mass) hangs in equilibrium between its anchor and its fairlead at
every instant: no line inertia and no drag on it.  With ``H`` and ``V`` the horizontal and vertical
components of the tension at the fairlead, the fairlead's offset from the anchor is (Irvine, *Cable
Structures*, 1981; the form of Jonkman, *Dynamics Modeling and Loads Analysis of an Offshore Floating
Wind Turbine*, NREL/TP-500-41958, 2007, eqs. 2-1 and 2-2):

* the whole line suspended (the anchor's end pulled up, or a mid-water anchor):

  ``x = H/w [asinh(V/H) - asinh((V - wL)/H)] + H L / EA``,
  ``z = H/w [sqrt(1 + (V/H)^2) - sqrt(1 + ((V - wL)/H)^2)] + (V L - w L^2 / 2) / EA``;

* part of it on a frictionless seabed through the anchor (``0 < V < wL``: ``L - V/w`` of it lies there):

  ``x = L - V/w + H/w asinh(V/H) + H L / EA``,  ``z = H/w [sqrt(1 + (V/H)^2) - 1] + V^2 / (2 EA w)``;

* slack on the seabed (``x <= L - s``, ``s`` the hanging length that stretches to ``z`` under its own
  weight, ``s + w s^2 / (2 EA) = z``): no horizontal tension, ``V = w s``; a fairlead within ``1e-6 L``
  of straight above the anchor: no horizontal tension either, ``V`` from :func:`vertical_tension`.

:func:`fairlead_tension` solves the pair for ``(H, V)`` by Newton's method in ``(log H, V)`` (so ``H``
stays positive) from the guess of Peyrot and Goulois (1979) that MAP and FAST use (then from tensions a
decade apart along the chord where that fails).  The force on the body is ``(-H sign(x), -V)``: towards the anchor and
down.  Choices where the references leave it open: the seabed is horizontal, through the anchor, and
only where the line asks for one (``on_seabed``, by default an anchor on the tank's floor); a line is
never in compression; a fairlead below a seabed anchor has no solution and stops the run.
"""
from __future__ import annotations

import math
from typing import Optional

#: Newton stops when both spans are matched to this fraction of the line's length
SPAN_TOLERANCE = 1e-11


MAX_NEWTON_STEPS = 60


def _root_sum(v: float, h: float) -> float:
    """``v + sqrt(v^2 + h^2)`` without cancellation where ``v`` is large and negative."""
    r = math.hypot(v, h)
    return v + r if v >= 0.0 else h * h / (r - v)


def suspended_spans(H: float, V: float, length: float, weight: float, ea: float) -> tuple[float, float]:
    """(x, z) of the fairlead from the anchor for a line suspended over its whole length.  The differences
    of ``asinh`` and of the square roots are written so that they keep their digits when ``wL`` is
    small against the tension (a taut line)."""
    wl = weight * length
    va = V - wl                                   # the vertical tension at the anchor
    top, bottom = math.hypot(V, H), math.hypot(va, H)
    gap = wl * (V + va) / (top + bottom)          # top - bottom
    lower = _root_sum(va, H)
    x = H / weight * math.log1p((wl + gap) / lower) + H * length / ea
    z = gap / weight + (V * length - 0.5 * wl * length) / ea
    return x, z


def touchdown_spans(H: float, V: float, length: float, weight: float, ea: float) -> tuple[float, float]:
    """(x, z) of the fairlead from the anchor for a line with ``length - V / weight`` on the seabed."""
    x = length - V / weight + H / weight * math.asinh(V / H) + H * length / ea
    z = V * V / (weight * (math.hypot(V, H) + H)) + V * V / (2.0 * ea * weight)
    return x, z


def vertical_tension(z: float, length: float, weight: float, ea: float) -> float:
    """V of a line whose fairlead is straight above (or below, ``z < 0``) its anchor: at the upper end a
    taut line's ``EA (|z| - L) / L + wL / 2``, or, shorter than its length, folded in two legs of
    ``(L +- |z|) / 2`` (the upper end carrying ``w (L + |z|) / 2``, unstretched); a fairlead below its
    anchor carries ``wL`` less (negative: the line holds it up)."""
    taut = ea * (abs(z) / length - 1.0) + 0.5 * weight * length
    folded = 0.5 * weight * (length + abs(z))
    upper = taut if taut > folded else folded          # the tension at the upper end
    return upper if z >= 0.0 else weight * length - upper


def initial_guess(x: float, z: float, length: float, weight: float) -> tuple[float, float]:
    """Peyrot and Goulois's (H, V) for a start (as in MAP and FAST)."""
    chord = math.hypot(x, z)
    if x < 1e-9 * length:
        lam = 1e6
    elif chord >= length:
        lam = 0.2
    else:
        lam = math.sqrt(3.0 * ((length * length - z * z) / (x * x) - 1.0))
    H = max(abs(weight * x / (2.0 * lam)), 1e-6 * weight * length)
    V = 0.5 * weight * (z / math.tanh(lam) + length)
    return H, V


def taut_guess(x: float, z: float, length: float, weight: float, ea: float) -> Optional[tuple[float, float]]:
    """(H, V) of a straight line stretched from its length to the chord (with half its weight at the
    fairlead), where the chord is longer than the line; None otherwise."""
    chord = math.hypot(x, z)
    if chord <= length:
        return None
    tension = max(ea * (chord / length - 1.0), weight * length)
    return tension * x / chord, tension * z / chord + 0.5 * weight * length


def _newton(spans, x: float, z: float, length: float, weight: float, ea: float, H: float, V: float,
            bounds=None) -> Optional[tuple[float, float]]:
    """(H, V) with ``spans(H, V) = (x, z)``, or None where Newton's method does not get there."""
    scale = weight * length
    h = math.log(H)

    def residual(h, V):
        try:
            sx, sz = spans(math.exp(h), V, length, weight, ea)
        except (OverflowError, ValueError, ZeroDivisionError):
            return None
        return sx - x, sz - z

    r = residual(h, V)
    if r is None:
        return None
    for _ in range(MAX_NEWTON_STEPS):
        if max(abs(r[0]), abs(r[1])) <= SPAN_TOLERANCE * length:
            H = math.exp(h)
            if bounds is not None and not bounds(H, V):
                return None
            return H, V
        dh, dv = 1e-7, 1e-7 * max(abs(V), math.exp(h), scale)
        rh, rv = residual(h + dh, V), residual(h, V + dv)
        if rh is None or rv is None:
            return None
        a, b = (rh[0] - r[0]) / dh, (rv[0] - r[0]) / dv
        c, d = (rh[1] - r[1]) / dh, (rv[1] - r[1]) / dv
        det = a * d - b * c
        if det == 0.0 or not math.isfinite(det):
            return None
        step_h = (d * r[0] - b * r[1]) / det
        step_v = (a * r[1] - c * r[0]) / det
        step_h = max(-2.0, min(2.0, step_h))
        norm = math.hypot(*r)
        for _ in range(30):                    # halve the step until the residual falls
            trial = residual(h - step_h, V - step_v)
            if trial is not None and math.hypot(*trial) < norm:
                break
            step_h, step_v = 0.5 * step_h, 0.5 * step_v
        else:
            return None
        h, V, r = h - step_h, V - step_v, trial
    return None


def fairlead_tension(x: float, z: float, length: float, weight: float, ea: float,
                     on_seabed: bool) -> tuple[float, float]:
    """(H, V): the horizontal and vertical tension (N/m) at a fairlead ``x`` along and ``z`` above the
    anchor (``x`` may be negative: ``H`` is its size, the force's sense is the caller's; ``V > 0`` pulls
    the fairlead down).  Raises ArithmeticError where the line has no equilibrium or none is found."""
    x = abs(x)
    if on_seabed:
        if z < 0.0:
            raise ArithmeticError(f"the fairlead is {-z:.4g} m below the seabed anchor")
        hanging = 2.0 * z / (1.0 + math.sqrt(1.0 + 2.0 * weight * z / ea))   # s + w s^2 / (2 EA) = z
        if hanging <= length and x <= length - hanging:     # slack: on the seabed, hanging straight up
            return 0.0, weight * hanging
        if z <= 0.0:                                   # taut along the seabed
            return ea * (x / length - 1.0), 0.0
    if x <= 1e-6 * length:                             # straight above the anchor (H ~ V x / z: negligible)
        return 0.0, vertical_tension(z, length, weight, ea)
    guesses = [initial_guess(x, z, length, weight), taut_guess(x, z, length, weight, ea)]
    # where those fail (a line about as long as its chord and stiff: the tension changes fast there),
    # tensions a decade apart along the chord
    wl = weight * length
    guesses += [(wl * 10.0 ** k, wl * 10.0 ** k * z / x + 0.5 * wl) for k in range(-6, 10)]
    guesses = [g for g in guesses if g is not None and g[0] > 0.0]
    if on_seabed:
        for H, V in guesses:
            found = _newton(touchdown_spans, x, z, length, weight, ea, H, min(max(V, 1e-9 * weight * length),
                                                                            weight * length * (1 - 1e-12)),
                            bounds=lambda H, V: 0.0 < V < weight * length)
            if found is not None:
                return found
    for H, V in guesses:
        found = _newton(suspended_spans, x, z, length, weight, ea, H, V,
                        bounds=(lambda H, V: V >= weight * length) if on_seabed else None)
        if found is not None:
            return found
    raise ArithmeticError(f"no catenary found for a line of {length:g} m, {weight:g} N/m, EA {ea:g} N with its "
                          f"fairlead {x:.4g} m along and {z:.4g} m above the anchor")


def profile(x: float, z: float, length: float, weight: float, ea: float, on_seabed: bool, H: float, V: float,
            points: int = 24) -> list[tuple[float, float]]:
    """Points (along, above the anchor) of the hanging line from the anchor to the fairlead, for drawing:
    the catenary through the fairlead with its tension (H, V); ``x`` signed as the fairlead lies."""
    sense = 1.0 if x >= 0.0 else -1.0
    ax = abs(x)
    if H <= 0.0:                                       # slack on the seabed, or straight above the anchor
        return [(0.0, 0.0), (sense * ax, 0.0), (sense * ax, z)] if on_seabed else [(0.0, 0.0), (sense * ax, z)]
    out = []
    if on_seabed and V < weight * length:
        grounded = length - V / weight                 # the suspended part starts at the touchdown point
        out.append((0.0, 0.0))
    else:
        grounded = 0.0
    hanging = length - grounded
    for k in range(points + 1):
        # the line up to arc length s past the touchdown (or the anchor) is itself a suspended line of
        # length s whose upper end carries the vertical tension there
        s = hanging * k / points
        px, pz = suspended_spans(H, V - weight * (hanging - s), s, weight, ea)
        out.append((sense * (grounded * (1 + H / ea) + px), pz))
    return out


def line_stiffness(x: float, z: float, length: float, weight: float, ea: float, on_seabed: bool,
                   step: float = 1e-6) -> tuple[float, float]:
    """(dH/dx, dV/dz) of the line at the fairlead (central differences of :func:`fairlead_tension`): its
    horizontal and vertical stiffness, N/m per metre of span."""
    h = step * length
    kx = (fairlead_tension(x + h, z, length, weight, ea, on_seabed)[0]
          - fairlead_tension(x - h, z, length, weight, ea, on_seabed)[0]) / (2 * h)
    kz = (fairlead_tension(x, z + h, length, weight, ea, on_seabed)[1]
          - fairlead_tension(x, z - h, length, weight, ea, on_seabed)[1]) / (2 * h)
    return abs(kx), abs(kz)


def is_taut(x: float, z: float, length: float) -> bool:
    """The chord at least the line's unstretched length: the line pulls with its axial stiffness."""
    return math.hypot(x, z) >= length


#: the mooring's explicit update is kept well inside its stability limit: dt sqrt(k / m) below this
MOORING_STEP_LIMIT = 0.5


def mooring_step_number(dt: float, stiffness: float, mass: float) -> float:
    """``dt sqrt(k / m)``: the explicit mooring update's step against the line's own period, at most
    ``MOORING_STEP_LIMIT``."""
    return dt * math.sqrt(stiffness / mass)
