"""Offscreen renderer: a Taichi kernel rasterises particles into an image field; no display, no GPU.

Fluid particles are anti-aliased discs one spacing across, coloured by ``speed`` or ``pressure`` with a
fixed or automatic range (viridis-like ramp); walls and dummies are drawn in grey.  Text (time stamp,
colour-bar labels) is added with Pillow, which imageio already depends on.  Frames are PNG; the video is
assembled with imageio's ffmpeg plugin (``animation.mp4``) and falls back to ``animation.gif``.
"""

import glob
import os
from pathlib import Path
from typing import Optional

import numpy as np
import taichi as ti

from .scene import FLUID

# a perceptual blue-green-yellow ramp (viridis control points), interpolated in the kernel
_RAMP = np.array([[0.267, 0.005, 0.329], [0.230, 0.322, 0.546], [0.128, 0.567, 0.551],
                  [0.369, 0.789, 0.383], [0.993, 0.906, 0.144]], dtype=np.float32)
BACKGROUND = (1.0, 1.0, 1.0)
WALL_COLOUR = (0.45, 0.45, 0.45)


@ti.data_oriented
class Renderer:
    """Rasterises up to ``capacity`` particles into a ``width`` x ``height`` RGB image.

    ``view`` is ``(x0, y0, x1, y1)`` in metres; the image keeps the view's aspect ratio."""

    def __init__(self, capacity: int, view: tuple, width: int, spacing: float):
        x0, y0, x1, y1 = view
        self.view = view
        self.width = int(width)
        self.height = max(1, int(round(self.width * (y1 - y0) / (x1 - x0))))
        self.scale = self.width / (x1 - x0)                 # pixels per metre
        self.radius_px = max(0.75, 0.5 * spacing * self.scale)
        self.capacity = capacity
        self.image = ti.Vector.field(3, ti.f32, (self.width, self.height))
        self.pixels = ti.field(ti.u8, (self.height, self.width, 3))   # row 0 at the top, ready for PNG
        self.position = ti.Vector.field(2, ti.f32, capacity)
        self.value = ti.field(ti.f32, capacity)
        self.kind = ti.field(ti.i32, capacity)
        self.ramp = ti.Vector.field(3, ti.f32, _RAMP.shape[0])
        self.radius_px = float(self.radius_px)
        self.ramp.from_numpy(_RAMP)
        self.x0, self.y0 = float(x0), float(y0)

    @ti.func
    def colour_of(self, t):
        t = ti.min(1.0, ti.max(0.0, t)) * (_RAMP.shape[0] - 1)
        k = ti.min(int(t), _RAMP.shape[0] - 2)
        f = ti.cast(t - k, ti.f32)
        return self.ramp[k] * (ti.f32(1.0) - f) + self.ramp[k + 1] * f

    @ti.kernel
    def clear(self):
        for i, j in self.image:
            self.image[i, j] = ti.Vector(BACKGROUND, dt=ti.f32)

    @ti.kernel
    def to_pixels(self):
        for i, j in self.image:
            for c in ti.static(range(3)):
                v = ti.min(1.0, ti.max(0.0, self.image[i, j][c]))
                self.pixels[self.height - 1 - j, i, c] = ti.cast(v * 255.0 + 0.5, ti.u8)

    @ti.kernel
    def splat(self, count: ti.i32, lo: ti.f32, hi: ti.f32):
        """Anti-aliased discs: coverage = clamp(radius + 1/2 - distance, 0, 1) per pixel centre.

        Serial over particles (later particles over earlier ones); each disc is a few pixels."""
        span = ti.max(hi - lo, 1e-12)
        ti.loop_config(serialize=True)
        for p in range(count):
            c = ti.Vector(WALL_COLOUR, dt=ti.f32)
            if self.kind[p] == FLUID:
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

    def draw(self, position: np.ndarray, value: np.ndarray, kind: np.ndarray, lo: float, hi: float) -> np.ndarray:
        """Render and return an (height, width, 3) uint8 array, image row 0 at the top."""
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
        self.clear()
        self.splat(n, lo, hi)
        self.to_pixels()
        return self.pixels.to_numpy()


def quantity(snapshot: dict, colour_by: str) -> np.ndarray:
    if colour_by == "speed":
        return np.linalg.norm(snapshot["velocity"], axis=1)
    if colour_by == "pressure":
        return snapshot["pressure"]
    raise ValueError(f"colour_by must be 'speed' or 'pressure', not {colour_by!r}")


def annotate(rgb: np.ndarray, time: float, colour_by: str, lo: float, hi: float) -> np.ndarray:
    """Time stamp and colour bar (Pillow)."""
    from PIL import Image, ImageDraw, ImageFont

    img = Image.fromarray(rgb)
    draw = ImageDraw.Draw(img)
    size = max(10, rgb.shape[1] // 60)
    font = ImageFont.load_default(size=size)
    draw.text((size // 2, size // 2), f"t = {time:7.3f} s", fill=(0, 0, 0), font=font)
    unit = "m/s" if colour_by == "speed" else "Pa"
    label = f"{colour_by} {lo:.3g} .. {hi:.3g} {unit}"
    bar_w, bar_h = max(60, rgb.shape[1] // 5), max(6, size // 2)
    block = max(bar_w, int(draw.textlength(label, font=font)))
    x0, y0 = max(0, rgb.shape[1] - block - size // 2), size // 2 + 2
    for k in range(bar_w):
        t = k / (bar_w - 1) * (len(_RAMP) - 1)
        i = min(int(t), len(_RAMP) - 2)
        c = _RAMP[i] * (1 - (t - i)) + _RAMP[i + 1] * (t - i)
        draw.line([(x0 + k, y0), (x0 + k, y0 + bar_h)], fill=tuple(int(255 * v) for v in c))
    draw.text((x0, y0 + bar_h + 2), label, fill=(0, 0, 0), font=font)
    return np.asarray(img)


def default_view(scene, layers: int) -> tuple:
    dp = scene.spacing
    m = (layers + 0.5) * dp
    return (-m, -m, scene.tank.length + m, scene.tank.height + 0.5 * dp)


def renderer_for(scene, capacity: int, width: Optional[int] = None) -> "Renderer":
    """A renderer of the whole tank and its walls at ``width`` (default: the scene's frame width)."""
    from .scene import boundary_layers

    return Renderer(capacity, default_view(scene, boundary_layers(scene.discretisation.re_ratio)),
                    width or scene.output.frames.width, scene.spacing)


def save_png(path: Path, rgb: np.ndarray):
    """Write then rename; fast zlib level (frames are many and large)."""
    from PIL import Image

    tmp = Path(path).with_name(Path(path).stem + ".tmp.png")
    Image.fromarray(rgb).save(tmp, format="PNG", compress_level=1)
    os.replace(tmp, path)


def write_video(run_dir: Path, fps: float) -> Optional[Path]:
    """Assemble frames/frame_*.png into animation.mp4 (ffmpeg) or animation.gif; returns the path."""
    import imageio.v2 as imageio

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
    with open(tmp, "wb") as f:
        np.savez_compressed(f, time=np.float64(time), position=state["position"].astype(np.float32),
                            velocity=state["velocity"].astype(np.float32),
                            pressure=state["pressure"].astype(np.float32), kind=state["kind"].astype(np.int8))
    os.replace(tmp, path)


def load_snapshot(path: Path) -> dict:
    with np.load(path) as d:
        return {k: d[k] for k in d.files}


def colour_range(values: np.ndarray, kind: np.ndarray, fixed: Optional[tuple]) -> tuple:
    if fixed is not None:
        return float(fixed[0]), float(fixed[1])
    v = values[kind == FLUID]
    if v.size == 0:
        return 0.0, 1.0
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
    renderer = renderer_for(scene, len(load_snapshot(snaps[0])["kind"]), width)
    (run_dir / "frames").mkdir(exist_ok=True)
    for old in glob.glob(str(run_dir / "frames" / "frame_*.png")):
        os.remove(old)
    for k, path in enumerate(snaps):
        s = load_snapshot(path)
        v = quantity(s, colour_by)
        lo, hi = colour_range(v, s["kind"], fixed_range)
        rgb = annotate(renderer.draw(s["position"], v, s["kind"], lo, hi), float(s["time"]), colour_by, lo, hi)
        save_png(run_dir / "frames" / f"frame_{k:05d}.png", rgb)
    video = write_video(run_dir, 1.0 / scene.output.frames.interval)
    return {"frames": len(snaps), "video": str(video) if video else None}
