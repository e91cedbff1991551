"""The documentation the code generates or relies on is up to date and self-contained."""
import re
import subprocess
import sys
import typing
from pathlib import Path

from pydantic import BaseModel

from taichi_mps.scene.schema import Scene

ROOT = Path(__file__).resolve().parents[2]


def _models(annotation):
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [m for arg in typing.get_args(annotation) for m in _models(arg)]


def _fields(model, prefix=""):
    for name, field in model.model_fields.items():
        yield prefix + name, field
        for sub in _models(field.annotation):
            yield from _fields(sub, prefix + name + ".")


def test_the_scene_reference_is_generated_from_the_schema_and_up_to_date():
    """docs/guide/scene-reference.md is what tools/scene_reference.py makes of today's schema."""
    r = subprocess.run([sys.executable, "tools/scene_reference.py", "--check"], cwd=ROOT, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr


def test_every_scene_key_has_a_description():
    missing = [key for key, field in _fields(Scene) if not field.description]
    assert missing == []


def test_no_file_cites_documents_outside_the_repository():
    """A user's clone has only this repository: the code and docs cite docs/ pages, not design notes kept
    beside it."""
    files = subprocess.run(["git", "ls-files", "*.py", "*.md", "*.yaml"], cwd=ROOT, capture_output=True,
                           text=True).stdout.split()
    cited = [f for f in files
             if re.search(r"\b(DESIGN|REFERENCE)\.md\b|\.\./shared", (ROOT / f).read_text())]
    assert cited == [] or cited == ["tests/unit/test_docs.py"]


def test_relative_links_in_the_docs_resolve():
    broken = []
    for page in [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]:
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", page.read_text()):
            if "://" in target or target.startswith("mailto:"):
                continue
            if not (page.parent / target).exists():
                broken.append(f"{page.relative_to(ROOT)} -> {target}")
    assert broken == []


def test_the_readmes_first_scene_is_the_shipped_one_and_loads():
    import yaml

    from taichi_mps.scene_checks.problems import load_scene

    text = (ROOT / "README.md").read_text()
    block = re.findall(r"```yaml\n(.*?)```", text, flags=re.S)[0]
    assert yaml.safe_load(block) == yaml.safe_load((ROOT / "scenes" / "first_tank.yaml").read_text())
    load_scene(ROOT / "scenes" / "first_tank.yaml")


def test_the_readme_is_a_front_door():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert len(lines) <= 250
    assert "make demo" in "\n".join(lines[:20]) and "make test" in "\n".join(lines[:20])
