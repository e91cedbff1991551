"""What a new user meets: one run never mixes with another, resume from the run's own scene, a second
Simulation in one process, errors that name what is wrong (issue 45)."""
import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from taichi_mps.errors import ConfigError
from taichi_mps.scene_checks.problems import load_scene

ROOT = Path(__file__).resolve().parents[2]
SCENE = {"name": "tiny", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.002, "end": 0.02},
         "tank": {"length": 0.4, "height": 0.3}, "water": {"blocks": [{"x": [0.0, 0.1], "y": [0.0, 0.2]}]},
         "gauges": [{"name": "front", "type": "front"}],
         "output": {"interval": 0.004, "frames": {"interval": 0.01, "width": 160}}}


def _cli(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "taichi_mps", *map(str, args)], capture_output=True, text=True,
                          cwd=cwd, timeout=600)


@pytest.fixture(scope="module")
def scene_file(tmp_path_factory):
    import yaml

    path = tmp_path_factory.mktemp("scene") / "tiny.yaml"
    path.write_text(yaml.safe_dump(SCENE))
    return path


@pytest.mark.slow          # a long run: make test runs it, make test-fast leaves it out
def test_a_run_refuses_a_directory_that_holds_another_run_and_overwrite_replaces_it(scene_file, tmp_path):
    out = tmp_path / "run"
    assert _cli("run", scene_file, "--out", out, "--no-frames", "--quiet").returncode == 0
    stale = out / "snapshots" / "snapshot_09999.npz"
    stale.write_bytes(b"an older run's snapshot")
    before = sorted(p.name for p in out.rglob("*"))
    r = _cli("run", scene_file, "--out", out, "--no-frames", "--quiet")
    assert r.returncode == 2 and "--out" in r.stderr and "not empty" in r.stderr and "tiny" in r.stderr
    assert sorted(p.name for p in out.rglob("*")) == before            # nothing written
    r = _cli("run", scene_file, "--out", out, "--no-frames", "--quiet", "--overwrite")
    assert r.returncode == 0 and not stale.exists()
    assert (out / "scene.yaml").is_file() and load_scene(out / "scene.yaml").name == "tiny"


def test_overwrite_refuses_a_directory_with_files_that_are_not_a_runs(scene_file, tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "thesis.tex").write_text("keep me")
    r = _cli("run", scene_file, "--out", out, "--quiet", "--overwrite")
    assert r.returncode == 2 and "thesis.tex" in r.stderr and "invalid scene" not in r.stderr
    assert (out / "thesis.tex").read_text() == "keep me" and sorted(p.name for p in out.iterdir()) == ["thesis.tex"]


def test_the_python_api_refuses_a_used_directory_too(tmp_path):
    from taichi_mps.run.simulation import Simulation

    (tmp_path / "summary.json").write_text("{}")
    with pytest.raises(ConfigError, match="not empty"):
        Simulation(load_scene(SCENE), out_dir=tmp_path)


def test_render_refuses_snapshots_of_two_runs(tmp_path):
    from taichi_mps.viz.render import render_run, save_snapshot

    (tmp_path / "snapshots").mkdir()
    for k, n in enumerate((698, 1778)):
        state = {"position": np.zeros((n, 2)), "velocity": np.zeros((n, 2)), "pressure": np.zeros(n),
                 "kind": np.zeros(n, dtype=np.int8), "material": np.zeros(n, dtype=np.int8)}
        save_snapshot(tmp_path / "snapshots" / f"snapshot_{k:05d}.npz", state, 0.01 * k)
    with pytest.raises(ValueError, match="different runs"):
        render_run(tmp_path, load_scene(SCENE))


@pytest.mark.slow          # a long run: make test runs it, make test-fast leaves it out
def test_resume_reads_the_runs_own_scene_and_refuses_another_out(scene_file, tmp_path):
    out = tmp_path / "run"
    assert _cli("run", scene_file, "--out", out, "--no-frames", "--quiet", "--set", "time.end=0.01").returncode == 0
    r = _cli("run", "--resume", out, "--set", "time.end=0.02", "--no-frames", "--quiet")
    assert r.returncode == 0, r.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["t_end"] == pytest.approx(0.02) and summary["resumed_from"] == pytest.approx(0.01)
    r = _cli("run", "--resume", out, "--out", tmp_path / "elsewhere", "--quiet")
    assert r.returncode == 2 and "--out" in r.stderr and not (tmp_path / "elsewhere").exists()


def test_resume_of_a_missing_directory_writes_nothing(tmp_path):
    missing = tmp_path / "nowhere"
    r = _cli("run", SCENE_PATH_FOR_RESUME, "--resume", missing, "--quiet")
    assert r.returncode == 2 and "--resume" in r.stderr and not missing.exists()


SCENE_PATH_FOR_RESUME = ROOT / "scenes" / "dam_break.yaml"


def test_analyze_with_a_start_past_the_record_exits_2_and_keeps_the_analysis(scene_file, tmp_path):
    out = tmp_path / "run"
    assert _cli("run", scene_file, "--out", out, "--no-frames", "--quiet").returncode == 0
    assert _cli("analyze", out).returncode == 0
    kept = (out / "analysis.json").read_text()
    r = _cli("analyze", out, "--start", 5.0)
    assert r.returncode == 2 and "--start" in r.stderr and (out / "analysis.json").read_text() == kept


def test_csv_times_carry_no_float_noise(scene_file, tmp_path):
    out = tmp_path / "run"
    assert _cli("run", scene_file, "--out", out, "--no-frames", "--quiet").returncode == 0
    with open(out / "gauges.csv", newline="") as f:
        times = [row[0] for row in csv.reader(f)][1:]
    assert times[:3] == ["0.0", "0.004", "0.008"] and all(len(t) <= 6 for t in times)


def test_two_simulations_in_one_process_both_run():
    """A notebook makes a second Simulation (or re-creates one) and goes back to the first: Taichi is set up
    once per process, so both keep their fields and run on."""
    from taichi_mps.run.simulation import Simulation

    first = Simulation(load_scene(SCENE, {"time.end": 0.04}))
    assert first.run(until=0.01) == "completed"
    second = Simulation(load_scene(SCENE, {"discretisation.spacing": 0.025}))
    assert second.run(until=0.01) == "completed"
    assert first.run() == "completed" and first.time == pytest.approx(0.04)
    assert second.run() == "completed"
    assert first.state()["position"].shape[0] != second.state()["position"].shape[0]


def test_a_simulation_whose_taichi_was_reinitialised_says_so():
    from taichi_mps.run.simulation import Simulation, init_taichi

    sim = Simulation(load_scene(SCENE))
    init_taichi("cpu", 1)
    with pytest.raises(RuntimeError, match="build it again"):
        sim.run()


def test_command_line_errors_name_the_option_and_exit_2(scene_file, tmp_path):
    for threads in ("-2", "0", "two"):
        r = _cli("run", scene_file, "--threads", threads, "--out", tmp_path / "t")
        assert r.returncode == 2 and "--threads" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "t").exists()
    r = _cli("--version")
    assert r.returncode == 0 and r.stdout.startswith("taichi-mps ")
    r = _cli("--help")
    assert "[Taichi]" not in r.stdout
    r = _cli("run", "--help")
    assert "examples:" in r.stdout and "--overwrite" in r.stdout


def test_a_yaml_error_names_the_file(tmp_path):
    bad = tmp_path / "broken.yaml"
    bad.write_text("name: x\ntime: {dt: 0.001, end: [\n")
    with pytest.raises(ConfigError) as exc:
        load_scene(bad)
    assert str(bad) in str(exc.value) and "<unicode string>" not in str(exc.value)


def test_a_misspelt_key_gets_a_suggestion():
    with pytest.raises(ConfigError) as exc:
        load_scene({**SCENE, "time": {"dt": 0.002, "edn": 0.02}})
    assert "time.edn" in str(exc.value) and "did you mean 'end'" in str(exc.value)


def test_a_key_of_another_gauge_type_is_refused():
    with pytest.raises(ConfigError) as exc:
        load_scene({**SCENE, "gauges": [{"name": "g", "type": "front", "x": 0.1}]})
    assert "gauges[0].x" in str(exc.value) and "not a key of a front gauge" in str(exc.value)


def test_set_parameter_calls_a_misspelt_key_unknown_and_a_fixed_one_fixed():
    from taichi_mps.run.simulation import Simulation

    sim = Simulation(load_scene(SCENE))
    with pytest.raises(ConfigError, match="unknown key"):
        sim.set_parameter("time.edn", 0.1)
    with pytest.raises(ConfigError, match="fixed for the life"):
        sim.set_parameter("physics.density", 1025.0)


def test_frames_can_be_dropped_once_the_video_is_made(scene_file, tmp_path):
    out = tmp_path / "run"
    r = _cli("run", scene_file, "--out", out, "--quiet", "--set", "output.frames.keep=false")
    assert r.returncode == 0, r.stderr
    assert not list((out / "frames").glob("*.png"))
    assert (out / "animation.mp4").is_file() or (out / "animation.gif").is_file()
    assert len(list((out / "snapshots").glob("*.npz"))) == 3


def test_the_frames_of_a_run_share_one_colour_range():
    """The second frame of a run, slower than the first, is drawn on the first's range (widened, never
    narrowed), so the video does not pulse; a frame with a fixed range keeps it."""
    from taichi_mps.run.simulation import ensure_taichi
    from taichi_mps.viz.render import render_state, renderer_for

    ensure_taichi()
    scene = load_scene(SCENE)
    n = 50
    rng = np.random.default_rng(1)
    state = {"position": rng.uniform(0.0, 0.2, (n, 2)), "pressure": np.zeros(n), "kind": np.zeros(n, dtype=np.int8),
             "material": np.zeros(n, dtype=np.int8), "bodies": np.zeros((0, 3))}
    renderer = renderer_for(scene, n, 160)
    ranges = {}
    render_state(renderer, scene, {**state, "velocity": rng.uniform(0.0, 1.0, (n, 2))}, 0.0, ranges=ranges)
    first = ranges["speed"]
    render_state(renderer, scene, {**state, "velocity": rng.uniform(0.0, 0.1, (n, 2))}, 0.1, ranges=ranges)
    assert ranges["speed"] == first and first[1] > 0.5
