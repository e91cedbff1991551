"""Dotted ``--set key=value`` overrides: parsed from the command line and applied to a scene mapping."""
from __future__ import annotations

import copy
import re
from typing import Any

import yaml

from taichi_mps.errors import ConfigError


def _parse_value(text: str) -> Any:
    """Parse the right-hand side of ``--set key=value`` as YAML (numbers, lists, booleans, strings)."""
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError:
        return text


def scene_yaml(scene) -> str:
    """The resolved scene (every key, defaults included) as YAML, what a run keeps as ``scene.yaml``."""
    return ("# the resolved scene of this run (taichi-mps run --resume RUN_DIR reads it back)\n"
            + yaml.safe_dump(scene.model_dump(mode="json"), sort_keys=False))


def apply_overrides(data: dict, overrides: dict[str, Any]) -> dict:
    """Set dotted keys (``a.b.c``, ``bodies[0].mass`` or ``bodies.0.mass``) in a nested dict; returns a
    new dict.  A part of digits alone is a list index, as ``[index]`` is."""

    data = copy.deepcopy(data)
    problems = []
    for key, value in overrides.items():
        parts: list[Any] = []
        for token in key.split("."):
            if token.isdigit() and parts:
                parts.append(int(token))
                continue
            m = re.fullmatch(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)", token)
            if not m:
                problems.append((key, value, "not a dotted key (use section.key, list[index].key or list.index.key)"))
                parts = []
                break
            parts.append(m.group(1))
            parts.extend(int(i) for i in re.findall(r"\[(\d+)\]", m.group(2)))
        if not parts:
            continue
        cur = data
        ok = True
        for part in parts[:-1]:
            if isinstance(part, int):
                if not isinstance(cur, list) or part >= len(cur):
                    ok = False
                    break
                cur = cur[part]
            else:
                if not isinstance(cur, dict):
                    ok = False
                    break
                cur = cur.setdefault(part, {})
        last = parts[-1]
        if ok and isinstance(last, int):
            ok = isinstance(cur, list) and last < len(cur)
        elif ok:
            ok = isinstance(cur, dict)
        if not ok:
            problems.append((key, value, "no such place in the scene to set"))
            continue
        cur[last] = _parse_value(value) if isinstance(value, str) else value
    if problems:
        raise ConfigError(problems)
    return data


def parse_set_arguments(items: list[str]) -> dict[str, Any]:
    """``["a.b=1", ...]`` -> ``{"a.b": "1"}``; values are parsed as YAML when applied."""
    out = {}
    problems = []
    for item in items or []:
        if "=" not in item:
            problems.append(("--set", item, "expected key=value"))
            continue
        k, v = item.split("=", 1)
        out[k.strip()] = v
    if problems:
        raise ConfigError(problems)
    return out
