"""A run: a model advanced to ``time.end`` with a fixed ``dt`` (or an adaptive, Courant-limited one), with
writers and callbacks on schedules.

``Simulation`` owns the output side (run directory, progress line, summary); ``MPSModel`` owns the
physics.  Use it from scripts::

    sim = Simulation.from_file("scenes/still_water.yaml", overrides={"time.end": 0.5})
    sim.add_callback(lambda s: print(s.time), interval=0.1)
    sim.run()
    state = sim.state()            # numpy copies: position, velocity, pressure, ...
"""
from __future__ import annotations

import contextlib
import math
import os
import re
import signal
import sys
import threading
import time as _time
from pathlib import Path
from typing import Callable, Optional

import numpy as np
import taichi as ti

from taichi_mps.analysis.run import analyze_run
from taichi_mps.errors import ConfigError, DivergenceError
from taichi_mps.io import run_dir
from taichi_mps.io.files import write_json_atomic, write_text_atomic
from taichi_mps.mps.loops import LoopPolicy
from taichi_mps.mps.model import MPSModel
from taichi_mps.run import checkpoint, frontend_cache
from taichi_mps.run.log import RunLog
from taichi_mps.run.recorders import Recorders
from taichi_mps.run.schedule import Schedule, next_step
from taichi_mps.run.summary import run_summary
from taichi_mps.run.tank_load import TankLoad
from taichi_mps.scene.overrides import apply_overrides, scene_yaml
from taichi_mps.scene.schema import Scene
from taichi_mps.scene_checks.problems import load_scene, validate
from taichi_mps.scene_checks.warnings import scene_warnings
from taichi_mps.setup.particles import build_particles
from taichi_mps.viz.plots import plot_run
from taichi_mps.viz.render import phases_image, render_state, renderer_for, save_png, save_snapshot, write_video

_ARCHS = {"cpu": "cpu", "cuda": "cuda", "vulkan": "vulkan"}


def init_taichi(arch: str = "cpu", threads: Optional[int] = None):
    """(Re)initialise Taichi in float64 with the offline kernel cache on, its frontend's source reads
    and excerpts memoised (:mod:`taichi_mps.frontend_cache`), and Taichi's own control-flow-graph
    optimisation of its IR off (``cfg_optimization``: store forwarding and dead-store elimination
    across the kernel, which LLVM does again after it): it cuts the cold compile by about a third and
    changes neither the step's cost nor its results (docs/performance.md).
    ``TAICHI_MPS_CFG_OPTIMIZATION=1`` turns it back on."""
    global _generation, _settings
    frontend_cache.install()
    kwargs = dict(arch=getattr(ti, _ARCHS[arch]), default_fp=ti.f64, offline_cache=True, log_level=ti.WARN,
                  cfg_optimization=os.environ.get("TAICHI_MPS_CFG_OPTIMIZATION", "0") == "1")
    if threads:
        kwargs["cpu_max_num_threads"] = int(threads)
    with contextlib.redirect_stdout(sys.stderr):          # Taichi's "Starting on arch" line: not output
        ti.init(**kwargs)
    _generation += 1
    _settings = (arch, threads)
    return running_arch()


RELEASED = ("this Simulation's Taichi fields were released when Taichi was initialised again (another Simulation "
            "with other arch or threads than {}, or init_taichi): build it again; Simulations with the same arch "
            "and threads share Taichi")

#: how many times Taichi was (re)initialised in this process, and with which (arch, threads) last: a
#: re-initialisation releases every field, so a Simulation remembers the generation it was built in
_generation = 0
_settings = None


def ensure_taichi(arch: str = "cpu", threads: Optional[int] = None) -> str:
    """Taichi as :func:`init_taichi` sets it up, initialised only if it is not yet with these settings: a
    second Simulation in a process (a notebook) then leaves the first one's fields in place."""
    if _settings == (arch, threads) and _generation > 0:
        return running_arch()
    return init_taichi(arch, threads)


def running_arch() -> str:
    """The backend Taichi runs on now, in ``--arch``'s words (``cpu``, ``cuda``, ``vulkan``): where the
    one asked for is missing (no GPU, no driver) Taichi falls back to the CPU."""
    arch = ti.lang.impl.current_cfg().arch
    return "cpu" if arch in (ti.x64, ti.arm64) else str(arch).split(".")[-1]


DETERMINISTIC_ON_GPU = ("--deterministic on {!r}: every loop runs on one GPU thread, far slower than the CPU; "
                        "bit-identical runs are a CPU feature")


def loop_policy(loops: Optional[str], arch: str, particles, deterministic: bool) -> LoopPolicy:
    """The model's loop policy: ``loops`` where it names one (``gpu`` on a CPU: how the tests check the
    GPU path's loops), else the backend's; ``deterministic``: every loop serial, in particle order."""
    if loops is not None:
        return LoopPolicy.named(loops)
    return LoopPolicy.for_backend(arch, particles.kind.size, deterministic)


class Simulation:
    """Advance ``scene`` with its ``dt`` (fixed, or adaptive with ``time.adaptive``); write the run
    directory if ``out_dir`` is given."""

    def __init__(self, scene: Scene, out_dir: Optional[str | Path] = None, arch: str = "cpu",
                 threads: Optional[int] = None, echo: bool = False, deterministic: bool = False,
                 resume: bool = False, frames: bool = True, overwrite: bool = False, loops: Optional[str] = None):
        self.scene = scene
        if out_dir is not None:
            if resume:
                if not checkpoint.checkpoint_path(Path(out_dir)).is_file():
                    raise ConfigError([("--resume", str(out_dir), "no checkpoint there (checkpoints/latest.npz): "
                                        "not a run directory, or a run that wrote none")], subject="run directory")
            else:
                run_dir.prepare_new(Path(out_dir), overwrite)
        #: the backend asked for and the one Taichi runs on (the CPU where a GPU backend is missing)
        self.arch_requested = arch
        self.threads = threads
        self.echo = echo
        self.deterministic = deterministic
        self.arch = ensure_taichi(arch, threads)
        self._generation = _generation
        self._settings = (arch, threads)
        self.particles = build_particles(scene)
        self.model = MPSModel(scene, self.particles, loops=loop_policy(loops, self.arch, self.particles, deterministic))
        self.dt = scene.time.dt
        self.stop_time = scene.time.end
        self.out_dir = Path(out_dir) if out_dir is not None else None
        self.status = "created"

        self.warnings: list[str] = list(scene_warnings(scene))
        if self.arch != arch:
            self.warnings.insert(0, f"arch = {arch!r}: not available on this machine; Taichi fell back to "
                                    f"{self.arch!r}, so this run's timings are the {self.arch.upper()}'s")
        if deterministic and self.arch != "cpu":
            self.warnings.insert(0, DETERMINISTIC_ON_GPU.format(self.arch))
        self.diagnosis: Optional[str] = None
        self.runlog = RunLog(self.warnings, echo)
        self.callbacks: list[tuple[Callable, int]] = []
        self._cg_iterations: list[int] = []
        self._cg_residual_max = 0.0
        self._wall_time = 0.0
        #: the step count this process started from (non-zero after ``resume``); ``_wall_time`` and the
        #: CG statistics cover the steps since then
        self._steps_at_start = 0
        self._dt_taken: list[float] = []
        self._courant_warned = False
        #: a moving tank (tank.motion): the fluid's load on it
        self.tank_load = None
        if self.model.tank_motion is not None:
            self.tank_load = TankLoad(scene, self.particles, self.model.tank_motion, self.model.particle_area)
        #: the histories at the output interval, and the CSV files once the run directory is open
        self.records = Recorders(scene, self.model, self.tank_load)
        self._make_schedules()
        self.frames = frames and out_dir is not None
        self.renderer = None
        self.frame_time_s = 0.0
        #: the colour range of the frames drawn so far, per quantity (render_state widens and keeps it)
        self._colour_ranges: dict = {}
        self.frame_count = 0
        self._last_good = None
        self._stop_requested = None
        self._state_copy = None
        self._state_step = -1
        self.resumed_from = None
        #: the end-of-run analysis (:meth:`finish`), or None
        self.analysis = None
        if self.out_dir is not None:
            (self.out_dir / "snapshots").mkdir(parents=True, exist_ok=True)
            if self.frames:

                (self.out_dir / "frames").mkdir(parents=True, exist_ok=True)
                self.renderer = renderer_for(scene, self.model.n)
        if resume:
            if self.out_dir is None:
                raise ConfigError([("--resume", None, "needs the run directory to resume")])
            self._resume()
            self._make_schedules()
        else:
            if self.out_dir is not None:
                self._open_outputs()
            self._record_outputs()
            self._write_frame()
        self._last_good = checkpoint.capture(self)

    @classmethod
    def from_file(cls, path: str | Path, overrides: Optional[dict] = None, **kwargs) -> "Simulation":
        return cls(load_scene(path, overrides), **kwargs)

    # ------------------------------------------------------------------ state and schedules
    def _check_alive(self):
        if self._generation != _generation:
            raise RuntimeError(RELEASED.format(self._settings))

    @property
    def time(self) -> float:
        return self.model.time

    @property
    def steps(self) -> int:
        return self.model.step_count

    def state(self) -> dict:
        """Numpy copies of the particle state (positions, velocities, pressure, number density, ...)."""
        self._check_alive()
        return self.model.state()

    def _current_state(self) -> dict:
        """One numpy copy per step, shared by the writers that fall on the same step (read-only use)."""
        if self._state_step != self.steps or self._state_copy is None:
            self._state_copy = self.model.state()
            self._state_step = self.steps
        return self._state_copy

    def histories(self) -> dict[str, np.ndarray]:
        """Gauge histories sampled at the output interval, as numpy arrays keyed by gauge name."""
        return self.records.gauge_arrays()

    @property
    def tank_history(self) -> dict[str, list]:
        """``tank.csv``'s columns at the output interval (a moving tank)."""
        return self.records.tank_history

    def add_callback(self, fn: Callable[["Simulation"], None], interval: Optional[float] = None):
        """Call ``fn(sim)`` every ``interval`` seconds of simulated time (every step if None)."""
        self.callbacks.append((fn, Schedule(interval, self.dt, self.adaptive, self.time)))

    @property
    def adaptive(self) -> bool:
        return self.scene.time.adaptive

    def _make_schedules(self, anchor: bool = False):
        """The writers' and callbacks' schedules; ``anchor``: counted from the current step (after a
        change of dt), not from step 0."""
        out, now = self.scene.output, self.time
        step = self.steps if anchor else None
        self._outputs = Schedule(out.interval, self.dt, self.adaptive, now, step)
        self._frames = Schedule(out.frames.interval, self.dt, self.adaptive, now, step)
        self._checkpoints = Schedule(out.checkpoint_interval, self.dt, self.adaptive, now, step)
        self.callbacks = [(fn, Schedule(s.interval, self.dt, self.adaptive, now, step)) for fn, s in self.callbacks]

    def next_dt(self, target: float = math.inf) -> float:
        """The next step (:func:`~taichi_mps.run.schedule.next_step`), landing on the next output, frame,
        checkpoint or callback time or on ``target``."""
        events = [target, self._outputs.next_time, self._frames.next_time, self._checkpoints.next_time]
        dt, self.model.dt_limit = next_step(self.scene.time, self.scene.spacing, self.model.max_speed, self.time,
                                            events + [s.next_time for _, s in self.callbacks], self.steps)
        return dt

    # ------------------------------------------------------------------ changing parameters between runs
    #: keys that take effect at the next step; everything else is compiled into the kernels
    RUNTIME_KEYS = ("time.dt", "time.end", "time.adaptive", "time.courant", "time.dt_min", "solver.tolerance",
                    "solver.max_iterations", "wavemaker.height", "wavemaker.period", "bodies[i].mass",
                    "bodies[i].inertia", "bodies[i].free", "sponges[i].strength", "output.*")

    def set_parameter(self, key: str, value):
        """Change a parameter between ``run`` calls, e.g. ``sim.set_parameter("wavemaker.height", 0.04)``.

        Allowed: ``time.dt``, ``time.end``, ``time.adaptive``, ``.courant``, ``.dt_min``, ``solver.tolerance``,
        ``solver.max_iterations``, ``wavemaker.height``
        and ``wavemaker.period`` (the piston continues from its current phase-free formula, so a change makes
        a jump unless made at a zero of the motion), ``bodies[i].mass``, ``.inertia``, ``.free``,
        ``sponges[i].strength`` and any ``output.*`` key.  Physical constants, the discretisation and the
        geometry are compiled into the kernels or the particles: changing them needs a new Simulation
        (:class:`ConfigError` says so).  The new scene is validated as a whole; ``summary.json`` records it."""


        scene = validate(apply_overrides(self.scene.model_dump(mode="json"), {key: value}))   # unknown keys, bad values
        generic = re.sub(r"\[\d+\]", "[i]", key)
        allowed = generic in self.RUNTIME_KEYS or generic.startswith("output.")
        if not allowed:
            raise ConfigError([(key, value, "fixed for the life of a Simulation (compiled into the kernels or the "
                                "particles); build a new Simulation to change it. Changeable: "
                                + ", ".join(self.RUNTIME_KEYS))])
        self.scene = scene
        self.model.apply_scene(scene)
        self.dt = scene.time.dt
        self.stop_time = scene.time.end
        self._make_schedules(anchor=True)
        self.log(f"parameter {key} = {value!r} from t = {self.time:.6g} s")
        self.write_summary()

    # ------------------------------------------------------------------ outputs
    def log(self, message: str):
        self.runlog.line(message)

    def _open_outputs(self):
        self.out_dir.mkdir(parents=True, exist_ok=True)
        write_text_atomic(self.out_dir / run_dir.SCENE_FILE, scene_yaml(self.scene))
        self.runlog.open(self.out_dir / "run.log")
        self.records.open(self.out_dir)
        c = self.particles.count
        self.log(f"scene {self.scene.name}: {c['fluid']} fluid, {c['wall']} wall, {c['dummy']} dummy particles; "
                 f"dt = {self.dt}, end = {self.stop_time}")
        for w in self.warnings:             # the scene's (those of `check`) and the backend's
            self.log("warning: " + w)
        self.write_summary()

    def _resume(self):
        try:
            state = checkpoint.read(self.out_dir)
        except (FileNotFoundError, ValueError) as exc:
            raise ConfigError([("--resume", str(self.out_dir), str(exc))], subject="run directory") from None
        mismatch = checkpoint.scene_mismatch(self, state)
        if mismatch:
            raise ConfigError([("--resume", str(self.out_dir), "the scene differs from the checkpoint's: "
                                + "; ".join(mismatch[:5]))])
        checkpoint.restore(self, state)
        self.resumed_from = self.time
        self._steps_at_start = self.steps
        self.records.reopen(self.out_dir, self.time + 0.5 * self.dt)
        if self.tank_load is not None and self.tank_load.saved().size == 0:
            self.tank_load.reset(self._current_state(), self.time)   # a checkpoint without the previous row's moments
        self.runlog.open(self.out_dir / "run.log", append=True)
        self.log(f"resumed from the checkpoint at t = {self.time:.6g} s (step {self.steps})")
        self.write_summary()

    def render_frame(self, colour_by: str = "speed", width: Optional[int] = None) -> np.ndarray:
        """The current state as an RGB array (height, width, 3), as the frames are drawn."""

        renderer = self.renderer
        if renderer is None or (width and width != renderer.width):
            renderer = renderer_for(self.scene, self.model.n, width)
            if self.renderer is None:
                self.renderer = renderer
        return render_state(renderer, self.scene, self._current_state(), self.time, colour_by,
                            ranges=self._colour_ranges)

    def _write_frame(self):
        """Snapshot (always, with a run directory) and frame (unless frames are off) at the frame interval."""
        if self.out_dir is None:
            return

        t0 = _time.perf_counter()
        if self.adaptive:
            index = int(round(self.time / self.scene.output.frames.interval))
        else:
            index = int(round(self.steps / self._frames.every))
        save_snapshot(self.out_dir / "snapshots" / f"snapshot_{index:05d}.npz", self._current_state(), self.time)
        if self.frames:
            save_png(self.out_dir / "frames" / f"frame_{index:05d}.png", self.render_frame())
        self.frame_time_s += _time.perf_counter() - t0
        self.frame_count += 1

    def finish(self):
        """Video and plots from what the run wrote (called by the CLI at the end of a run)."""
        if self.out_dir is None:
            return

        if self.frames:
            video = write_video(self.out_dir, 1.0 / self.scene.output.frames.interval)
            if video:
                self.log(f"video: {video}")
                if not self.scene.output.frames.keep:
                    frames = list((self.out_dir / "frames").glob("frame_*.png"))
                    for frame in frames:
                        frame.unlink()
                    self.log(f"frames: {len(frames)} PNGs deleted (output.frames.keep: false; render redraws them)")
        for path in plot_run(self.out_dir, self.scene):
            self.log(f"plot: {path}")
        if self.model.bodies or self.tank_load is not None or self.scene.wavemaker is not None:
            self._finish_analysis()
        if self.frame_count:
            what = "frames" if self.frames else "snapshots (no frames rendered)"
            cost = "snapshot + render + PNG" if self.frames else "snapshot"
            self.log(f"{what}: {self.frame_count}, {self.frame_time_s / self.frame_count * 1e3:.1f} ms each "
                     f"({cost}); steps: {self._wall_time / max(self.steps - self._steps_at_start, 1) * 1e3:.2f} ms each")

    def _finish_analysis(self):
        """``analyze`` at the end of a run with bodies, waves or a moving tank (the waves, roll analyses and
        plots; the sloshing against theory; :attr:`analysis` keeps the result), and with bodies in regular
        waves the phase image."""

        try:
            self.analysis = analyze_run(self.out_dir, self.scene)
            self.log(f"analysis: {self.out_dir / 'analysis.json'}")
            w = self.scene.incident_waves
            if (self.model.bodies and w is not None and w.wave == "regular"
                    and self.time >= w.period + self.scene.output.frames.interval):
                self.log(f"phases: {phases_image(self.out_dir, self.scene)}")
        except Exception as exc:          # an analysis problem must not fail a finished run
            self._warn(f"end-of-run analysis failed: {exc}")

    def write_checkpoint(self, state: Optional[dict] = None):
        """Write ``checkpoints/latest.npz`` (the current state, or a captured one)."""
        if self.out_dir is not None:
            path = checkpoint.write(self.out_dir, state if state is not None else checkpoint.capture(self))
            self.log(f"checkpoint at t = {float((state or {}).get('time', self.time)):.6g} s: {path}")

    def _record_outputs(self):
        self.records.record(self.time, self._current_state())

    def mooring_histories(self) -> dict[str, dict[int, dict[str, np.ndarray]]]:
        """Per moored body, per line (numbered as in its ``moorings``): the columns of ``moorings.csv``
        (t, tension, length, Fx, Fy, M) as arrays, kept whether or not the run writes a directory."""
        return self.records.mooring_arrays()

    def body_histories(self) -> dict[str, dict[str, np.ndarray]]:
        """Per body: the columns of ``bodies.csv`` (t, x, y, theta_deg, u, v, omega, Fx, Fy, M_B) as arrays."""
        return self.records.body_arrays()

    def summary(self) -> dict:
        return run_summary(self)

    def write_summary(self):
        if self.out_dir is not None:
            write_json_atomic(self.out_dir / "summary.json", self.summary())

    def close(self):
        self.records.close()
        self.runlog.close()

    # ------------------------------------------------------------------ the loop
    def _warn(self, message: str):
        self.runlog.warn(message)

    def run(self, until: Optional[float] = None, steps: Optional[int] = None) -> str:
        """Advance to ``until`` (default ``time.end``) or by ``steps``; returns the status
        (``completed``, ``diverged`` or ``interrupted``).  May be called again to continue."""
        self._check_alive()
        target = self.stop_time if until is None else until
        if steps is None and not self.adaptive:
            steps = max(0, int(round((target - self.time) / self.dt)))
        elif steps is not None:
            target = math.inf
        self.status = "running"
        start = _time.perf_counter()
        last_progress = start
        progress_every = self.scene.output.progress_interval_s
        steps_at_progress, time_at_progress = self.steps, self.time
        first_step = self.steps + 1
        total_steps = self.steps + steps if steps is not None else None
        courant_warning = max(0.2, 1.25 * self.scene.time.courant) if self.adaptive else 0.2
        previous_handlers = _catch_stop_signals(self)
        try:
            while (self.steps < total_steps if total_steps is not None
                   else self.time < target - 1e-9 * self.dt):
                if self._stop_requested:
                    raise KeyboardInterrupt
                dt = self.next_dt(target)
                self.model.step(dt)
                if self.steps == first_step:       # the first step of a run compiles: the rate starts after it
                    last_progress, steps_at_progress, time_at_progress = _time.perf_counter(), self.steps, self.time
                self._dt_taken.append(dt)
                self._cg_iterations.append(self.model.last_cg_iterations)
                self._cg_residual_max = max(self._cg_residual_max, self.model.last_cg_residual)
                if self.model.last_cg_residual > self.scene.solver.tolerance * 1.0001:
                    self.runlog.warn_each_step(
                        "CG short of the tolerance",
                        f"step {self.steps}: CG stopped at relative residual {self.model.last_cg_residual:.3g} "
                        f"after {self.model.last_cg_iterations} iterations (tolerance {self.scene.solver.tolerance})",
                        self.steps)
                if self.model.last_courant > courant_warning and not self._courant_warned:
                    self._courant_warned = True
                    c = self.model.last_courant
                    below = dt * courant_warning / c
                    below = math.floor(below / 10 ** math.floor(math.log10(below) - 1)) * 10 ** math.floor(math.log10(below) - 1)
                    advice = ("" if self.adaptive else f": time.dt = {below:.2g} s, or time.adaptive: true, keeps it under")
                    self._warn(f"t = {self.time:.4g} s: Courant number {c:.4g} above {courant_warning:.3g}{advice}")
                if self.model.last_floating_groups:
                    self.runlog.warn_each_step(
                        "pinned PPE groups",
                        f"step {self.steps}: {self.model.last_floating_groups} PPE unknowns in groups with no "
                        "free-surface neighbour were pinned", self.steps)
                output_due = self._outputs.due(self.steps, self.time)
                if output_due:
                    self._record_outputs()
                    self._last_good = checkpoint.capture(self, self._current_state())
                if self._frames.due(self.steps, self.time):
                    self._write_frame()
                if self._checkpoints.due(self.steps, self.time):
                    self.write_checkpoint(self._last_good if output_due else None)
                for fn, schedule in self.callbacks:
                    if schedule.due(self.steps, self.time):
                        fn(self)
                now = _time.perf_counter()
                if now - last_progress >= progress_every:
                    self.log(_progress_line(self, now - last_progress, self.steps - steps_at_progress,
                                            self.time - time_at_progress, total_steps, target))
                    last_progress, steps_at_progress, time_at_progress = now, self.steps, self.time
            self.status = "completed"
        except DivergenceError as exc:
            self.status = "diverged"
            self.diagnosis = exc.diagnosis
            self.log("diverged: " + exc.diagnosis)
            if self._last_good is not None:
                self.write_checkpoint(self._last_good)      # the last good state, at the last output
        except KeyboardInterrupt:
            self.status = "interrupted"
            self.log(f"interrupted at t = {self.time:.5g} s")
            self.write_checkpoint()
        finally:
            _restore_signal_handlers(previous_handlers)
            self._stop_requested = None
            self._wall_time += _time.perf_counter() - start
            for line in self.runlog.repeated_lines():
                self.log("warning: " + line)
            self.write_summary()
        return self.status


def _catch_stop_signals(sim):
    """SIGINT and SIGTERM finish the current step, then stop ``sim`` with a checkpoint (main thread only);
    returns the handlers they replace."""
    if threading.current_thread() is not threading.main_thread():
        return None
    sim._stop_requested = None

    def request_stop(signum, frame):
        sim._stop_requested = signum

    return {sig: signal.signal(sig, request_stop) for sig in (signal.SIGINT, signal.SIGTERM)}


def _restore_signal_handlers(previous):
    for sig, handler in (previous or {}).items():
        signal.signal(sig, handler)


def _progress_line(sim, wall: float, steps: int, simulated: float, total_steps: Optional[int], target: float) -> str:
    """The progress line: simulated time, steps/s, CG iterations, Courant number (and dt), ETA."""
    rate = steps / wall
    if total_steps is not None:
        eta = (total_steps - sim.steps) / rate if rate > 0 else math.inf
        where = f"step {sim.steps:7d}/{total_steps}"
    else:
        eta = (target - sim.time) / (simulated / wall) if simulated > 0 else math.inf
        where = f"step {sim.steps:7d}  dt {sim._dt_taken[-1]:.3g} s"
    return (f"t = {sim.time:8.4f} s  {where}  {rate:7.1f} steps/s  CG {sim.model.last_cg_iterations:4d} it  "
            f"Courant {sim.model.last_courant:.3f}  ETA {_minutes(eta)}")


def _minutes(seconds: float) -> str:
    """``1 h 02 min``, ``12 min 05 s`` or ``45 s``."""
    if not math.isfinite(seconds):
        return "unknown"
    s = int(round(seconds))
    if s >= 3600:
        return f"{s // 3600} h {s % 3600 // 60:02d} min"
    if s >= 60:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s} s"
