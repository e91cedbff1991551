"""Offscreen renderer: a Taichi kernel rasterises particles into an image field; no display, no GPU.

Fluid particles are anti-aliased discs one spacing across, coloured by ``speed``, ``pressure`` or
``vorticity`` with a fixed or automatic range (a viridis-like ramp; for the signed vorticity a diverging
blue-grey-red one over a range symmetric about zero, so zero is grey and the two senses of rotation
read alike); tank walls, piston, beach and bodies each
have their own colour, sponge layers are shaded in the background.  Overlays are drawn with Pillow (which
imageio already depends on): the time stamp, the colour bar, each body's outline and roll angle.  Frames are
PNG; the video is assembled with imageio's ffmpeg plugin (``animation.mp4``) and falls back to
``animation.gif``.  ``phases_image`` composes the paper's Fig. 8 and ``write_vtk`` writes ParaView files.
"""

import glob
import json
import math
import os
from pathlib import Path
from typing import Optional

import imageio.v2 as imageio
import numpy as np
import taichi as ti
from PIL import Image, ImageDraw, ImageFont

from taichi_mps.geometry.lattice import FLUID, boundary_layers
from taichi_mps.geometry.outline import body_outline, rotation
from taichi_mps.setup.particles import piston_reach
from taichi_mps.theory.catenary import fairlead_tension, profile
from taichi_mps.theory.sloshing import TankMotionHistory

# a perceptual blue-green-yellow ramp (viridis control points), interpolated in the kernel
_RAMP = np.array([[0.267, 0.005, 0.329], [0.230, 0.322, 0.546], [0.128, 0.567, 0.551],
                  [0.369, 0.789, 0.383], [0.993, 0.906, 0.144]], dtype=np.float32)


# a diverging blue-grey-red ramp (Moreland's cool-warm control points) for signed quantities
_DIVERGING = np.array([[0.230, 0.299, 0.754], [0.552, 0.690, 0.996], [0.865, 0.865, 0.865],
                       [0.958, 0.604, 0.484], [0.706, 0.016, 0.150]], dtype=np.float32)


#: quantities of either sign: coloured with _DIVERGING over a range symmetric about zero
SIGNED_QUANTITIES = ("vorticity",)


BACKGROUND = (1.0, 1.0, 1.0)


SPONGE_BACKGROUND = (0.90, 0.93, 0.97)


WALL_COLOUR = (0.45, 0.45, 0.45)


#: mooring lines, drawn over the particles (8-bit RGB, for Pillow)
MOORING_COLOUR = (150, 40, 40)


#: colours of the render materials 1-4 of :func:`taichi_mps.scene.material`
MATERIAL_COLOURS = np.array([WALL_COLOUR, (0.30, 0.36, 0.58), (0.78, 0.67, 0.45), (0.82, 0.42, 0.16)], np.float32)


@ti.data_oriented
class Renderer:
    """Rasterises up to ``capacity`` particles into a ``width`` x ``height`` RGB image.

    ``view`` is ``(x0, y0, x1, y1)`` in metres; the image keeps the view's aspect ratio."""

    def __init__(self, capacity: int, view: tuple, width: int, spacing: float, sponges=()):
        x0, y0, x1, y1 = view
        self.view = view
        self.width = int(width)
        self.height = max(1, int(round(self.width * (y1 - y0) / (x1 - x0))))
        self.scale = self.width / (x1 - x0)                 # pixels per metre
        self.radius_px = max(0.75, 0.5 * spacing * self.scale)
        self.capacity = capacity
        self.image = ti.Vector.field(3, ti.f32, (self.width, self.height))
        # row 0 at the top, as a PNG's; 32-bit, made bytes in numpy: Taichi 1.7.4's SPIR-V backend
        # (--arch vulkan) refuses 8-bit fields (taichi-dev/taichi#8758)
        self.pixels = ti.field(ti.i32, (self.height, self.width, 3))
        self.position = ti.Vector.field(2, ti.f32, capacity)
        self.value = ti.field(ti.f32, capacity)
        self.kind = ti.field(ti.i32, capacity)
        self.ramp = ti.Vector.field(3, ti.f32, _RAMP.shape[0])
        self.radius_px = float(self.radius_px)
        self.ramp.from_numpy(_RAMP)
        self._ramp_now = _RAMP
        self.materials = ti.Vector.field(3, ti.f32, len(MATERIAL_COLOURS))
        self.materials.from_numpy(MATERIAL_COLOURS)
        self.x0, self.y0 = float(x0), float(y0)
        # sponge layers as pixel columns [lo, hi) (at most two: one per side)
        cols = [(int(round((a - x0) * self.scale)), int(round((b - x0) * self.scale))) for a, b in sponges][:2]
        cols += [(0, 0)] * (2 - len(cols))
        self.sponge_columns = cols

    def to_pixel(self, x: float, y: float) -> tuple[float, float]:
        """Metres -> image coordinates (column, row from the top), as Pillow draws."""
        return (x - self.x0) * self.scale, self.height - (y - self.y0) * self.scale

    @ti.func
    def colour_of(self, t):
        t = ti.min(1.0, ti.max(0.0, t)) * (_RAMP.shape[0] - 1)
        k = ti.min(int(t), _RAMP.shape[0] - 2)
        f = ti.cast(t - k, ti.f32)
        return self.ramp[k] * (ti.f32(1.0) - f) + self.ramp[k + 1] * f

    @ti.kernel
    def clear(self, a0: ti.i32, b0: ti.i32, a1: ti.i32, b1: ti.i32):
        for i, j in self.image:
            c = ti.Vector(BACKGROUND, dt=ti.f32)
            if (a0 <= i < b0) or (a1 <= i < b1):
                c = ti.Vector(SPONGE_BACKGROUND, dt=ti.f32)
            self.image[i, j] = c

    @ti.kernel
    def to_pixels(self):
        for i, j in self.image:
            for c in ti.static(range(3)):
                v = ti.min(1.0, ti.max(0.0, self.image[i, j][c]))
                self.pixels[self.height - 1 - j, i, c] = ti.cast(v * 255.0 + 0.5, ti.i32)

    @ti.kernel
    def splat(self, count: ti.i32, lo: ti.f32, hi: ti.f32):
        """Anti-aliased discs: coverage = clamp(radius + 1/2 - distance, 0, 1) per pixel centre.

        Serial over particles (later particles over earlier ones); each disc is a few pixels."""
        span = ti.max(hi - lo, 1e-12)
        ti.loop_config(serialize=True)
        for p in range(count):
            m = self.kind[p]
            c = self.materials[ti.max(0, ti.min(m - 1, MATERIAL_COLOURS.shape[0] - 1))]
            if m == FLUID:
                c = self.colour_of((self.value[p] - lo) / span)
            px = (self.position[p][0] - self.x0) * self.scale
            py = (self.position[p][1] - self.y0) * self.scale
            r = self.radius_px
            for i in range(int(ti.floor(px - r - 1)), int(ti.ceil(px + r + 1)) + 1):
                for j in range(int(ti.floor(py - r - 1)), int(ti.ceil(py + r + 1)) + 1):
                    if 0 <= i < self.width and 0 <= j < self.height:
                        d = ti.sqrt((i + 0.5 - px) ** 2 + (j + 0.5 - py) ** 2)
                        a = ti.cast(ti.min(1.0, ti.max(0.0, r + 0.5 - d)), ti.f32)
                        if a > 0.0:
                            self.image[i, j] = self.image[i, j] * (ti.f32(1.0) - a) + c * a

    def use_ramp(self, ramp: np.ndarray):
        """The colour ramp of the fluid's values from now on (``_RAMP`` or ``_DIVERGING``)."""
        if ramp is not self._ramp_now:
            self.ramp.from_numpy(ramp)
            self._ramp_now = ramp

    def draw(self, position: np.ndarray, value: np.ndarray, kind: np.ndarray, lo: float, hi: float) -> np.ndarray:
        """Render and return an (height, width, 3) uint8 array, image row 0 at the top.  ``kind`` is the
        render material (0 fluid, 1 tank, 2 piston, 3 beach, 4 body; a FLUID/WALL kind array works too)."""
        n = min(len(position), self.capacity)
        pos = np.zeros((self.capacity, 2), np.float32)
        pos[:n] = position[:n]
        val = np.zeros(self.capacity, np.float32)
        val[:n] = value[:n]
        kd = np.zeros(self.capacity, np.int32)
        kd[:n] = kind[:n]
        self.position.from_numpy(pos)
        self.value.from_numpy(val)
        self.kind.from_numpy(kd)
        (a0, b0), (a1, b1) = self.sponge_columns
        self.clear(a0, b0, a1, b1)
        self.splat(n, lo, hi)
        self.to_pixels()
        return self.pixels.to_numpy().astype(np.uint8)


COLOUR_QUANTITIES = ("speed", "pressure", "vorticity")


UNITS = {"speed": "m/s", "pressure": "Pa", "vorticity": "1/s"}


def quantity(snapshot: dict, colour_by: str) -> np.ndarray:
    if colour_by == "speed":
        return np.linalg.norm(snapshot["velocity"], axis=1)
    if colour_by == "pressure":
        return snapshot["pressure"]
    if colour_by == "vorticity":
        return vorticity(snapshot)
    raise ValueError(f"colour_by must be one of {', '.join(COLOUR_QUANTITIES)}, not {colour_by!r}")


def vorticity(snapshot: dict, radius_spacings: float = 2.1) -> np.ndarray:
    """A vorticity-like measure at fluid particles: the curl of a least-squares linear fit of the
    velocity over fluid neighbours within ``radius_spacings`` spacings (only at output time; cell sort)."""
    pos = np.asarray(snapshot["position"], float)
    vel = np.asarray(snapshot["velocity"], float)
    kind = np.asarray(snapshot.get("material", snapshot["kind"]))
    out = np.zeros(len(pos))
    fl = np.flatnonzero(kind == FLUID)
    if fl.size < 3:
        return out
    p, v = pos[fl], vel[fl]
    h = snapshot.get("spacing")
    h = float(h) if h is not None else float(np.sqrt((np.ptp(p[:, 0]) * np.ptp(p[:, 1])) / max(fl.size, 1)))
    r = radius_spacings * h
    cell = np.floor(p / r).astype(np.int64)
    key = cell[:, 0] * 1_000_003 + cell[:, 1]
    order = np.argsort(key)
    skey = key[order]
    A = np.zeros((fl.size, 2, 2))
    B = np.zeros((fl.size, 2, 2))
    for ox in (-1, 0, 1):
        for oy in (-1, 0, 1):
            target = (cell[:, 0] + ox) * 1_000_003 + cell[:, 1] + oy
            lo = np.searchsorted(skey, target, "left")
            hi = np.searchsorted(skey, target, "right")
            width = hi - lo
            for k in range(int(width.max()) if width.size else 0):
                has = width > k
                i = np.flatnonzero(has)
                j = order[lo[has] + k]
                dx = p[j] - p[i]
                dist = np.linalg.norm(dx, axis=1)
                ok = (dist > 0) & (dist < r)
                i, j, dx = i[ok], j[ok], dx[ok]
                w = (1 - dist[ok] / r)[:, None, None]
                dv = v[j] - v[i]
                np.add.at(A, i, w * dx[:, :, None] * dx[:, None, :])
                np.add.at(B, i, w * dx[:, :, None] * dv[:, None, :])
    det = A[:, 0, 0] * A[:, 1, 1] - A[:, 0, 1] * A[:, 1, 0]
    good = det > 1e-12 * h ** 4
    G = np.zeros_like(B)            # G[i] = A^-1 B: rows d/dx, d/dy of (u, v)
    G[good] = np.linalg.solve(A[good], B[good])
    out[fl] = G[:, 0, 1] - G[:, 1, 0]          # dv/dx - du/dy
    return out


def body_outlines(scene, body_states: np.ndarray) -> list[tuple[str, list, str]]:
    """(name, outline points in metres, label) of each body at the saved states (x, y, theta of G): the
    label is its roll in degrees where it can roll (free, prescribed or heeled at the start), else its
    heave and surge from the start in millimetres where it moves, else "held"."""

    out = []
    if body_states is None:
        return out
    for spec, (x, y, th) in zip(scene.bodies, np.asarray(body_states).reshape(-1, 3)):
        moves = set(spec.free) | ({spec.motion.dof} if spec.motion is not None else set())
        x0, y0 = spec.gravity_centre
        if "roll" in moves or spec.initial_roll_deg != 0.0:
            label = f"roll {float(np.degrees(th)):+6.2f} deg"
        elif moves:
            label = ", ".join(f"{dof} {1000 * d:+6.1f} mm" for dof, d in (("heave", y - y0), ("surge", x - x0))
                              if dof in moves)
        else:
            label = "held"
        out.append((spec.name, body_outline(spec, float(x), float(y), float(th)), label))
    return out


def mooring_segments(scene, body_states: np.ndarray) -> list[tuple[tuple, ...]]:
    """The points in metres of every mooring line at the saved body states (x, y, theta of G), from its
    anchor to its fairlead (the fairlead, given in the body's upright pose, turned with the body about
    G): a spring's two, a catenary's hanging shape (:func:`taichi_mps.catenary.profile`) in 25 or 26."""

    out = []
    if body_states is None:
        return out
    for spec, (x, y, th) in zip(scene.bodies, np.asarray(body_states).reshape(-1, 3)):
        turn = rotation(float(th))
        for line in spec.moorings:
            fx, fy = np.array([x, y]) + turn @ (np.array(line.fairlead) - spec.gravity_centre)
            ax, ay = line.anchor
            if line.type != "catenary":
                out.append((tuple(line.anchor), (float(fx), float(fy))))
                continue
            args = (fx - ax, fy - ay, line.length, line.weight, line.axial_stiffness, line.seabed)
            try:
                H, V = fairlead_tension(*args)
            except ArithmeticError:                 # no equilibrium (the run stopped on it): the chord
                out.append((tuple(line.anchor), (float(fx), float(fy))))
                continue
            out.append(tuple((ax + px, ay + pz) for px, pz in profile(*args, H, V)))
    return out


def ramp_for(colour_by: str) -> np.ndarray:
    return _DIVERGING if colour_by in SIGNED_QUANTITIES else _RAMP


#: the legend's entries: a material's name and its render material (:func:`taichi_mps.geometry.lattice.material`)
LEGEND = (("wall", 1), ("paddle", 2), ("beach", 3), ("body", 4))


def annotate(rgb: np.ndarray, time: float, colour_by: str, lo: float, hi: float, renderer=None,
             outlines=(), moorings=(), caption: str = "", inner: tuple = (0, None), materials=()) -> np.ndarray:
    """Time stamp, colour bar with ticks, a legend of the solids present and, with ``renderer`` given,
    each body's outline and its label (Pillow; ``outlines`` as :func:`body_outlines` gives them, or with the
    roll in degrees for the label) and each mooring line from its anchor to its fairlead (``moorings`` as
    :func:`mooring_segments` gives them: a spring straight, slack or not, a catenary as it hangs);
    ``caption`` follows the time stamp.  ``inner``: the pixel columns of the tank's inner faces, which the
    text keeps clear of; ``materials``: the render materials present, for the legend."""

    img = Image.fromarray(rgb)
    draw = ImageDraw.Draw(img)
    size = max(10, rgb.shape[1] // 60)
    font = ImageFont.load_default(size=size)
    left = inner[0] + size // 2
    right = (inner[1] if inner[1] is not None else rgb.shape[1]) - size // 2
    draw.text((left, size // 2), f"t = {time:7.3f} s" + (f"   {caption}" if caption else ""), fill=(0, 0, 0),
              font=font)
    if renderer is not None:
        for points in moorings:
            draw.line([renderer.to_pixel(*p) for p in points], fill=MOORING_COLOUR, width=max(1, size // 10))
        for k, (name, corners, label) in enumerate(outlines):
            pts = [renderer.to_pixel(x, y) for x, y in corners]
            draw.line(pts + [pts[0]], fill=(20, 20, 20), width=max(1, size // 8))
            if not isinstance(label, str):               # a roll in degrees, as callers passed before
                label = f"roll {label:+6.2f} deg"
            draw.text((left, size // 2 + (k + 1) * int(1.3 * size)), f"{name}: {label}",
                      fill=(0, 0, 0), font=font)
    unit = UNITS.get(colour_by, "")
    title = f"{colour_by} ({unit})" if unit else colour_by
    bar_w, bar_h = max(60, rgb.shape[1] // 5), max(6, size // 2)
    ticks = [f"{v:.3g}" for v in (lo, 0.5 * (lo + hi), hi)]
    block = max(bar_w + int(draw.textlength(ticks[-1], font=font)) // 2, int(draw.textlength(title, font=font)))
    x0, y0 = max(0, right - block), size // 2
    draw.text((x0, y0), title, fill=(0, 0, 0), font=font)
    y0 += int(1.2 * size)
    ramp = ramp_for(colour_by)
    for k in range(bar_w):
        t = k / (bar_w - 1) * (len(ramp) - 1)
        i = min(int(t), len(ramp) - 2)
        c = ramp[i] * (1 - (t - i)) + ramp[i + 1] * (t - i)
        draw.line([(x0 + k, y0), (x0 + k, y0 + bar_h)], fill=tuple(int(255 * v) for v in c))
    for f, text in zip((0.0, 0.5, 1.0), ticks):
        x = x0 + int(f * (bar_w - 1))
        draw.line([(x, y0 + bar_h), (x, y0 + bar_h + max(2, size // 4))], fill=(0, 0, 0))
        w = draw.textlength(text, font=font)
        draw.text((min(max(x0, x - w / 2), right - w), y0 + bar_h + max(2, size // 4) + 1), text, fill=(0, 0, 0),
                  font=font)
    # the legend: one row under the time stamp and the bodies' labels
    legend = [(name, m) for name, m in LEGEND if m in set(int(v) for v in materials)]
    x, y = left, size // 2 + (len(outlines) + 1) * int(1.3 * size)
    for name, m in legend:
        colour = tuple(int(255 * v) for v in MATERIAL_COLOURS[m - 1])
        draw.rectangle([x, y + size // 4, x + size // 2, y + 3 * size // 4], fill=colour, outline=(0, 0, 0))
        draw.text((x + 0.8 * size, y), name, fill=(0, 0, 0), font=font)
        x += 0.8 * size + draw.textlength(name, font=font) + size
    return np.asarray(img)


def default_view(scene, layers: int) -> tuple:
    """The tank and its walls, and on the left as far as a piston retreats (half its stroke)."""

    dp = scene.spacing
    m = (layers + 0.5) * dp
    return (-m - piston_reach(scene) * dp, -m, scene.tank.length + m, scene.tank.height + 0.5 * dp)


def sponge_spans(scene) -> list[tuple[float, float]]:
    L = scene.tank.length
    return [((0.0, sp.length) if sp.side == "left" else (L - sp.length, L)) for sp in scene.sponges if sp.strength > 0]


def renderer_for(scene, capacity: int, width: Optional[int] = None, view: Optional[tuple] = None) -> "Renderer":
    """A renderer of the whole tank and its walls (or of ``view``) at ``width`` (default: the scene's)."""

    view = view or default_view(scene, boundary_layers(scene.discretisation.re_ratio))
    return Renderer(capacity, view, width or scene.output.frames.width, scene.spacing, sponge_spans(scene))


def render_state(renderer, scene, state: dict, time: float, colour_by: str = "speed",
                 fixed_range: Optional[tuple] = None, ranges: Optional[dict] = None) -> np.ndarray:
    """One annotated frame of a state or snapshot (material colours, body outlines).  ``ranges``: the
    colour ranges of the frames drawn before, per quantity; the frame's range is widened to theirs (and
    kept there), so the colours of one run's video do not pulse from frame to frame."""
    state = dict(state)
    state.setdefault("spacing", scene.spacing)
    v = quantity(state, colour_by)
    material = state.get("material")
    if material is None:
        material = np.where(np.asarray(state["kind"]) == FLUID, 0, 1)
    lo, hi = colour_range(v, material, fixed_range, symmetric=colour_by in SIGNED_QUANTITIES)
    if ranges is not None and fixed_range is None:
        seen = ranges.get(colour_by)
        if seen is not None:
            lo, hi = min(lo, seen[0]), max(hi, seen[1])
        ranges[colour_by] = (lo, hi)
    renderer.use_ramp(ramp_for(colour_by))
    rgb = renderer.draw(state["position"], v, np.asarray(material), lo, hi)
    bodies = state.get("bodies")
    inner = (renderer.to_pixel(0.0, 0.0)[0], renderer.to_pixel(scene.tank.length, 0.0)[0])
    return annotate(rgb, time, colour_by, lo, hi, renderer, body_outlines(scene, bodies), mooring_segments(scene, bodies),
                    tank_caption(scene, time), inner=inner, materials=np.unique(np.asarray(material)))


def tank_caption(scene, time: float) -> str:
    """A moving tank's pose at ``time`` for the time stamp (frames are drawn in the tank's frame)."""
    if scene.tank.motion is None:
        return ""

    x, theta = TankMotionHistory(scene).pose(time)
    if scene.tank.motion.type == "sway":
        return f"tank sway {x * 1000:+7.2f} mm (drawn in the tank's frame)"
    return f"tank roll {math.degrees(theta):+6.2f} deg (drawn in the tank's frame)"


def save_png(path: Path, rgb: np.ndarray):
    """Write then rename; fast zlib level (frames are many and large)."""

    tmp = Path(path).with_name(Path(path).stem + ".tmp.png")
    Image.fromarray(rgb).save(tmp, format="PNG", compress_level=1)
    os.replace(tmp, path)


def write_video(run_dir: Path, fps: float) -> Optional[Path]:
    """Assemble frames/frame_*.png into animation.mp4 (ffmpeg) or animation.gif; returns the path."""

    frames = sorted(glob.glob(str(Path(run_dir) / "frames" / "frame_*.png")))
    if not frames:
        return None
    fps = max(1.0, min(60.0, fps))
    mp4 = Path(run_dir) / "animation.mp4"

    def even(img):   # H.264 in yuv420p needs even sides: pad one background row / column
        h, w = img.shape[:2]
        return np.pad(img, ((0, h % 2), (0, w % 2), (0, 0)), constant_values=255)

    try:
        with imageio.get_writer(mp4, fps=fps, codec="libx264", quality=7, macro_block_size=1,
                                ffmpeg_log_level="error") as w:
            for f in frames:
                w.append_data(even(imageio.imread(f)[..., :3]))
        return mp4
    except Exception:
        if mp4.exists():
            mp4.unlink()
        gif = Path(run_dir) / "animation.gif"
        with imageio.get_writer(gif, mode="I", duration=1.0 / fps) as w:
            for f in frames:
                w.append_data(imageio.imread(f))
        return gif


def save_snapshot(path: Path, state: dict, time: float):
    """Compact particle state for re-rendering: float32 positions/velocities/pressure, int8 kind."""
    tmp = Path(path).with_name(Path(path).stem + ".tmp.npz")
    extra = {}
    if "material" in state:
        extra["material"] = np.asarray(state["material"]).astype(np.int8)
    if "bodies" in state:
        extra["bodies"] = np.asarray(state["bodies"], np.float64)
    if "number_density" in state:
        extra["number_density"] = np.asarray(state["number_density"]).astype(np.float32)
    with open(tmp, "wb") as f:
        np.savez_compressed(f, time=np.float64(time), position=state["position"].astype(np.float32),
                            velocity=state["velocity"].astype(np.float32),
                            pressure=state["pressure"].astype(np.float32), kind=state["kind"].astype(np.int8), **extra)
    os.replace(tmp, path)


def load_snapshot(path: Path) -> dict:
    with np.load(path) as d:
        return {k: d[k] for k in d.files}


def colour_range(values: np.ndarray, kind: np.ndarray, fixed: Optional[tuple], symmetric: bool = False) -> tuple:
    """``fixed``, else the fluid's 0.5-99.5 percentiles (the low end at most 0); ``symmetric``: -m..m with
    ``m`` the larger magnitude of the two (a signed quantity, zero in the middle of the ramp)."""
    if fixed is not None:
        return float(fixed[0]), float(fixed[1])
    v = values[kind == FLUID]
    if v.size == 0:
        return (-1.0, 1.0) if symmetric else (0.0, 1.0)
    if symmetric:
        m = float(max(abs(np.percentile(v, 0.5)), abs(np.percentile(v, 99.5))))
        return (-m, m) if m > 0 else (-1.0, 1.0)
    hi = float(np.percentile(v, 99.5))
    lo = float(min(0.0, np.percentile(v, 0.5)))
    return lo, hi if hi > lo else lo + 1.0


def render_run(run_dir: Path, scene, colour_by: str = "speed", width: Optional[int] = None,
               fixed_range: Optional[tuple] = None) -> dict:
    """Re-render frames and the video of a run directory from its snapshots."""
    run_dir = Path(run_dir)
    snaps = sorted(glob.glob(str(run_dir / "snapshots" / "snapshot_*.npz")))
    if not snaps:
        raise FileNotFoundError(f"no snapshots in {run_dir / 'snapshots'}")
    counts = {}
    for path in snaps:
        with np.load(path) as d:
            counts.setdefault(int(d["kind"].size), []).append(Path(path).name)
    if len(counts) > 1:
        parts = "; ".join(f"{n} particles in {len(names)} ({names[0]} ...)" for n, names in sorted(counts.items()))
        raise ValueError(f"the snapshots are of different runs ({parts}): render one run's directory")
    renderer = renderer_for(scene, len(load_snapshot(snaps[0])["kind"]), width)
    (run_dir / "frames").mkdir(exist_ok=True)
    for old in glob.glob(str(run_dir / "frames" / "frame_*.png")):
        os.remove(old)
    ranges: dict = {}                        # widened frame by frame, as the run drew them: the same frames
    for k, path in enumerate(snaps):
        s = load_snapshot(path)
        save_png(run_dir / "frames" / f"frame_{k:05d}.png", render_state(renderer, scene, s, float(s["time"]),
                                                                          colour_by, fixed_range, ranges))
    video = write_video(run_dir, 1.0 / scene.output.frames.interval)
    return {"frames": len(snaps), "video": str(video) if video else None}


def _snapshot_times(snaps: list[str]) -> np.ndarray:
    out = []
    for path in snaps:
        with np.load(path) as d:
            out.append(float(d["time"]))
    return np.array(out)


def phases_image(run_dir: Path, scene, period: Optional[float] = None, t0: Optional[float] = None,
                 body: Optional[str] = None, colour_by: str = "pressure", width: int = 640,
                 half_width: Optional[float] = None) -> Path:
    """The paper's Fig. 8: the free surface and body at t0, t0 + T/4, T/2, 3T/4 and T, one panel each,
    zoomed on the body, stacked into ``phases.png``.  ``T`` defaults to the wave period; ``t0`` to the
    roll up-crossing found by ``analyze`` (``analysis.json``), else the last whole period of the record.
    Each panel is the snapshot nearest its instant (its own time is stamped on it)."""


    run_dir = Path(run_dir)
    snaps = sorted(glob.glob(str(run_dir / "snapshots" / "snapshot_*.npz")))
    if not snaps:
        raise FileNotFoundError(f"no snapshots in {run_dir / 'snapshots'}")
    times = _snapshot_times(snaps)
    if period is None:
        period = scene.wavemaker.period if scene.wavemaker is not None else None
    if period is None:
        raise ValueError("no wave period (no regular wave-maker): give --period")
    spec = None
    if scene.bodies:
        spec = next((b for b in scene.bodies if b.name == body), scene.bodies[0]) if body else scene.bodies[0]
    if t0 is None:
        analysis = run_dir / "analysis.json"
        if analysis.is_file() and spec is not None:
            t0 = json.loads(analysis.read_text()).get("bodies", {}).get(spec.name, {}).get("one_period_start")
        if t0 is None:
            t0 = max(times[0], times[-1] - period)
    # the view: the body (or the tank's middle) with room for the waves around it
    depth = scene.water.depth if scene.water.depth is not None else 0.5 * scene.tank.height
    if spec is not None:
        cx, size = spec.gravity_centre[0], max(spec.extent)
    else:
        cx, size = 0.5 * scene.tank.length, 0.2 * scene.tank.length
    hw = half_width or max(2.0 * size, 0.3)
    view = (cx - hw, depth - 0.45 * hw, cx + hw, depth + 0.35 * hw)
    renderer = renderer_for(scene, len(load_snapshot(snaps[0])["kind"]), width, view)
    panels = []
    fixed = None
    for q in range(5):
        k = int(np.argmin(np.abs(times - (t0 + q * period / 4))))
        s = load_snapshot(snaps[k])
        if fixed is None:       # one colour range for the five panels: the first panel's particles in view
            s.setdefault("spacing", scene.spacing)
            material = np.array(s.get("material", np.where(s["kind"] == FLUID, 0, 1)))
            p = s["position"]
            inside = (p[:, 0] > view[0]) & (p[:, 0] < view[2]) & (p[:, 1] > view[1]) & (p[:, 1] < view[3])
            fixed = colour_range(quantity(s, colour_by), np.where(inside, material, -1), None,
                                 symmetric=colour_by in SIGNED_QUANTITIES)
        panels.append(render_state(renderer, scene, s, float(s["time"]), colour_by, fixed))
    gap = 6
    h, w = panels[0].shape[:2]
    canvas = np.full((5 * h + 4 * gap, w, 3), 255, np.uint8)
    for q, p in enumerate(panels):
        canvas[q * (h + gap):q * (h + gap) + h] = p
    out = run_dir / "phases.png"
    tmp = out.with_name("phases.tmp.png")
    Image.fromarray(canvas).save(tmp)
    os.replace(tmp, out)
    return out


def write_vtk(run_dir: Path, scene=None) -> list[Path]:
    """Every snapshot as ParaView unstructured points ``vtk/particles_NNNNN.vtu`` (meshio), with point data
    pressure, velocity, kind, material and number density; numbered files open as one time series."""
    try:
        import meshio  # noqa: PLC0415
    except ImportError as exc:
        raise ImportError("VTK output needs meshio: pip install 'taichi_mps[vtk]'") from exc
    run_dir = Path(run_dir)
    snaps = sorted(glob.glob(str(run_dir / "snapshots" / "snapshot_*.npz")))
    if not snaps:
        raise FileNotFoundError(f"no snapshots in {run_dir / 'snapshots'}")
    (run_dir / "vtk").mkdir(exist_ok=True)
    out = []
    for path in snaps:
        s = load_snapshot(path)
        n = len(s["kind"])
        points = np.column_stack([s["position"].astype(np.float64), np.zeros(n)])
        velocity = np.column_stack([s["velocity"].astype(np.float64), np.zeros(n)])
        data = {"pressure": s["pressure"].astype(np.float64), "velocity": velocity,
                "kind": s["kind"].astype(np.int32), "time": np.full(n, float(s["time"]))}
        if "material" in s:
            data["material"] = s["material"].astype(np.int32)
        if "number_density" in s:
            data["number_density"] = s["number_density"].astype(np.float64)
        mesh = meshio.Mesh(points, [("vertex", np.arange(n).reshape(-1, 1))], point_data=data)
        target = run_dir / "vtk" / (Path(path).stem.replace("snapshot", "particles") + ".vtu")
        tmp = target.with_name(target.stem + ".tmp.vtu")
        meshio.write(tmp, mesh, file_format="vtu")
        os.replace(tmp, target)
        out.append(target)
    return out
