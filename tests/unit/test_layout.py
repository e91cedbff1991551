"""The unit tests mirror the package: ``tests/unit/<subpackage>/test_<module>[_<aspect>].py`` tests
``taichi_mps/<subpackage>/<module>.py``."""
from pathlib import Path

UNIT = Path(__file__).resolve().parent
PACKAGE = UNIT.parents[1] / "taichi_mps"


def _module_for(test: Path):
    """The package module a unit test file names, or None (the longest module name its stem starts with)."""
    stem = test.stem.removeprefix("test_")
    folder = PACKAGE / test.parent.relative_to(UNIT)
    names = sorted((p.stem for p in folder.glob("*.py") if p.stem != "__init__"), key=len, reverse=True)
    return next((folder / f"{n}.py" for n in names if stem == n or stem.startswith(n + "_")), None)


def test_every_unit_test_file_in_a_subfolder_names_a_module_of_the_same_subpackage():
    files = sorted(p for p in UNIT.glob("*/test_*.py"))
    assert len(files) >= 10
    unmatched = [str(p.relative_to(UNIT)) for p in files if _module_for(p) is None]
    assert unmatched == []


def test_the_mirror_check_refuses_a_file_with_no_module(tmp_path):
    assert _module_for(UNIT / "analysis" / "test_no_such_module.py") is None
    assert _module_for(UNIT / "analysis" / "test_bodies_extra.py") == PACKAGE / "analysis" / "bodies.py"
