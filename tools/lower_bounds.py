"""Print pip constraints that pin every dependency of pyproject.toml (and its extras) at its lower bound.

``make test-lower-bounds`` installs the package with these constraints into ``.venv-lower`` and runs the
test suite there, so a bound that is too low (an API the code uses arrived later) fails a test instead of
a user's install.  A bound ``>=X`` becomes ``==X`` (pip reads ``==1.7`` as 1.7.0); an extra in brackets
(``dask[distributed]``) is dropped from the name, since a constraint cannot carry extras.
Usage: python tools/lower_bounds.py [pyproject.toml]
"""
import re
import sys
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:                     # Python 3.10
    tomllib = None


def requirements(text: str) -> list[str]:
    if tomllib is not None:
        project = tomllib.loads(text)["project"]
        reqs = list(project.get("dependencies", []))
        for extra in project.get("optional-dependencies", {}).values():
            reqs += extra
        return reqs
    sections = re.split(r"^\[([^\]]+)\]\s*$", text, flags=re.M)       # [before, name, body, name, body, ...]
    body = "".join(b for name, b in zip(sections[1::2], sections[2::2])
                   if name in ("project", "project.optional-dependencies"))
    return re.findall(r'"([A-Za-z0-9_.\-\[\]]+\s*>=[^"]+)"', body)


def constraints(reqs: list[str]) -> list[str]:
    pins = {}
    for req in reqs:
        m = re.fullmatch(r"\s*([A-Za-z0-9_.\-]+)(\[[^\]]*\])?\s*>=\s*([0-9][^,;\s]*).*", req)
        if m is None:
            raise SystemExit(f"tools/lower_bounds.py: no lower bound in {req!r}")
        name, version = m.group(1).lower(), m.group(3)
        if name in pins and pins[name] != version:
            raise SystemExit(f"tools/lower_bounds.py: {name} has two lower bounds, {pins[name]} and {version}")
        pins[name] = version
    return [f"{name}=={version}" for name, version in sorted(pins.items())]


if __name__ == "__main__":
    path = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent / "pyproject.toml")
    print("\n".join(constraints(requirements(path.read_text()))))
