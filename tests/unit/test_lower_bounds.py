"""tools/lower_bounds.py: the constraints `make test-lower-bounds` installs the suite under."""
import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("lower_bounds", ROOT / "tools" / "lower_bounds.py")
lower_bounds = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(lower_bounds)

SAMPLE = """
[build-system]
requires = ["setuptools>=61"]

[project]
name = "x"
dependencies = [
    "taichi>=1.7",
    "Pillow>=10.1",
]

[project.optional-dependencies]
test = ["pytest>=7.4", "dask[distributed]>=2023.1"]

[project.scripts]
x = "x:main"
"""


@pytest.mark.parametrize("parser", ["tomllib", "fallback"])
def test_every_dependency_and_extra_is_pinned_at_its_bound_and_the_build_system_is_not(parser, monkeypatch):
    if parser == "fallback":
        monkeypatch.setattr(lower_bounds, "tomllib", None)
    elif lower_bounds.tomllib is None:
        pytest.skip("Python 3.10 has no tomllib")
    pins = lower_bounds.constraints(lower_bounds.requirements(SAMPLE))
    assert pins == ["dask==2023.1", "pillow==10.1", "pytest==7.4", "taichi==1.7"]


def test_a_dependency_without_a_lower_bound_is_refused():
    with pytest.raises(SystemExit, match="no lower bound in 'numpy'"):
        lower_bounds.constraints(["numpy"])
    with pytest.raises(SystemExit, match="two lower bounds"):
        lower_bounds.constraints(["numpy>=1.24", "numpy>=1.26"])


def test_the_projects_own_dependencies_all_have_lower_bounds():
    text = (ROOT / "pyproject.toml").read_text()
    pins = dict(p.split("==") for p in lower_bounds.constraints(lower_bounds.requirements(text)))
    for name in ("taichi", "numpy", "imageio", "pillow", "pyyaml", "pydantic", "scipy", "pytest"):
        assert name in pins, name
