"""Save and restore the full state of a run (``checkpoints/latest.npz`` in the run directory).

A checkpoint holds everything the next step reads: positions, velocities, the last two pressures (the
CG warm start) and the neighbour lists built during the last step (the viscous term of the next step uses them),
plus the run's clock and statistics.  Restoring it and stepping on is bit-identical to never stopping
when the model runs its loops serially (``--deterministic``).  Files are written to a temporary name and
renamed, so a kill at any moment leaves the previous checkpoint intact.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from taichi_mps.errors import ConfigError
from taichi_mps.geometry.lattice import FLUID
from taichi_mps.scene_checks.problems import load_scene

FORMAT_VERSION = 1


#: columns of the "bodies" array: state (6), acceleration (3), load (3), interval load impulse (3) and its time
BODY_ROW = 16


def checkpoint_path(run_dir: Path) -> Path:
    return Path(run_dir) / "checkpoints" / "latest.npz"


def capture(sim, state: dict = None) -> dict:
    """Numpy copies of the state (used for checkpoints and for the 'last good state'); ``state``, a
    copy of this step's particle state already taken, saves copying positions, velocities, pressure."""
    m = sim.model
    if state is None:
        state = m.state()
    return {
        "position": state["position"],
        "velocity": state["velocity"],
        "pressure": state["pressure"],
        **m.state_dict(),
        "time": np.float64(m.time),
        "step": np.int64(m.step_count),
        "cg_iterations": np.asarray(sim._cg_iterations, dtype=np.int64),
        "dt_taken": np.asarray(sim._dt_taken, dtype=np.float64),
        "max_speed": np.float64(m.max_speed),
        "cg_residual_max": np.float64(sim._cg_residual_max),
        "wall_time_s": np.float64(sim._wall_time),
        "n_particles": np.int64(m.n),
        "format_version": np.int64(FORMAT_VERSION),
        "bodies": np.array([np.concatenate([b.state, b.acceleration, b.load, b.load_impulse, [b.load_time]])
                            for b in m.bodies]).reshape(-1, BODY_ROW),
        "parameters": np.asarray(json.dumps(sim.scene.model_dump(mode="json"), sort_keys=True)),
        **({"tank_load": sim.tank_load.saved()} if getattr(sim, "tank_load", None) is not None else {}),
    }


def write(run_dir: Path, state: dict) -> Path:
    path = checkpoint_path(run_dir)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name("latest.tmp.npz")
    with open(tmp, "wb") as f:
        np.savez(f, **state)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)
    return path


def read(run_dir: Path) -> dict:
    path = checkpoint_path(run_dir)
    if not path.is_file():
        raise FileNotFoundError(f"no checkpoint in {run_dir} (expected {path})")
    with np.load(path) as data:
        state = {k: data[k] for k in data.files}
    if int(state["format_version"]) != FORMAT_VERSION:
        raise ValueError(f"checkpoint {path} has format {int(state['format_version'])}, expected {FORMAT_VERSION}")
    return state


def restore(sim, state: dict):
    """Load ``state`` into the simulation's model and clock."""
    m = sim.model
    if int(state["n_particles"]) != m.n:
        raise ValueError(f"checkpoint has {int(state['n_particles'])} particles, the scene builds {m.n}")
    m.load_state_dict(state)
    saved = state.get("bodies", np.zeros((0, BODY_ROW)))
    if len(saved) != len(m.bodies):
        raise ValueError(f"checkpoint has {len(saved)} bodies, the scene has {len(m.bodies)}")
    for body, row in zip(m.bodies, saved):
        body.state[:] = row[:6]
        body.acceleration[:] = row[6:9]
        body.load[:] = row[9:12]
        if len(row) >= BODY_ROW:      # older checkpoints (12 columns) hold no interval sums
            body.load_impulse[:] = row[12:15]
            body.load_time = float(row[15])
        m.place_body(body)
    m.time = float(state["time"])
    m.step_count = int(state["step"])
    sim._cg_iterations = [int(v) for v in state["cg_iterations"]]
    sim._dt_taken = [float(v) for v in state.get("dt_taken", [])]
    if "max_speed" in state:            # the adaptive step of the next step is read from it
        m.max_speed = float(state["max_speed"])
    else:
        fluid = m.particles.kind == FLUID
        m.max_speed = float(np.linalg.norm(state["velocity"][fluid], axis=1).max(initial=0.0))
    if "tank_load" in state and getattr(sim, "tank_load", None) is not None:
        sim.tank_load.load(state["tank_load"])
    sim._cg_residual_max = float(state["cg_residual_max"])
    sim._wall_time = float(state["wall_time_s"])


def scene_mismatch(sim, state: dict) -> list[str]:
    """Dotted keys whose value differs between the checkpoint's scene and this one (``time.end`` and
    ``output.*`` may change on resume).

    The checkpoint's scene is read through today's schema first, so a key added to the schema since the
    checkpoint was written counts as its default there (a newer version resumes an older run unless the
    scene sets that key to something else); a key since removed is reported."""
    old = json.loads(str(state["parameters"]))
    try:
        old = load_scene(old).model_dump(mode="json")
    except ConfigError:
        pass            # removed or renamed keys: compared as written, and reported below
    new = sim.scene.model_dump(mode="json")
    out = []

    def walk(a, b, prefix):
        if isinstance(a, dict) and isinstance(b, dict):
            for k in sorted(set(a) | set(b)):
                walk(a.get(k), b.get(k), f"{prefix}.{k}" if prefix else k)
        elif a != b and prefix != "time.end" and not prefix.startswith("output"):
            out.append(f"{prefix}: checkpoint {a!r}, scene {b!r}")

    walk(old, new, "")
    return out
