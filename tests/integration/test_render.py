"""Offscreen rendering: pixels of a few particles, frames and video of a run, re-rendering."""
import json
import math
import subprocess
import sys

import numpy as np
import pytest
import yaml
from PIL import Image

from taichi_mps.viz.render import BACKGROUND, WALL_COLOUR, Renderer, _RAMP
from taichi_mps.geometry.lattice import FLUID, WALL
from taichi_mps.run.simulation import init_taichi


def test_renderer_draws_particles_at_their_positions():
    init_taichi("cpu")
    # view 1 m x 0.5 m at 200 px: 200 px per metre; spacing 0.05 m -> discs of radius 5 px
    r = Renderer(4, (0.0, 0.0, 1.0, 0.5), 200, 0.05)
    pos = np.array([[0.2525, 0.25], [0.75, 0.1], [0.5, 0.4]])     # first disc centred at (50.5, 50) px
    rgb = r.draw(pos, np.array([0.0, 1.0, 0.0]), np.array([FLUID, FLUID, WALL]), 0.0, 1.0)
    assert rgb.shape == (100, 200, 3) and rgb.dtype == np.uint8

    def pixel(x, y):                       # metres -> image row (top = y max) and column
        return rgb[int(100 - y * 200), int(x * 200)].astype(int)

    low, high = (np.array(_RAMP[0]) * 255).round(), (np.array(_RAMP[-1]) * 255).round()
    assert np.abs(pixel(0.25, 0.25) - low).max() <= 2            # value 0: start of the ramp
    assert np.abs(pixel(0.75, 0.1) - high).max() <= 2            # value 1: end of the ramp
    assert np.abs(pixel(0.5, 0.4) - np.array(WALL_COLOUR) * 255).max() <= 2
    assert np.all(pixel(0.05, 0.45) == np.array(BACKGROUND) * 255)    # background elsewhere
    assert np.all(pixel(0.25 + 0.04, 0.25) == np.array(BACKGROUND) * 255)  # 8 px away: outside the disc
    edge = rgb[100 - 1 - 50, 55].astype(int)      # pixel centre (55.5, 50.5): 5.02 px from the centre
    assert edge.min() < 250 and edge.max() > np.abs(low).max() + 20   # between disc and background


def test_vorticity_is_drawn_on_a_diverging_ramp_symmetric_about_zero():
    """Solid-body rotation at +2 1/s (vorticity +4) in the left half of a patch and -2 1/s (vorticity
    -4) in the right: the range is -4..4, the left reads the ramp's red end, the right its blue end,
    and a value of zero its grey middle; speed keeps the sequential ramp."""
    from taichi_mps.viz.render import _DIVERGING, colour_range, render_state, renderer_for
    from helpers import box_scene

    init_taichi("cpu")
    dp = 0.02
    scene = box_scene(dp, length=0.8, height=0.4, depth=0.4)
    xs, ys = np.meshgrid(np.arange(0.01, 0.8, dp), np.arange(0.01, 0.2, dp))
    pos = np.c_[xs.ravel(), ys.ravel()]
    left = pos[:, 0] < 0.4
    centre = np.where(left[:, None], [0.2, 0.1], [0.6, 0.1])
    omega = np.where(left, 2.0, -2.0)[:, None]
    vel = omega * np.c_[-(pos[:, 1] - centre[:, 1]), pos[:, 0] - centre[:, 0]]
    kind = np.full(len(pos), FLUID)
    state = {"position": pos, "velocity": vel, "pressure": np.zeros(len(pos)), "kind": kind}
    lo, hi = colour_range(np.where(left, 4.0, -4.0), kind, None, symmetric=True)
    assert (lo, hi) == (-4.0, 4.0)
    renderer = renderer_for(scene, len(pos), width=400)
    rgb = render_state(renderer, scene, state, 0.0, "vorticity").astype(int)

    def pixel(x, y):
        col, row = renderer.to_pixel(x, y)
        return rgb[int(row), int(col)]

    red, blue = (np.array(_DIVERGING[-1]) * 255).round(), (np.array(_DIVERGING[0]) * 255).round()
    assert np.abs(pixel(0.21, 0.11) - red).max() <= 3          # away from the halves' seam
    assert np.abs(pixel(0.61, 0.11) - blue).max() <= 3
    rgb = renderer.draw(pos[:1], np.zeros(1), kind[:1], -1.0, 1.0).astype(int)   # zero: the grey middle
    col, row = renderer.to_pixel(*pos[0])
    assert np.abs(rgb[int(row), int(col)] - (np.array(_DIVERGING[2]) * 255).round()).max() <= 2
    render_state(renderer, scene, state, 0.0, "speed")
    assert renderer._ramp_now is _RAMP


@pytest.mark.slow          # a long run: make test runs it, make test-fast leaves it out
def test_run_writes_frames_video_plots_and_render_reproduces_a_frame(tmp_path):
    scene = {"name": "frames", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.001, "end": 0.1},
             "tank": {"length": 0.4, "height": 0.3}, "water": {"blocks": [{"x": [0.0, 0.1], "y": [0.0, 0.2]}]},
             "gauges": [{"name": "front", "type": "front"}],
             "output": {"interval": 0.01, "frames": {"interval": 0.02, "width": 320}}}
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(scene))
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "run", str(path), "--out", str(out), "--quiet",
                        "--deterministic"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    frames = sorted((out / "frames").glob("frame_*.png"))
    assert len(frames) == 6 and len(list((out / "snapshots").glob("snapshot_*.npz"))) == 6   # t = 0 .. 0.1
    w, h = Image.open(frames[0]).size
    assert w == 320 and abs(h - round(320 * (0.3 + 0.01 + 0.07) / (0.4 + 0.14))) <= 1
    video = out / "animation.mp4" if (out / "animation.mp4").exists() else out / "animation.gif"
    assert video.stat().st_size > 1000
    assert (out / "gauges.png").exists() and (out / "diagnostics.png").exists()
    summary = json.loads((out / "summary.json").read_text())
    assert summary["frames"]["count"] == 6
    before = np.asarray(Image.open(frames[3]))
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "render", str(out)], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    after = np.asarray(Image.open(out / "frames" / "frame_00003.png"))
    # snapshots are float32, frames were drawn from float64 state: identical but for a few rim pixels
    assert before.shape == after.shape
    assert np.mean(np.any(before != after, axis=2)) < 0.002
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "render", str(out), "--colour-by", "pressure",
                        "--width", "160"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert Image.open(out / "frames" / "frame_00000.png").size[0] == 160


def test_materials_sponges_and_body_outline_are_drawn():
    from taichi_mps.viz.render import MATERIAL_COLOURS, SPONGE_BACKGROUND, annotate

    init_taichi("cpu")
    r = Renderer(4, (0.0, 0.0, 1.0, 0.5), 200, 0.05, sponges=[(0.8, 1.0)])
    pos = np.array([[0.1, 0.1], [0.3, 0.1], [0.5, 0.1], [0.7, 0.1]])
    rgb = r.draw(pos, np.zeros(4), np.array([1, 2, 3, 4]), 0.0, 1.0)

    def pixel(img, x, y):
        return img[int(100 - y * 200), int(x * 200)].astype(int)

    for k, x in enumerate((0.1, 0.3, 0.5, 0.7)):
        assert np.abs(pixel(rgb, x, 0.1) - MATERIAL_COLOURS[k] * 255).max() <= 2
    assert np.abs(pixel(rgb, 0.9, 0.4) - np.array(SPONGE_BACKGROUND) * 255).max() <= 1
    assert np.all(pixel(rgb, 0.5, 0.4) == 255)
    corners = [(0.4, 0.3), (0.6, 0.3), (0.6, 0.4), (0.4, 0.4)]
    out = annotate(rgb, 0.0, "speed", 0.0, 1.0, r, [("box", corners, 5.0)])
    assert pixel(out, 0.5, 0.3).max() < 100              # the outline's bottom edge, dark
    assert np.all(pixel(out, 0.5, 0.35) == 255)           # its inside untouched


def test_phases_image_and_vtk_files_from_a_body_run(tmp_path):
    import meshio

    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.viz.render import phases_image, write_vtk
    from taichi_mps.run.simulation import Simulation

    scene = load_scene({"name": "ph", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.002, "end": 0.2},
                        "tank": {"length": 1.0, "height": 0.4}, "water": {"depth": 0.2},
                        "bodies": [{"name": "box", "size": [0.3, 0.1], "center": [0.5, 0.2], "density": 500,
                                    "initial_roll_deg": 10, "free": ["roll"]}],
                        "output": {"interval": 0.02, "frames": {"interval": 0.04, "width": 200}}})
    sim = Simulation(scene, out_dir=tmp_path, frames=False)
    assert sim.run() == "completed"
    sim.close()
    path = phases_image(tmp_path, scene, period=0.16, t0=0.0, width=200)
    img = np.asarray(Image.open(path))
    assert img.shape[1] == 200 and img.shape[0] > 5 * 50
    files = write_vtk(tmp_path, scene)
    assert len(files) == 6
    mesh = meshio.read(files[-1])
    assert mesh.points.shape == (sim.model.n, 3)
    assert set(mesh.point_data) >= {"pressure", "velocity", "kind", "material", "number_density"}
    assert np.allclose(mesh.point_data["pressure"], sim.state()["pressure"], rtol=1e-6, atol=1e-3)


def test_default_view_includes_the_pistons_full_retreat():
    """A 3-s wave in 0.2 m of water needs a 264-mm stroke: the frame reaches past the piston's rearmost
    position (132 mm behind x = 0), where it used to end at the tank's wall layers and lose the piston."""
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.viz.render import default_view
    from taichi_mps.theory.waves import paddle_motion

    scene = load_scene("scenes/wave_making.yaml", {"wavemaker.period": 3.0, "water.depth": 0.2,
                                                   "wavemaker.height": 0.08, "discretisation.spacing": 0.02})
    stroke = paddle_motion(scene).stroke
    assert stroke == pytest.approx(0.2636, abs=1e-3)
    assert default_view(scene, 3)[0] < -0.5 * stroke - 3 * scene.spacing
    still = load_scene("scenes/still_water.yaml")
    assert default_view(still, 3)[0] == pytest.approx(-3.5 * still.spacing)


def test_a_body_that_never_rolls_is_labelled_by_its_heave():
    """The frame's label says what the body does: a roll for the box that rolls, the heave from the
    start for the cylinder that only heaves (it read "roll +0.00 deg"), "held" for a held body."""
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.viz.render import body_outlines

    scene = load_scene("scenes/two_bodies_flap.yaml")
    box, cyl = scene.bodies
    states = np.array([[box.gravity_centre[0] + 0.01, box.gravity_centre[1], np.radians(2.5)],
                       [cyl.gravity_centre[0], cyl.gravity_centre[1] - 0.0123, 0.0]])
    labels = [label for _, _, label in body_outlines(scene, states)]
    assert labels == ["roll  +2.50 deg", "heave  -12.3 mm"]
    held = load_scene("scenes/two_bodies_flap.yaml", {"bodies[1].free": []})
    assert body_outlines(held, states)[1][2] == "held"


def test_mooring_lines_are_drawn_from_anchor_to_fairlead_turned_with_the_body():
    """A line from (0.2, 0.0) to the box's corner 0.1 m left of and 0.05 m below G: upright its
    midpoint is painted in ``MOORING_COLOUR``; rolled 90 deg about G the fairlead is at (x + 0.05, y - 0.1)."""
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.viz.render import MOORING_COLOUR, annotate, mooring_segments

    scene = load_scene({"name": "m", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.002, "end": 0.1},
                        "tank": {"length": 1.0, "height": 0.5}, "water": {"depth": 0.3},
                        "bodies": [{"name": "box", "size": [0.2, 0.1], "center": [0.5, 0.3], "density": 500,
                                    "free": ["surge"],
                                    "moorings": [{"anchor": [0.2, 0.0], "fairlead": [0.4, 0.25], "stiffness": 10.0}]}]})
    [(anchor, fairlead)] = mooring_segments(scene, np.array([[0.5, 0.3, 0.0]]))
    assert anchor == (0.2, 0.0) and fairlead == pytest.approx((0.4, 0.25))
    [(_, turned)] = mooring_segments(scene, np.array([[0.5, 0.3, math.pi / 2]]))
    assert turned == pytest.approx((0.55, 0.2))
    init_taichi("cpu")
    r = Renderer(1, (0.0, 0.0, 1.0, 0.5), 200, 0.02)
    rgb = r.draw(np.array([[0.9, 0.45]]), np.zeros(1), np.array([0]), 0.0, 1.0)
    out = annotate(rgb, 0.0, "speed", 0.0, 1.0, r, moorings=[(anchor, fairlead)])
    px, py = r.to_pixel(0.3, 0.125)
    assert tuple(out[int(round(py)), int(round(px))]) == MOORING_COLOUR
