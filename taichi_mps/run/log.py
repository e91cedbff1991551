"""A run's log: the lines the console shows (``echo``) and ``run.log`` keeps, and its warnings.

A warning that can recur every step (a CG short of its tolerance, pinned groups) is logged the first
``REPEATED_WARNINGS_SHOWN`` times, then only counted; the summary adds one line with the count and the
steps of the first and last, so a run of 25,000 such steps writes a summary of a few lines.
"""
from __future__ import annotations

import sys
from pathlib import Path

#: warnings that can recur every step are logged this many times each, then counted
REPEATED_WARNINGS_SHOWN = 5


class RunLog:
    def __init__(self, warnings: list[str], echo: bool = False):
        #: every warning of the run, the scene's first (``summary.json`` keeps them)
        self.warnings = warnings
        self.echo = echo
        self._file = None
        #: per kind of warning that can recur every step: its count and first and last step
        self._repeated: dict[str, dict[str, int]] = {}

    def open(self, path: Path, append: bool = False):
        self._file = open(path, "a" if append else "w")

    def line(self, message: str):
        if self.echo:
            print(message, file=sys.stderr, flush=True)
        if self._file is not None:
            self._file.write(message + "\n")
            self._file.flush()

    def warn(self, message: str):
        self.warnings.append(message)
        self.line("warning: " + message)

    def warn_each_step(self, kind: str, message: str, step: int):
        """A warning that can recur every step, ``kind`` naming it (see the module docstring)."""
        seen = self._repeated.setdefault(kind, {"count": 0, "first": step, "last": step})
        seen["count"] += 1
        seen["last"] = step
        if seen["count"] <= REPEATED_WARNINGS_SHOWN:
            self.warn(message)
        if seen["count"] == REPEATED_WARNINGS_SHOWN:
            self.line(f"warning: {kind}: {REPEATED_WARNINGS_SHOWN} steps so far; further ones are counted in the "
                      "summary")

    def repeated_lines(self) -> list[str]:
        return [f"{kind}: {seen['count']} steps in all, steps {seen['first']} to {seen['last']} (the first "
                f"{REPEATED_WARNINGS_SHOWN} listed above)"
                for kind, seen in self._repeated.items() if seen["count"] > REPEATED_WARNINGS_SHOWN]

    def close(self):
        if self._file is not None:
            self._file.close()
            self._file = None
