"""Clearances between a scene's solids: the paddle, the beach and the bodies' outlines, in metres."""
from __future__ import annotations

from typing import Optional

import numpy as np

from taichi_mps.geometry.outline import body_outline
from taichi_mps.geometry.polygon import convex_gap, counter_clockwise
from taichi_mps.scene.schema import Scene
from taichi_mps.theory.waves import paddle_motion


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

    wedge = _beach_wedge(scene)
    if wedge is None:
        return []
    return [(i, convex_gap(poly, wedge)) for i, poly in _outline_polygons(scene, outlines).items()]


def _beach_wedge(scene: Scene) -> Optional[np.ndarray]:
    """The beach's solid as a counter-clockwise polygon: the wedge under ``y = slope (x - start)`` in the
    tank; None without a beach."""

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

    polys = _outline_polygons(scene, outlines)
    keys = sorted(polys)
    return [(j, i, convex_gap(polys[i], polys[j])) for a, i in enumerate(keys) for j in keys[a + 1:]]


def _outline_polygons(scene: Scene, outlines: Optional[dict] = None) -> dict[int, np.ndarray]:
    """Each body's initial outline (``outlines``, else :func:`body_outline`) as a counter-clockwise array."""

    if outlines is None:
        outlines = {i: body_outline(b) for i, b in enumerate(scene.bodies)}
    return {i: counter_clockwise(np.asarray(o, dtype=float)) for i, o in sorted(outlines.items())}
