"""The package's exceptions: a scene that cannot run (:class:`ConfigError`), a run that diverged
(:class:`DivergenceError`).
"""
from __future__ import annotations

from typing import Any


class ConfigError(ValueError):
    """Invalid scene.  ``problems`` is a list of ``(dotted_key, value, message)``."""

    def __init__(self, problems: list[tuple[str, Any, str]], subject: str = "scene"):
        self.problems = problems
        lines = [f"  {key} = {value!r}: {msg}" for key, value, msg in problems]
        super().__init__(f"invalid {subject}:\n" + "\n".join(lines))


class DivergenceError(RuntimeError):
    """The state became unphysical; ``diagnosis`` says what, where and when."""

    def __init__(self, diagnosis: str):
        super().__init__(diagnosis)
        self.diagnosis = diagnosis
