"""Property test: random and malformed scenes never crash the loader with anything but ConfigError."""
import copy

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from taichi_mps.config import ConfigError, Scene, load_scene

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
