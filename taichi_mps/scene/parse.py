"""Scene parsing: a YAML file or mapping, with its ``--set`` overrides, into a typed :class:`Scene`.

Only the schema's own rules (types, ranges, unknown keys) are checked here; the cross-field checks that
need geometry or theory are :mod:`taichi_mps.scene_checks`, and ``load_scene`` there runs both.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Optional

import yaml
from pydantic import ValidationError

from taichi_mps.errors import ConfigError
from taichi_mps.scene.overrides import apply_overrides
from taichi_mps.scene.schema import Scene


def _dotted(loc: tuple) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def read_scene_data(source: str | Path | dict, overrides: Optional[dict[str, Any]] = None) -> Any:
    """The scene mapping of a YAML path (or an already-parsed mapping) with dotted overrides applied."""
    if isinstance(source, dict):
        data = source
    elif not isinstance(source, (str, Path)):
        raise ConfigError([("<scene>", type(source).__name__, "a scene is a YAML file path or a mapping")])
    else:
        path = Path(source)
        if not path.is_file():
            raise ConfigError([("<scene>", str(path), "no such scene file")])
        try:
            data = yaml.safe_load(path.read_text())
        except yaml.YAMLError as exc:
            raise ConfigError([("<scene>", str(path), f"not valid YAML: {exc}")]) from None
    if overrides:
        if not isinstance(data, dict):
            raise ConfigError([("<scene>", type(data).__name__, "a scene file must be a YAML mapping")])
        data = apply_overrides(data, overrides)
    return data


def parse(data: Any) -> Scene:
    """A scene mapping as a :class:`Scene`, by the schema alone; raise :class:`ConfigError` listing every
    problem, each naming its dotted key."""
    if not isinstance(data, dict):
        raise ConfigError([("<scene>", type(data).__name__, "a scene file must be a YAML mapping")])
    try:
        scene = Scene.model_validate(data)
    except ValidationError as exc:
        problems = []
        for err in exc.errors():
            loc = tuple(err["loc"])
            key = _dotted(loc) or "<scene>"
            value = err.get("input") if err["type"] != "missing" else None
            msg = err["msg"]
            if err["type"] == "extra_forbidden":
                msg = "unknown key"
            elif err["type"] == "missing":
                msg = "required key is missing"
            problems.append((key, value, msg))
        raise ConfigError(problems) from None
    return scene
