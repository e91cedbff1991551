"""Property test: random and malformed scenes never crash the loader with anything but ConfigError."""
import copy

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from taichi_mps.errors import ConfigError
from taichi_mps.scene.schema import Scene
from taichi_mps.scene_checks.problems import load_scene

VALID = {"name": "t", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.001, "end": 0.1},
         "tank": {"length": 0.8, "height": 0.6}, "water": {"depth": 0.4},
         "gauges": [{"name": "g", "type": "elevation", "x": 0.4}]}

junk = st.recursive(
    st.none() | st.booleans() | st.integers(-10**6, 10**6) | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=12),
    lambda children: st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=8), children, max_size=4),
    max_leaves=12,
)


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, prefix + (i,))


def _load(data):
    try:
        scene = load_scene(data)
    except ConfigError as exc:
        assert exc.problems and all(isinstance(k, str) for k, _, _ in exc.problems)
        return None
    assert isinstance(scene, Scene)
    return scene


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(junk)
def test_arbitrary_documents(data):
    _load(data)


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_mutated_valid_scene(data):
    scene = copy.deepcopy(VALID)
    paths = [p for p in _paths(scene) if p]
    path = data.draw(st.sampled_from(paths))
    action = data.draw(st.sampled_from(["replace", "delete", "add"]))
    parent = scene
    for key in path[:-1]:
        parent = parent[key]
    if action == "replace":
        parent[path[-1]] = data.draw(junk)
    elif action == "delete":
        del parent[path[-1]]
    elif isinstance(parent, dict):
        parent[data.draw(st.text(max_size=8))] = data.draw(junk)
    result = _load(scene)
    if result is not None:
        # whatever passed validation is consistent: positive spacing, water inside the tank
        assert result.spacing > 0 and result.time.dt > 0
        if result.water.depth is not None:
            assert result.water.depth <= result.tank.height


def _mutated(data, base, other):
    """A copy of ``base`` with one key replaced by junk or a number, deleted, or ``other(scene)`` applied."""
    scene = copy.deepcopy(base)
    path = data.draw(st.sampled_from([p for p in _paths(scene) if p]))
    parent = scene
    for key in path[:-1]:
        parent = parent[key]
    choice = data.draw(st.sampled_from(["junk", "number", "delete", "other"]))
    if choice == "junk":
        parent[path[-1]] = data.draw(junk)
    elif choice == "number":
        parent[path[-1]] = data.draw(st.floats(-1e6, 1e6) | st.integers(-10, 10))
    elif choice == "delete":
        del parent[path[-1]]
    else:
        other(scene)
    return scene


WAVES = {"name": "w", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.002, "end": 0.1},
         "tank": {"length": 3.0, "height": 0.6}, "water": {"depth": 0.2},
         "wavemaker": {"type": "piston", "wave": "solitary", "height": 0.05},
         "beach": {"start": 2.0, "slope": 0.3},
         "bodies": [{"name": "box", "size": [0.2, 0.06], "center": [1.0, 0.2], "density": 500.0, "free": ["heave"]}],
         "gauges": [{"name": "g", "type": "elevation", "x": 0.5}, {"name": "edge", "type": "runup"}]}


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_mutated_wave_scene(data):
    """The same on a solitary-wave tank with a beach and a floating body (the wave-maker's keys, the
    solitary wave's Goring trajectory and the body's clearance from the paddle are reached)."""
    def regular(scene):
        scene["wavemaker"] = {"type": data.draw(st.sampled_from(["piston", "flap"])),
                              "period": data.draw(st.floats(0.05, 20)), "height": data.draw(st.floats(0.001, 0.3))}

    _load(_mutated(data, WAVES, regular))


SLOSHING = {"name": "s", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.002, "end": 0.1},
            "tank": {"length": 0.6, "height": 0.4,
                     "motion": {"type": "roll", "amplitude": 2.0, "period": 1.5, "ramp_periods": 1, "cycles": 4,
                                "axis": [0.3, 0.1]}},
            "water": {"depth": 0.2}, "gauges": [{"name": "g", "type": "elevation", "x": 0.02}]}


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_mutated_moving_tank_scene(data):
    """The same on a rolled tank (tank.motion's keys and their checks); an accepted scene's linear theory
    and warnings are computed without an exception."""
    from taichi_mps.scene_checks.warnings import scene_warnings
    from taichi_mps.theory.sloshing import TankMotionHistory
    from taichi_mps.expectations.tank import linear_response

    def sway(scene):
        scene["tank"]["motion"] = {"type": "sway", "amplitude": data.draw(st.floats(0.0001, 0.2)),
                                   "period": data.draw(st.floats(0.05, 20))}

    result = _load(_mutated(data, SLOSHING, sway))
    if result is not None and result.tank.motion is not None:
        scene_warnings(result)
        linear_response(result, at=0.3)
        TankMotionHistory(result).frame(0.7)
