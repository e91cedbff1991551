"""When things happen in a run: the schedules of its outputs, frames, checkpoints and callbacks, and the step.

With a fixed step a schedule fires every ``round(interval / dt)`` steps; with ``time.adaptive`` the step is
``min(time.dt, courant * dp / max speed)``, cut to land exactly on the next scheduled time.
"""
from __future__ import annotations

import math
from typing import Optional

from taichi_mps.errors import DivergenceError


class Schedule:
    """Every ``interval`` seconds of simulated time (every step when ``interval`` is None).

    With a fixed step it fires every ``round(interval / dt)`` steps, counted from step 0, or, given
    ``step`` (the step count at ``now``, after a change of dt), from the step nearest the next time
    ``k * interval``; with an adaptive step it fires at the times ``k * interval``, which the step is cut
    to land on exactly (:meth:`Simulation.next_dt`)."""

    def __init__(self, interval: Optional[float], dt: float, adaptive: bool, now: float = 0.0,
                 step: Optional[int] = None):
        self.interval = interval
        self.adaptive = adaptive
        self.every = 1 if interval is None else max(1, int(round(interval / dt)))
        self.next_time = math.inf if interval is None else (math.floor(now / interval + 1e-9) + 1) * interval
        self.origin = 0
        if step is not None and interval is not None:
            self.origin = (step + max(1, int(round((self.next_time - now) / dt)))) % self.every

    def due(self, step: int, time: float) -> bool:
        """Whether the schedule fires after ``step`` at ``time`` (call once per step)."""
        if self.interval is None:
            return True
        if not self.adaptive:
            return (step - self.origin) % self.every == 0
        if time >= self.next_time - 1e-9 * self.interval:
            self.next_time = (round(time / self.interval) + 1) * self.interval
            return True
        return False


def next_step(time_cfg, spacing: float, max_speed: float, now: float, events: list[float],
              step: int) -> tuple[float, float]:
    """(the next step, the step before it is cut): ``time.dt``, or with ``time.adaptive``
    ``min(time.dt, courant * dp / max speed)`` (the fastest fluid particle after the last step), cut to land
    on the first of ``events`` (the next output, frame, checkpoint, callback or target time); a remainder
    under two steps is split in halves, so no sliver step follows.  Raises :class:`DivergenceError` below
    ``time.dt_min``."""
    if not time_cfg.adaptive:
        return time_cfg.dt, time_cfg.dt
    dt = time_cfg.dt
    if max_speed > 0.0:
        dt = min(dt, time_cfg.courant * spacing / max_speed)
    dt_min = time_cfg.smallest_step
    if dt < dt_min:
        raise DivergenceError(f"step {step}, t = {now:.5g} s: the adaptive step {dt:.3g} s fell below "
                              f"time.dt_min = {dt_min:.3g} s (max speed {max_speed:.3g} m/s)")
    remaining = min(events) - now
    if remaining <= dt * (1.0 + 1e-9):
        return remaining, dt
    if remaining < 2.0 * dt:
        return 0.5 * remaining, dt
    return dt, dt
