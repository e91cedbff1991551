"""The run directory contract and exit codes of ``taichi-mps run``."""
import csv
import json
import subprocess
import sys
from pathlib import Path

import yaml

SCENE = {"name": "tiny", "discretisation": {"spacing": 0.02}, "time": {"dt": 0.001, "end": 0.03},
         "tank": {"length": 0.4, "height": 0.3}, "water": {"depth": 0.2},
         "gauges": [{"name": "eta", "type": "elevation", "x": 0.2},
                    {"name": "p", "type": "pressure", "point": [0.2, 0.02]}],
         "output": {"interval": 0.01}}


def _run(tmp_path, scene, *extra):
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(scene))
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "run", str(path), "--out", str(out), "--quiet", *extra],
                       capture_output=True, text=True, timeout=300)
    return r, out


def test_run_writes_the_run_directory(tmp_path):
    r, out = _run(tmp_path, SCENE)
    assert r.returncode == 0, r.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["steps"] == 30
    for key in ("scene", "parameters", "particles", "dt", "t_end", "wall_time_s", "cg_iterations_mean",
                "cg_iterations_max", "cg_residual_max", "warnings", "resumed_from", "provenance"):
        assert key in summary
    assert summary["particles"]["total"] == sum(summary["particles"][k] for k in ("fluid", "wall", "dummy"))
    assert summary["provenance"]["float_precision"] == "float64"
    assert summary["cg_residual_max"] <= 1e-8
    rows = list(csv.DictReader(open(out / "gauges.csv")))
    assert list(rows[0]) == ["t", "eta", "p"] and len(rows) == 4
    assert abs(float(rows[0]["eta"])) < 1e-12          # a still surface reads 0
    p_ref = 1000 * 9.81 * (0.2 - 0.01 - 0.01)
    assert abs(float(rows[-1]["p"]) / p_ref - 1) < 0.1
    diag = list(csv.DictReader(open(out / "diagnostics.csv")))
    assert len(diag) == 4 and int(diag[-1]["fluid_count"]) == summary["particles"]["fluid"]
    assert (out / "run.log").read_text().startswith("scene tiny")


def test_check_prints_derived_quantities(tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(SCENE))
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "check", str(path)], capture_output=True, text=True)
    assert r.returncode == 0 and "fluid 200" in r.stdout and "Courant" in r.stdout


def test_diverging_run_exits_3_and_keeps_outputs(tmp_path):
    scene = dict(SCENE, water={"blocks": [{"x": [0.0, 0.1], "y": [0.0, 0.2]}]},
                 time={"dt": 0.02, "end": 2.0})
    r, out = _run(tmp_path, scene)
    assert r.returncode == 3, r.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "diverged" and summary["diagnosis"]
    assert "step" in summary["diagnosis"]
    rows = list(csv.DictReader(open(out / "gauges.csv")))
    assert len(rows) >= 1


def test_check_previews_the_potential_flow_response_of_a_body():
    """The paper's box in its waves: natural roll period about 1.03 s and roll about 3.7 deg
    (docs/validation/references.md#potential-flow), printed before anything runs."""
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "check", "scenes/box_in_waves.yaml"],
                       capture_output=True, text=True, cwd=Path(__file__).resolve().parents[2])
    assert r.returncode == 0, r.stderr
    line = next(x for x in r.stdout.splitlines() if "natural roll period" in x)
    assert abs(float(line.split("period")[1].split()[0]) - 1.03) < 0.01
    line = next(x for x in r.stdout.splitlines() if "in these waves" in x)
    assert abs(float(line.split("roll")[1].split()[0]) - 3.7) < 0.1
    line = next(x for x in r.stdout.splitlines() if "in this tank" in x)      # the paddle reflecting
    assert abs(float(line.split("roll")[1].split()[0]) - 2.36) < 0.01


def test_check_previews_the_wave_loads_on_a_held_body():
    """The paper's box held in its waves: the wave moment on it is docs/validation/references.md's 49.45 N m per metre
    of wave amplitude at T = 0.8 s, 0.717 N m/m for a = 0.0145 m, printed within 1 %, and the tank's
    loads beside it."""
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "check", "scenes/box_in_waves.yaml",
                        "--set", "bodies[0].free=[]"],
                       capture_output=True, text=True, cwd=Path(__file__).resolve().parents[2])
    assert r.returncode == 0, r.stderr
    line = next(x for x in r.stdout.splitlines() if "held in these waves" in x)
    assert abs(float(line.split("M_B")[1].split()[0]) / (49.45 * 0.0145) - 1) < 0.01, line
    assert any("in this tank: wave loads Fx" in x for x in r.stdout.splitlines())


def test_check_previews_a_circles_heave_and_skips_the_roll_it_has_no_stiffness_for():
    """The half-immersed cylinder in waves: G at its centre gives no roll stiffness, so no roll line; its
    heave by the boundary elements, in open water and in this tank."""
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "check", "scenes/cylinder_in_waves.yaml"],
                       capture_output=True, text=True, cwd=Path(__file__).resolve().parents[2])
    assert r.returncode == 0, r.stderr
    assert "natural roll period" not in r.stdout
    line = next(x for x in r.stdout.splitlines() if "natural heave period" in x)
    assert abs(float(line.split("period")[1].split()[0]) - 0.7168) < 0.001
    open_water = next(x for x in r.stdout.splitlines() if "in these waves" in x)
    tank = next(x for x in r.stdout.splitlines() if "in this tank" in x)
    assert "heave" in open_water and "heave" in tank


def test_check_flags_a_linear_roll_beyond_small_angles_near_resonance():
    """The cylinder with G 30 mm below its centre, heave and roll free: its natural roll period is
    0.96 s against the 1.0 s wave, and linear potential flow puts the roll at 36.5 deg, which check flags;
    the paper's box in its waves (3.7 deg) is not flagged."""
    root = Path(__file__).resolve().parents[2]
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "check", "scenes/cylinder_in_waves.yaml", "--set",
                        "bodies[0].free=[heave,roll]", "--set", "bodies[0].center_of_gravity=[1.0,0.37]"],
                       capture_output=True, text=True, cwd=root)
    assert r.returncode == 0, r.stderr
    assert "roll 36.5 deg" in r.stdout
    assert "over 10 deg: beyond the small angles" in r.stdout and "1.04 of the natural roll period" in r.stdout
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "check", "scenes/box_in_waves.yaml"],
                       capture_output=True, text=True, cwd=root)
    assert r.returncode == 0 and "roll 3.73 deg" in r.stdout and "over 10 deg" not in r.stdout


def test_check_says_when_a_body_is_submerged_or_clear_of_the_water():
    """A held cylinder wholly under the still level, another above it: check says so (the second used
    to print GM inf and C44 nan)."""
    bodies = ("[{name: deep, shape: circle, radius: 0.1, center: [0.8, 0.2], density: 500},"
              " {name: dry, shape: circle, radius: 0.1, center: [1.5, 0.55], density: 500}]")
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "check", "scenes/cylinder_in_waves.yaml", "--set",
                        f"bodies={bodies}"], capture_output=True, text=True, cwd=Path(__file__).resolve().parents[2])
    assert r.returncode == 0, r.stderr
    assert "upright as placed, submerged (0.1 m under the still level): draft 0.2 m, buoyancy 308.2 N/m" in r.stdout
    assert "clear of the water (keel 0.05 m above the still level): no buoyancy" in r.stdout
    assert "inf" not in r.stdout and "nan" not in r.stdout


def test_analyze_says_so_when_a_run_has_nothing_it_analyses(tmp_path):
    """A run with only a pressure gauge (no elevation or runup gauge, no body): analyze says there is
    nothing to analyse and names the gauges it has, instead of printing nothing."""
    scene = dict(SCENE, gauges=[{"name": "p", "type": "pressure", "point": [0.2, 0.02]}], time={"dt": 0.001, "end": 0.01})
    r, out = _run(tmp_path, scene, "--no-frames")
    assert r.returncode == 0, r.stderr
    a = subprocess.run([sys.executable, "-m", "taichi_mps", "analyze", str(out)], capture_output=True, text=True,
                       timeout=300)
    assert a.returncode == 0, a.stderr
    assert "nothing to analyse" in a.stdout and "pressure" in a.stdout


def test_render_refuses_a_reversed_colour_range_and_a_width_below_one(tmp_path):
    """``render --range 5 1`` drew every particle in one saturated colour (the range's span clipped to
    1e-12); it and ``--width 0`` are now refused with exit code 2, naming the option."""
    r, out = _run(tmp_path, dict(SCENE, time={"dt": 0.001, "end": 0.01}), "--no-frames")
    assert r.returncode == 0, r.stderr
    for extra, key in ((["--range", "5", "1"], "--range"), (["--width", "0"], "--width")):
        bad = subprocess.run([sys.executable, "-m", "taichi_mps", "render", str(out), *extra], capture_output=True,
                             text=True, timeout=300)
        assert bad.returncode == 2 and key in bad.stderr, (extra, bad.stderr)
