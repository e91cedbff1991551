"""Scene loading, overrides and bad input: each error names its key; nothing runs."""
import math
import subprocess
import sys

import pytest
import yaml

from taichi_mps.errors import ConfigError
from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.scene.overrides import parse_set_arguments

BASE = {"name": "t", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.001, "end": 0.1},
        "tank": {"length": 0.8, "height": 0.6}, "water": {"depth": 0.4}}


def _keys(exc):
    return [k for k, _, _ in exc.problems]


def test_defaults_and_overrides():
    s = load_scene(BASE, {"physics.gravity": "9.8", "discretisation.gamma": 0.05, "time.end": "0.2"})
    assert s.physics.gravity == 9.8 and s.discretisation.gamma == 0.05 and s.time.end == 0.2
    assert s.physics.density == 1000.0 and s.discretisation.re_ratio == 2.3
    blocks = dict(BASE, water={"blocks": [{"x": [0.0, 0.1], "y": [0.0, 0.2]}]})
    s = load_scene(blocks, {"water.blocks[0].x": "[0.0, 0.2]"})
    assert s.water.blocks[0].x == (0.0, 0.2)


def test_a_list_item_is_addressed_by_brackets_or_by_a_dotted_index():
    blocks = dict(BASE, water={"blocks": [{"x": [0.0, 0.1], "y": [0.0, 0.2]},
                                          {"x": [0.5, 0.6], "y": [0.0, 0.1]}]})
    s = load_scene(blocks, {"water.blocks.1.x": "[0.4, 0.6]", "water.blocks[0].y": "[0.0, 0.3]"})
    assert s.water.blocks[1].x == (0.4, 0.6) and s.water.blocks[0].y == (0.0, 0.3)
    for key in ("water.blocks.2.x", "water.blocks[2].x"):     # past the list's end: named, nothing set
        with pytest.raises(ConfigError) as exc:
            load_scene(blocks, {key: "[0.4, 0.6]"})
        assert _keys(exc.value) == [key] and "no such place" in str(exc.value)
    with pytest.raises(ConfigError) as exc:                   # an index alone is no section
        load_scene(blocks, {"0.x": "1"})
    assert _keys(exc.value) == ["0.x"]


@pytest.mark.parametrize("override,key", [
    ({"physics.colour": "1"}, "physics.colour"),                    # unknown key
    ({"discretisation.spacing": "-0.01"}, "discretisation.spacing"),  # non-positive spacing
    ({"discretisation.spacing": "abc"}, "discretisation.spacing"),    # wrong type
    ({"water.depth": "0.7"}, "water.depth"),                          # water above the tank
    ({"time.dt": "0"}, "time.dt"),
    ({"tank.length": "-1"}, "tank.length"),
    ({"nosuch.section": "1"}, "nosuch"),
    ({"discretisation.surface_beta_low": "0.98"}, "discretisation.surface_beta_low"),  # above surface_beta 0.97
    # method switches deleted from the schema (docs/performance.md, "Method variants deleted") are unknown keys
    ({"discretisation.pressure_gradient": "conservative"}, "discretisation.pressure_gradient"),
    ({"discretisation.gradient_correction": "false"}, "discretisation.gradient_correction"),
    ({"discretisation.free_surface": "ghost"}, "discretisation.free_surface"),
])
def test_bad_input_names_the_key(override, key):
    with pytest.raises(ConfigError) as exc:
        load_scene(BASE, override)
    assert key in _keys(exc.value)
    assert key in str(exc.value)


def test_water_block_outside_the_tank():
    bad = dict(BASE, water={"blocks": [{"x": [0.5, 0.9], "y": [0.0, 0.2]}]})
    with pytest.raises(ConfigError) as exc:
        load_scene(bad)
    assert "water.blocks[0].x" in _keys(exc.value)


def test_every_problem_reported_at_once():
    with pytest.raises(ConfigError) as exc:
        load_scene(dict(BASE, gauges=[{"name": "g", "type": "elevation", "x": 5.0},
                                      {"name": "g", "type": "pressure"}]))
    keys = _keys(exc.value)
    assert "gauges[0].x" in keys and "gauges[1].name" in keys and "gauges[1].point" in keys


def test_gauge_direction_only_on_a_front_and_only_left_or_right():
    for gauge in ({"name": "g", "type": "elevation", "x": 0.5, "direction": "left"},
                  {"name": "f", "type": "front", "direction": "up"}):
        with pytest.raises(ConfigError) as exc:
            load_scene(dict(BASE, gauges=[gauge]))
        assert "gauges[0].direction" in _keys(exc.value)
    assert load_scene(dict(BASE, gauges=[{"name": "f", "type": "front", "direction": "left"}])).gauges[0].direction == "left"


def test_gauge_level_only_on_a_front_below_the_tank_top():
    for gauge, why in (({"name": "g", "type": "elevation", "x": 0.5, "level": 0.1}, "not an elevation gauge"),
                       ({"name": "f", "type": "front", "level": 0.6}, "below tank.height = 0.6"),
                       ({"name": "f", "type": "front", "level": -0.1}, "greater than or equal to 0")):
        with pytest.raises(ConfigError) as exc:
            load_scene(dict(BASE, gauges=[gauge]))
        assert _keys(exc.value) == ["gauges[0].level"] and why in str(exc.value)
    assert load_scene(dict(BASE, gauges=[{"name": "f", "type": "front", "level": 0.05}])).gauges[0].level == 0.05


def test_a_front_gauge_over_water_that_reaches_the_far_wall_warns():
    """A wet bed ahead of the column (or water over the whole floor) fills the front gauge's floor band
    to the far wall, so the front reads the tank's end: warned, with the bed's depth; a level above it,
    or a dry floor ahead, is not warned."""
    from taichi_mps.scene_checks.warnings import scene_warnings

    def warnings(blocks=None, depth=None, **gauge):
        water = {"depth": depth} if depth else {"blocks": [{"x": list(x), "y": list(y)} for x, y in blocks]}
        scene = load_scene(dict(BASE, water=water, gauges=[{"name": "f", "type": "front", **gauge}]))
        return [w for w in scene_warnings(scene) if w.startswith("gauges[0]")]

    column, bed = ((0.0, 0.2), (0.0, 0.3)), ((0.2, 0.8), (0.0, 0.04))
    assert len(warnings([column, bed])) == 1 and "above 0.04 m" in warnings([column, bed])[0]
    assert warnings([column, bed], level=0.06) == []
    assert warnings([column]) == []                                       # a dry floor ahead
    assert warnings([column, ((0.3, 0.8), (0.0, 0.04))]) == []            # a gap the walk stops at
    assert len(warnings(depth=0.3)) == 1
    mirrored = (((0.6, 0.8), (0.0, 0.3)), ((0.0, 0.6), (0.0, 0.04)))   # released from the right wall
    assert len(warnings(list(mirrored), direction="left")) == 1
    assert warnings([((0.6, 0.8), (0.0, 0.3))], direction="left") == []


def test_a_runup_gauge_needs_a_beach_with_a_shoreline_and_no_place():
    beach = {"start": 0.4, "slope": 1.0}                  # the still shoreline at 0.8 m: the right wall
    cases = [({}, "gauges[0].type", "needs a beach"),
             ({"beach": beach}, "gauges[0].type", "no shoreline"),
             ({"beach": {"start": 0.4, "slope": 2.0}, "x": 0.5}, "gauges[0].x", "has no place")]
    for extra, key, why in cases:
        gauge = {"name": "R", "type": "runup", **({"x": extra.pop("x")} if "x" in extra else {})}
        with pytest.raises(ConfigError) as exc:
            load_scene(dict(BASE, gauges=[gauge], **extra))
        assert _keys(exc.value) == [key] and why in str(exc.value)
    scene = load_scene(dict(BASE, beach={"start": 0.4, "slope": 2.0}, gauges=[{"name": "R", "type": "runup"}]))
    assert scene.gauges[0].type == "runup"


def test_missing_required_and_depth_or_blocks():
    with pytest.raises(ConfigError) as exc:
        load_scene({k: v for k, v in BASE.items() if k != "time"})
    assert "time" in _keys(exc.value)
    with pytest.raises(ConfigError):
        load_scene(dict(BASE, water={"depth": 0.3, "blocks": [{"x": [0, 0.1], "y": [0, 0.1]}]}))


def test_set_arguments_need_an_equals_sign():
    assert parse_set_arguments(["a.b=1"]) == {"a.b": "1"}
    with pytest.raises(ConfigError):
        parse_set_arguments(["a.b"])


def test_cli_bad_input_exit_code_2_and_nothing_written(tmp_path):
    scene = tmp_path / "s.yaml"
    scene.write_text(yaml.safe_dump(BASE))
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "run", str(scene), "--out", str(out),
                        "--set", "discretisation.spacing=-1"], capture_output=True, text=True)
    assert r.returncode == 2
    assert "discretisation.spacing" in r.stderr and "-1" in r.stderr
    assert not out.exists()
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "check", str(tmp_path / "missing.yaml")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "no such scene file" in r.stderr


WAVES = dict(BASE, tank={"length": 3.0, "height": 0.6}, water={"depth": 0.4},
             wavemaker={"period": 1.0, "height": 0.03}, sponges=[{"side": "right", "length": 0.5, "strength": 10}])


@pytest.mark.parametrize("override,key", [
    ({"wavemaker.height": "0.2"}, "wavemaker.height"),        # above Miche's breaking limit
    ({"wavemaker.height": "0.02"}, "wavemaker.height"),       # less than two spacings (dp = 0.02)
    ({"sponges[0].strength": "2000"}, "sponges[0].strength"),  # strength x dt >= 1
    ({"sponges[0].length": "4.0"}, "sponges[0].length"),      # longer than the tank
    ({"wavemaker.type": "paddle"}, "wavemaker.type"),
    ({"wavemaker.type": "flap", "wavemaker.hinge_height": "0.39"}, "wavemaker.hinge_height"),   # above SWL - 2 dp
    ({"wavemaker.hinge_height": "0.1"}, "wavemaker.hinge_height"),                              # a piston's hinge
    ({"wavemaker.type": "flap", "wavemaker.hinge_height": "-0.1"}, "wavemaker.hinge_height"),
])
def test_wave_tank_validation(override, key):
    with pytest.raises(ConfigError) as exc:
        load_scene(WAVES, override)
    assert key in _keys(exc.value)


def test_beach_outside_and_wavemaker_without_depth():
    with pytest.raises(ConfigError) as exc:
        load_scene(dict(WAVES, beach={"start": 5.0, "slope": 0.5}))
    assert "beach.start" in _keys(exc.value)
    with pytest.raises(ConfigError) as exc:
        load_scene(dict(WAVES, water={"blocks": [{"x": [0.0, 1.0], "y": [0.0, 0.3]}]}))
    assert "wavemaker" in _keys(exc.value)


def test_near_breaking_wave_warns_in_check(tmp_path):
    from taichi_mps.scene_checks.warnings import scene_warnings

    scene = load_scene(WAVES, {"wavemaker.height": "0.17"})     # limit 0.195 m at T = 1 s, h = 0.4 m
    assert any("breaking limit" in w for w in scene_warnings(scene))
    path = tmp_path / "w.yaml"
    path.write_text(yaml.safe_dump(dict(WAVES, wavemaker={"period": 1.0, "height": 0.17})))
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "check", str(path)], capture_output=True, text=True)
    assert r.returncode == 0 and "warning: wavemaker.height" in r.stdout and "stroke" in r.stdout


def test_a_wave_tank_without_a_far_sponge_warns_when_the_reflection_returns_in_the_run():
    from taichi_mps.scene_checks.warnings import scene_warnings
    from taichi_mps.theory.waves import group_velocity

    waves = dict(WAVES, wavemaker={"period": 1.0, "height": 0.05})
    scene = load_scene(dict(waves, sponges=[]))
    back = 2 * scene.tank.length / group_velocity(1.0, 0.4, scene.physics.gravity)
    long_run = load_scene(dict(waves, sponges=[], time={"dt": 1e-3, "end": 2 * back}))
    assert any(w.startswith("sponges: none on the right") and f"{back:.3g} s" in w for w in scene_warnings(long_run))
    short_run = load_scene(dict(waves, sponges=[], time={"dt": 1e-3, "end": 0.5 * back}))
    assert not any(w.startswith("sponges") for w in scene_warnings(short_run))
    left_only = load_scene(dict(waves, sponges=[{"side": "left", "length": 0.5, "strength": 10.0}],
                                time={"dt": 1e-3, "end": 2 * back}))
    assert any(w.startswith("sponges") for w in scene_warnings(left_only))
    absorbed = load_scene(dict(waves, sponges=[{"side": "right", "length": 0.5, "strength": 10.0}],
                               time={"dt": 1e-3, "end": 2 * back}))
    assert not any(w.startswith("sponges: none") for w in scene_warnings(absorbed))


def test_every_shipped_scene_loads_and_is_named_after_its_file():
    """The scene files under ``scenes/`` are valid as shipped (a schema change must keep them so)."""
    from pathlib import Path

    scenes = sorted((Path(__file__).resolve().parents[3] / "scenes").glob("*.yaml"))
    assert len(scenes) >= 6
    for path in scenes:
        scene = load_scene(path)
        assert scene.name == path.stem, path


def test_a_gauge_over_a_body_or_a_dry_beach_warns():
    """Under the box (0.45-0.75 m) at 0.6 m, beside it at 0.8 m; over the 1:2 beach from 1.5 m, which
    meets the still water at 1.5 + 0.4 / 0.5 = 2.3 m: under water at 1.8 m, dry at 2.4 m."""
    from taichi_mps.scene_checks.warnings import scene_warnings

    scene = load_scene(dict(WAVES, wavemaker={"period": 1.0, "height": 0.05}, tank={"length": 2.5, "height": 0.8}, beach={"start": 1.5, "slope": 0.5},
                            bodies=[{"name": "box", "size": [0.3, 0.1], "center": [0.6, 0.4], "density": 500}],
                            gauges=[{"name": "a", "type": "elevation", "x": 0.6},
                                    {"name": "b", "type": "elevation", "x": 0.8},
                                    {"name": "c", "type": "column_height", "x": 1.8},
                                    {"name": "d", "type": "elevation", "x": 2.4}]))
    placed = [w for w in scene_warnings(scene) if w.startswith("gauges[")]
    assert len(placed) == 2, placed
    assert placed[0].startswith("gauges[0].x = 0.6: under body 'box'")
    assert placed[1].startswith("gauges[3].x = 2.4: beyond the still shoreline at x = 2.3 m")


def test_every_scene_file_loads_and_its_gauges_read_the_start():
    """Each scene under scenes/ validates, and its gauges read a number from the initial particles
    (a runup gauge its still level, 0 within a row; a pressure gauge's disc holds a fluid or wall particle)."""
    from pathlib import Path

    import numpy as np

    from taichi_mps.geometry.lattice import DUMMY
    from taichi_mps.run.probes import evaluate_gauges
    from taichi_mps.setup.particles import build_particles

    paths = sorted((Path(__file__).resolve().parents[3] / "scenes").glob("*.yaml"))
    assert len(paths) >= 9
    for path in paths:
        scene = load_scene(str(path), {"discretisation.spacing": 0.02, "time.dt": 0.002,
                                       **({"wavemaker.height": 0.05} if yaml.safe_load(path.read_text()).get("wavemaker") else {})})
        ps = build_particles(scene)
        values = evaluate_gauges(scene, {"kind": ps.kind, "position": ps.position, "pressure": np.zeros(len(ps.kind))})
        assert all(np.isfinite(v) for v in values.values()), (path.name, values)
        for g in scene.gauges:
            if g.type == "pressure":
                d = np.hypot(*(ps.position - np.asarray(g.point)).T)
                assert ((d < (g.radius or 2 * scene.spacing)) & (ps.kind != DUMMY)).any(), (path.name, g.name)
        if "edge" in values:
            assert abs(values["edge"]) <= 0.02, path.name


def test_convex_gap_is_the_distance_apart_and_negative_overlapping():
    import numpy as np

    from taichi_mps.geometry.polygon import convex_gap

    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    assert convex_gap(square, square + [1.5, 0.0]) == pytest.approx(0.5)
    assert convex_gap(square, square + [1.5, 2.0]) == pytest.approx(np.hypot(0.5, 1.0))     # corner to corner
    assert convex_gap(square, square + [0.75, 0.5]) == pytest.approx(-0.25)                 # overlap 0.25 in x
    cross = np.array([[-2.0, -0.1], [2.0, -0.1], [2.0, 0.1], [-2.0, 0.1]])                 # no vertex inside the other
    assert convex_gap(cross, cross[:, ::-1][[0, 3, 2, 1]]) < 0
    diamond = np.array([[0.0, -1.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]]) + [3.0, 0.5]
    assert convex_gap(square, diamond) == pytest.approx(1.0)                                # vertex (2, 0.5) to x = 1


TWO_BODIES = dict(BASE, tank={"length": 2.0, "height": 0.8}, discretisation={"spacing": 0.01},
                  bodies=[{"name": "cyl", "shape": "circle", "radius": 0.1, "center": [0.6, 0.4], "density": 500},
                          {"name": "box", "size": [0.3, 0.1], "center": [1.2, 0.4], "density": 500}])


def test_bodies_that_overlap_each_other_or_the_beach_are_refused_and_near_ones_warned():
    from taichi_mps.scene_checks.warnings import scene_warnings

    assert not [w for w in scene_warnings(load_scene(TWO_BODIES)) if w.startswith("bodies[")]
    with pytest.raises(ConfigError) as exc:                    # the box's left face 0.85 m, the circle's right 0.7
        load_scene(TWO_BODIES, {"bodies[1].center": "[0.8, 0.4]"})
    assert _keys(exc.value) == ["bodies[1].center"] and "overlaps bodies[0] ('cyl')" in str(exc.value)
    near = scene_warnings(load_scene(TWO_BODIES, {"bodies[1].center": "[0.855, 0.4]"}))
    assert [w for w in near if w.startswith("bodies[1].center") and "0.005 m from bodies[0]" in w]

    beach = dict(TWO_BODIES, beach={"start": 1.0, "slope": 0.5})  # under y = 0.5 (x - 1): 0.175 at the box's right end
    with pytest.raises(ConfigError) as exc:
        load_scene(beach, {"bodies[1].center": "[1.2, 0.2]"})
    assert _keys(exc.value) == ["bodies[1].center"] and "reaches into the beach" in str(exc.value)
    near = scene_warnings(load_scene(beach, {"bodies[1].center": "[1.2, 0.2301]"}))
    assert [w for w in near if w.startswith("bodies[1].center") and "from the beach, under one spacing" in w]


def test_a_body_in_the_wave_makers_reach_is_refused_and_a_near_one_warned():
    """The piston's full stroke sweeps S/2 at every height; a flap's face reaches (y - l) S / 2 / (h - l)
    at height y, nothing below its hinge l."""
    from taichi_mps.scene_checks.gaps import paddle_gaps
    from taichi_mps.scene_checks.warnings import scene_warnings
    from taichi_mps.theory.waves import paddle_motion

    waves = dict(TWO_BODIES, wavemaker={"type": "piston", "period": 1.0, "height": 0.05})
    half = 0.5 * paddle_motion(load_scene(waves)).stroke
    assert 0.01 < half < 0.05
    edge = lambda x: f"[{x + 0.1}, 0.4]"                               # noqa: E731  (the circle's left edge at x)
    with pytest.raises(ConfigError) as exc:
        load_scene(waves, {"bodies[0].center": edge(half - 0.002)})
    assert _keys(exc.value) == ["bodies[0].center"] and "within the wave-maker's reach" in str(exc.value)
    near = scene_warnings(load_scene(waves, {"bodies[0].center": edge(half + 0.005)}))
    assert [w for w in near if w.startswith("bodies[0].center") and "from the wave-maker at full stroke" in w]

    flap = dict(waves, wavemaker={"type": "flap", "period": 1.0, "height": 0.05, "hinge_height": 0.1},
                bodies=[{"name": "box", "size": [0.1, 0.1], "center": [0.06, 0.4], "density": 500}])
    half = 0.5 * paddle_motion(load_scene(dict(flap, bodies=[]))).stroke
    low = load_scene(flap, {"bodies[0].size": "[0.05, 0.05]", "bodies[0].center": "[0.03, 0.045]"})
    (i, gap, reach), = paddle_gaps(low)                                          # below the hinge: no reach
    assert i == 0 and gap == pytest.approx(0.005) and reach == 0.0
    top = 0.45                                                                   # the box's top face
    reach = half * (top - 0.1) / (0.4 - 0.1)
    with pytest.raises(ConfigError):
        load_scene(flap, {"bodies[0].center": f"[{0.05 + reach - 0.002}, 0.4]"})
    load_scene(flap, {"bodies[0].center": f"[{0.05 + reach + 0.012}, 0.4]"})


def test_a_pressure_gauge_inside_a_body_or_under_the_beach_warns():
    from taichi_mps.scene_checks.warnings import scene_warnings

    scene = load_scene(dict(TWO_BODIES, beach={"start": 1.5, "slope": 0.5},
                            gauges=[{"name": "in_box", "type": "pressure", "point": [1.2, 0.4], "radius": 0.03},
                                    {"name": "on_face", "type": "pressure", "point": [1.2, 0.36], "radius": 0.03},
                                    {"name": "in_slope", "type": "pressure", "point": [1.9, 0.05]},
                                    {"name": "on_slope", "type": "pressure", "point": [1.7, 0.09]},
                                    {"name": "air", "type": "pressure", "point": [0.2, 0.7]}]))
    warned = [w.split(":")[0] for w in scene_warnings(scene) if w.startswith("gauges[")]
    # the box spans y 0.35-0.45: 0.36 is 0.01 inside, under the radius; the slope at x = 1.9 is 0.2 high
    # (0.05 is 0.13 m below it), at x = 1.7 0.1 (0.09 is 0.009 m below it, under two spacings)
    assert warned == ["gauges[0].point = [1.2, 0.4]", "gauges[2].point = [1.9, 0.05]"]


def test_a_body_within_a_spacing_of_a_tank_wall_warns():
    from taichi_mps.scene_checks.warnings import scene_warnings

    def near(**overrides):
        return [w for w in scene_warnings(load_scene(TWO_BODIES, overrides)) if w.startswith("bodies[")]

    assert near() == []
    assert ["the floor" in w for w in near(**{"bodies[1].center": "[1.2, 0.055]"})] == [True]      # 5 mm up
    assert ["the right wall" in w for w in near(**{"bodies[1].center": "[1.845, 0.4]"})] == [True]
    assert ["the left wall" in w for w in near(**{"bodies[0].center": "[0.105, 0.4]"})] == [True]


def test_the_collision_model_turned_off_warns():
    """``collision_distance: 0`` is legal (an experiment) but the dam break diverges without it: warned."""
    from taichi_mps.scene_checks.warnings import scene_warnings

    assert not any("collision_distance" in w for w in scene_warnings(load_scene(BASE)))
    off = scene_warnings(load_scene(BASE, {"discretisation.collision_distance": "0"}))
    assert any(w.startswith("discretisation.collision_distance = 0") for w in off)



def test_a_step_longer_than_the_collision_time_warns():
    """dp = 0.02 and the default collision_speed: tau_c = 2 ms. dt = 2 ms is quiet, 4 ms warns with the
    collision time and the collision_speed that would cover it, and an adaptive run names its largest step."""
    from taichi_mps.scene_checks.warnings import scene_warnings

    def collision(**overrides):
        return [w for w in scene_warnings(load_scene(BASE, overrides)) if "collision time" in w]

    assert collision(**{"time.dt": "0.002"}) == []
    fixed = collision(**{"time.dt": "0.004"})
    assert len(fixed) == 1 and fixed[0].startswith("time.dt = 0.004: the step") and "0.002 s" in fixed[0]
    assert "5 m/s" in fixed[0]
    assert collision(**{"time.dt": "0.004", "discretisation.collision_speed": "5"}) == []
    adaptive = collision(**{"time.dt": "0.004", "time.adaptive": "true"})
    assert len(adaptive) == 1 and "the adaptive step's largest" in adaptive[0]
    assert collision(**{"time.dt": "0.004", "discretisation.collision_distance": "0"}) == []


def test_a_far_end_sponge_short_of_the_wavelength_warns():
    """The paper's tank: a 1.0 m sponge, one wavelength at T = 0.8 s, is quiet; at T = 1.5 s
    (L = 3.29 m) it is 0.3 of the wavelength and warns, naming the key and the ratio."""
    from taichi_mps.scene_checks.warnings import scene_warnings

    quiet = [w for w in scene_warnings(load_scene("scenes/wave_making.yaml")) if w.startswith("sponges[")]
    assert quiet == []
    long = load_scene("scenes/wave_making.yaml", {"wavemaker.period": 1.5, "wavemaker.height": 0.04})
    short = [w for w in scene_warnings(long) if w.startswith("sponges[")]
    assert len(short) == 1 and short[0].startswith("sponges[0].length = 1.0: 0.3 of the wavelength 3.293 m"), short


def test_non_finite_huge_and_degenerate_numbers_are_named_without_numpy_warnings():
    """inf and NaN anywhere, a tank of 10^300 m, a box larger than the tank or of no width, a beach that
    never rises a spacing: each refused naming its key, with no overflow or division warnings on the way."""
    import warnings

    base = {"name": "w", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.002, "end": 0.1},
            "tank": {"length": 3.0, "height": 0.6}, "water": {"depth": 0.2},
            "beach": {"start": 2.0, "slope": 0.3},
            "bodies": [{"name": "box", "size": [0.2, 0.06], "center": [1.0, 0.2], "density": 500.0, "free": ["heave"]}]}
    cases = [
        ({"bodies": [dict(base["bodies"][0], center=[math.nan, 0.2])]}, "bodies[0].center[0]", "finite"),
        ({"bodies": [dict(base["bodies"][0], size=[0.2, math.inf])]}, "bodies[0].size[1]", "finite"),
        ({"time": {"dt": 0.002, "end": math.inf}}, "time.end", "finite"),
        ({"tank": {"length": 1e300, "height": 0.6}}, "tank.length", "lattice sites"),
        ({"bodies": [dict(base["bodies"][0], size=[1e300, 0.06])]}, "bodies[0].size", "larger than the tank"),
        ({"beach": {"start": 2.0, "slope": 1e-300}}, "beach.slope", "under one spacing"),
        ({"bodies": [dict(base["bodies"][0], size=[0.0, 0.06])]}, "bodies[0].size", "under three spacings"),
    ]
    for change, key, why in cases:
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            with pytest.raises(ConfigError) as exc:
                load_scene({**base, **change})
        assert key in [k for k, _, _ in exc.value.problems] and why in str(exc.value), exc.value


@pytest.mark.parametrize("wavemaker", [
    {"period": 1.0, "height": 0.0},                                        # no absorption: it would do nothing
    {"period": 1.0, "height": 0.0, "absorption": True, "wave": "irregular"},
    {"height": 0.0, "absorption": True, "wave": "solitary"},
])
def test_a_paddle_of_height_zero_must_be_a_regular_absorber(wavemaker):
    with pytest.raises(ConfigError) as exc:
        load_scene(dict(BASE, wavemaker=wavemaker))
    assert "wavemaker.height" in _keys(exc.value) and "only absorbs" in str(exc.value)


def test_a_paddle_that_only_absorbs_makes_no_incident_wave():
    scene = load_scene(dict(BASE, wavemaker={"period": 1.0, "height": 0.0, "absorption": True}))
    assert scene.wavemaker.height == 0.0 and scene.incident_waves is None
    waves = load_scene(dict(BASE, wavemaker={"period": 1.0, "height": 0.05}))
    assert waves.incident_waves is waves.wavemaker
