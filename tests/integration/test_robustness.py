"""Deterministic mode, checkpoints, kill-and-resume, signals (issue 6)."""
import csv
import hashlib
import math
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml

SCENE = {"name": "db", "discretisation": {"spacing": 0.01}, "time": {"dt": 0.0005, "end": 0.6},
         "tank": {"length": 0.4, "height": 0.6}, "water": {"blocks": [{"x": [0.0, 0.1], "y": [0.0, 0.2]}]},
         "gauges": [{"name": "front", "type": "front"}, {"name": "h_wall", "type": "column_height", "x": 0.005},
                    {"name": "p_wall", "type": "pressure", "point": [0.0, 0.02]}],
         "output": {"interval": 0.01, "checkpoint_interval": 0.02}}


def _scene(tmp_path, **changes):
    data = json.loads(json.dumps(SCENE))
    for k, v in changes.items():
        section, key = k.split(".")
        data[section][key] = v
    path = tmp_path / f"scene_{abs(hash(json.dumps(data))) % 10**8}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _cmd(scene, *extra):
    return [sys.executable, "-m", "taichi_mps", "run", str(scene), "--quiet", "--deterministic", *extra]


def _digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _rows(path):
    return list(csv.reader(open(path)))


@pytest.fixture(scope="module")
def reference_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("reference")
    scene = _scene(tmp)
    out = tmp / "run"
    r = subprocess.run(_cmd(scene, "--out", str(out)), capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return scene, out


@pytest.mark.slow          # a long run: make test runs it, make test-fast leaves it out
def test_two_deterministic_runs_are_bit_identical(reference_run, tmp_path):
    scene, ref = reference_run
    out = tmp_path / "again"
    r = subprocess.run(_cmd(scene, "--out", str(out)), capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    for name in ("gauges.csv", "diagnostics.csv"):
        assert _digest(out / name) == _digest(ref / name)
    assert json.loads((out / "summary.json").read_text())["provenance"]["deterministic"] is True


@pytest.mark.slow          # a long run: make test runs it, make test-fast leaves it out
def test_sigkill_then_resume_equals_an_uninterrupted_run(reference_run, tmp_path):
    scene, ref = reference_run
    out = tmp_path / "killed"
    proc = subprocess.Popen(_cmd(scene, "--out", str(out)), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 300
    try:
        while time.time() < deadline:
            ck = out / "checkpoints" / "latest.npz"
            rows = _rows(out / "gauges.csv") if (out / "gauges.csv").exists() else []
            if ck.exists() and len(rows) > 12:
                break
            if proc.poll() is not None:
                break
            time.sleep(0.02)
        assert proc.poll() is None, "the run finished before it could be killed"
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    killed_rows = len(_rows(out / "gauges.csv"))
    assert 1 < killed_rows < len(_rows(ref / "gauges.csv"))
    r = subprocess.run(_cmd(scene, "--resume", str(out)), capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    for name in ("gauges.csv", "diagnostics.csv"):
        assert _rows(out / name) == _rows(ref / name)       # no duplicated or missing rows, same values
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["resumed_from"] > 0


def test_sigterm_stops_with_a_checkpoint_and_exit_130(tmp_path):
    scene = _scene(tmp_path, **{"time.end": 5.0})
    out = tmp_path / "term"
    proc = subprocess.Popen(_cmd(scene, "--out", str(out)), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.time() + 300
    while time.time() < deadline and not (out / "checkpoints" / "latest.npz").exists():
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=120)
    assert proc.returncode == 130
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert (out / "checkpoints" / "latest.npz").exists()


@pytest.mark.slow          # a long run: make test runs it, make test-fast leaves it out
def test_resume_refuses_a_different_scene(reference_run, tmp_path):
    scene, ref = reference_run
    other = _scene(tmp_path, **{"discretisation.gamma": 0.05})
    r = subprocess.run(_cmd(other, "--resume", str(ref)), capture_output=True, text=True, timeout=300)
    assert r.returncode == 2
    assert "discretisation.gamma" in r.stderr


def test_divergence_keeps_the_last_good_state(tmp_path):
    scene = _scene(tmp_path, **{"time.dt": 0.02, "time.end": 2.0})
    out = tmp_path / "bad"
    r = subprocess.run(_cmd(scene, "--out", str(out)), capture_output=True, text=True, timeout=300)
    assert r.returncode == 3
    assert (out / "checkpoints" / "latest.npz").exists()
    assert json.loads((out / "summary.json").read_text())["status"] == "diverged"


def test_a_pressure_matrix_beyond_its_capacity_stops_with_a_diagnosis(monkeypatch):
    """The packed PPE matrix holds MATRIX_ENTRIES_PER_PARTICLE entries a particle on average; a step that
    would need more stops with a DivergenceError instead of writing past the end."""
    import taichi_mps.mps.model as solver
    from helpers import box_scene, model_for
    from taichi_mps.errors import DivergenceError

    monkeypatch.setattr(solver, "MATRIX_ENTRIES_PER_PARTICLE", 4)   # the lattice needs ~20 a row
    scene = box_scene(0.02)
    model, _ = model_for(scene)
    with pytest.raises(DivergenceError, match="capacity"):
        model.step(scene.time.dt)


def test_a_large_cutoff_radius_gets_lists_long_enough():
    """``re_ratio`` up to 4.5 is allowed, where a lattice particle has 68 neighbours: the neighbour lists
    and the packed matrix are sized from the lattice's count (solver.list_capacities), so still water
    there runs instead of stopping at its first step with "particles are clustering" (as it did with 48
    fixed slots); the default lattice keeps the constants."""
    import taichi_mps.mps.model as solver
    from helpers import box_scene, model_for

    assert solver.list_capacities() == (solver.MAX_NEIGHBOURS, solver.MATRIX_ENTRIES_PER_PARTICLE)
    scene = box_scene(0.02, length=0.6, depth=0.3, **{"discretisation.re_ratio": 4.5})
    model, _ = model_for(scene)
    assert model.constants.neighbours == 68 > solver.MAX_NEIGHBOURS
    assert model.max_neighbours >= 2 * model.constants.neighbours
    for _ in range(20):
        model.step(scene.time.dt)
    assert model.cells.neighbour_count.to_numpy().max() <= model.max_neighbours
    assert solver.field_bytes_per_particle(68) > solver.field_bytes_per_particle()


def test_a_checkpoints_neighbour_lists_load_into_another_capacity(tmp_path):
    """A checkpoint written with another list capacity (before the capacity followed the lattice) still
    restores: its lists are padded or cut to the model's slots, each list kept up to its count."""
    import numpy as np

    from taichi_mps.run import checkpoint
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.run.simulation import Simulation

    scene = load_scene(json.loads(json.dumps(SCENE)), {"time.end": 0.01})
    sim = Simulation(scene, out_dir=tmp_path / "run", frames=False)
    assert sim.run() == "completed"
    state = checkpoint.capture(sim)
    count = state["neighbour_count"]
    lists = state["neighbour"]
    for width in (int(count.max()), lists.shape[1] + 16):
        other = dict(state)
        other["neighbour"] = np.zeros((lists.shape[0], width), dtype=lists.dtype)
        k = min(width, lists.shape[1])
        other["neighbour"][:, :k] = lists[:, :k]
        checkpoint.restore(sim, other)
        restored = sim.model.cells.neighbour.to_numpy()
        used = np.arange(restored.shape[1])[None, :] < count[:, None]
        assert np.array_equal(restored[used], lists[:, :restored.shape[1]][used])


def test_a_warning_that_recurs_every_step_is_listed_a_few_times_then_counted(tmp_path):
    """CG stopped short of its tolerance at every step (``solver.max_iterations: 1``): the summary
    and the log list the first REPEATED_WARNINGS_SHOWN steps and then one line with the count and the
    first and last step, instead of a line a step (25,000 on the paper's box in waves)."""
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.run.log import REPEATED_WARNINGS_SHOWN
    from taichi_mps.run.simulation import Simulation

    scene = load_scene(json.loads(json.dumps(SCENE)), {"time.end": 0.01, "solver.max_iterations": 1})
    sim = Simulation(scene, out_dir=tmp_path / "run", frames=False)
    assert sim.run() == "completed"
    warnings = json.loads((tmp_path / "run" / "summary.json").read_text())["warnings"]
    stopped = [w for w in warnings if "CG stopped" in w]
    assert len(stopped) == REPEATED_WARNINGS_SHOWN and stopped[0].startswith("step 1:")
    assert f"CG short of the tolerance: {sim.steps} steps in all, steps 1 to {sim.steps}" in warnings[-1]
    log = (tmp_path / "run" / "run.log").read_text()
    assert log.count("CG stopped") == REPEATED_WARNINGS_SHOWN and f"{sim.steps} steps in all" in log


def test_a_checkpoint_from_before_a_new_key_still_matches_its_scene():
    """A key the schema gained since the checkpoint was written counts as its default there; a changed
    value, or a key the schema no longer has, is still reported."""
    from types import SimpleNamespace

    from taichi_mps.run.checkpoint import scene_mismatch
    from taichi_mps.scene_checks.problems import load_scene

    scene = load_scene(json.loads(json.dumps(SCENE)))
    written = scene.model_dump(mode="json")
    del written["discretisation"]["lattice"]            # as if written before `lattice` existed
    state = {"parameters": json.dumps(written)}
    assert scene_mismatch(SimpleNamespace(scene=scene), state) == []
    other = load_scene(json.loads(json.dumps(SCENE)), {"discretisation.lattice": "hexagonal"})
    assert scene_mismatch(SimpleNamespace(scene=other), state) == [
        "discretisation.lattice: checkpoint 'square', scene 'hexagonal'"]
    written["discretisation"]["retired_key"] = 1.0
    assert scene_mismatch(SimpleNamespace(scene=scene), {"parameters": json.dumps(written)}) == [
        "discretisation.lattice: checkpoint None, scene 'square'",
        "discretisation.retired_key: checkpoint 1.0, scene None"]


def test_state_and_restart_copies_are_the_fields_themselves():
    """MPSModel.state and restart_arrays copy the fields in one launch each: the same values, shapes
    and types as Field.to_numpy, and each particle's neighbour list up to its count (the checkpoint's
    slots past the count are zero and never read)."""
    import numpy as np

    import taichi_mps.mps.model as solver
    from helpers import box_scene, model_for

    scene = box_scene(0.02, length=0.6, depth=0.3)
    model, _ = model_for(scene)
    for _ in range(3):
        model.step(scene.time.dt)
    state, restart = model.state(), model.state_dict()
    for key, field in (("position", model.fields.position), ("velocity", model.fields.velocity), ("pressure", model.fields.pressure),
                       ("number_density", model.fields.number_density), ("surface", model.fields.is_surface)):
        expected = field.to_numpy()
        assert state[key].dtype == expected.dtype and state[key].shape == expected.shape
        assert np.array_equal(state[key], expected), key
    assert np.array_equal(restart["pressure_previous"], model.fields.pressure_previous.to_numpy())
    count = model.cells.neighbour_count.to_numpy()
    assert np.array_equal(restart["neighbour_count"], count) and count.max() > 0
    lists = model.cells.neighbour.to_numpy()
    assert restart["neighbour"].shape == (model.n, solver.MAX_NEIGHBOURS)
    used = np.arange(solver.MAX_NEIGHBOURS)[None, :] < count[:, None]
    assert np.array_equal(restart["neighbour"][used], lists[used])
    assert not restart["neighbour"][~used].any()


@pytest.mark.slow          # a long run: make test runs it, make test-fast leaves it out
def test_a_splash_over_the_wall_top_is_diagnosed_as_such():
    """A fluid particle put above the tank's top and past the right wall stops the step with the
    escape diagnosis, which then names the wall height; one through the floor does not."""
    import numpy as np
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.geometry.lattice import FLUID
    from taichi_mps.run.simulation import Simulation
    from taichi_mps.errors import DivergenceError

    data = {**SCENE, "discretisation": {"spacing": 0.02}, "time": {"dt": 0.002, "end": 0.1},
            "tank": {"length": 0.4, "height": 0.3}}
    for where, named in (((0.45, 0.35), True), ((0.2, -0.1), False)):
        sim = Simulation(load_scene(data))
        model = sim.model
        pos = model.fields.position.to_numpy()
        fluid = np.flatnonzero(sim.particles.kind == FLUID)
        top = fluid[np.argmax(pos[fluid, 0] + pos[fluid, 1])]
        pos[top] = where
        model.fields.position.from_numpy(pos)
        model.fields.position_n.from_numpy(pos)
        with pytest.raises(DivergenceError, match=f"left the tank; particles #{top} ") as err:
            model.step(0.002)
        assert ("over the top of a wall: tank.height = 0.3 m" in str(err.value)) == named, str(err.value)


def test_a_missing_gpu_backend_is_warned_and_the_summary_names_the_one_that_ran(tmp_path):
    """``--arch cuda`` where there is no CUDA: Taichi falls back to the CPU by itself.  The run says so
    in run.log and summary.json's warnings, and the provenance records the backend that ran beside the
    one asked for (it used to record the one asked for).  On a machine with CUDA: no warning."""
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.run.simulation import Simulation

    scene = load_scene(dict(SCENE, time={"dt": 0.0005, "end": 0.001}))
    sim = Simulation(scene, out_dir=tmp_path / "run", arch="cuda", frames=False)
    assert sim.run() == "completed"
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["provenance"]["arch_requested"] == "cuda"
    assert summary["provenance"]["arch"] == sim.arch in ("cpu", "cuda")
    fell_back = [w for w in summary["warnings"] if w.startswith("arch = 'cuda'")]
    log = (tmp_path / "run" / "run.log").read_text()
    if sim.arch == "cpu":
        assert len(fell_back) == 1 and "fell back to 'cpu'" in fell_back[0]
        assert "warning: " + fell_back[0] in log
    else:
        assert fell_back == []


def test_a_drop_resting_on_a_dry_deck_takes_zero_pressure():
    """The paper's box held at -30.6 deg (dp = 0.015) with one water particle 8.6 mm above its raised
    deck, as in the sweep's run at T = 1.0 s when it diverged at 7.8 s: the particle's whole support is
    the deck's dry ring and dummies, so under ``free_surface: half_row`` its PPE row had no entry and no
    Dirichlet weight (0 = 0), while its number density, 0.40 n0, just above the half row's floor, kept
    it an unknown; CG broke down on it (NaN at the first step).  Such a row takes P = 0 and the step
    converges."""
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.run.simulation import Simulation

    dp, theta, centre = 0.015, math.radians(-30.59), np.array([0.5, 0.3])
    scene = load_scene({"name": "deck", "discretisation": {"spacing": dp}, "time": {"dt": 1.5e-3, "end": 0.01},
                        "tank": {"length": 1.0, "height": 0.6},
                        "water": {"blocks": [{"x": [0.0, 1.0], "y": [0.0, 0.3]}, {"x": [0.9, 0.9 + dp], "y": [0.5, 0.5 + dp]}]},
                        "bodies": [{"name": "box", "size": [0.3, 0.1], "center": list(centre), "density": 500.0,
                                    "initial_roll_deg": math.degrees(theta)}],
                        "solver": {"preconditioner": "multigrid"}})
    sim = Simulation(scene, threads=1, frames=False)
    m = sim.model
    pos = m.fields.position.to_numpy()
    drop = int(np.flatnonzero((m.particles.kind == 0) & (pos[:, 1] > 0.45))[0])
    c, s = math.cos(theta), math.sin(theta)
    local = (-0.1214, 0.0586)                      # in the box's frame: above the deck, 8.6 mm off it
    pos[drop] = centre + [c * local[0] - s * local[1], s * local[0] + c * local[1]]
    m.fields.position.from_numpy(pos)
    assert sim.run(steps=1) == "completed"
    assert m.last_cg_residual <= scene.solver.tolerance
    assert m.fields.is_unknown.to_numpy()[drop] == 1 and m.fields.number_density.to_numpy()[drop] > m.surface.half_row_surface_floor
    assert m.matrix.diag.to_numpy()[drop] == 1.0 and m.fields.pressure.to_numpy()[drop] == 0.0
