"""Scene parsing: a YAML file or mapping, with its ``--set`` overrides, into a typed :class:`Scene`.

Only the schema's own rules (types, ranges, unknown keys) are checked here; the cross-field checks that
need geometry or theory are :mod:`taichi_mps.scene_checks`, and ``load_scene`` there runs both.
"""
from __future__ import annotations

import difflib
import typing
from pathlib import Path
from typing import Any, Optional

import yaml
from pydantic import BaseModel, ValidationError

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


def _section_at(loc: tuple):
    """The schema model that holds the last key of ``loc`` (list indices skipped), or None."""
    model = Scene
    for part in loc[:-1]:
        if isinstance(part, int):
            continue
        field = model.model_fields.get(part)
        if field is None:
            return None
        inner = _models(field.annotation)
        if not inner:
            return None
        model = inner[0]
    return model


def _models(annotation) -> list:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [m for arg in typing.get_args(annotation) for m in _models(arg)]


def _suggestion(loc: tuple) -> str:
    """'; did you mean ...?' for a misspelt key, from the keys its section takes (the standard difflib)."""
    model = _section_at(loc)
    if model is None or not loc or not isinstance(loc[-1], str):
        return ""
    close = difflib.get_close_matches(loc[-1], list(model.model_fields), n=2, cutoff=0.6)
    if not close:
        return f" (this section takes: {', '.join(model.model_fields)})"
    return "; did you mean " + " or ".join(repr(c) for c in close) + "?"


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
            with open(path) as f:                 # a stream, so that YAML's messages name the file
                data = yaml.safe_load(f)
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
                msg = "unknown key" + _suggestion(loc)
            elif err["type"] == "missing":
                msg = "required key is missing"
            problems.append((key, value, msg))
        raise ConfigError(problems) from None
    return scene
