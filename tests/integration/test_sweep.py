"""Sweeps through Dask, checkpoint/resume with bodies."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from taichi_mps.analysis.results import RunAnalysis
from taichi_mps.errors import ConfigError
from taichi_mps.sweep import parse_range

ROOT = Path(__file__).resolve().parents[2]
TINY = ["--set", "discretisation.spacing=0.02", "--set", "time.dt=0.002", "--set", "time.end=0.1",
        "--set", "output.interval=0.02"]


def test_parse_range():
    assert parse_range("wavemaker.period=0.7:1.3:7") == ("wavemaker.period", [0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3])
    assert parse_range("a.b=1,2.5") == ("a.b", [1.0, 2.5])
    for bad in ("a.b", "a.b=1:2", "a.b=1:2:0", "a.b=x,y"):
        with pytest.raises(ConfigError):
            parse_range(bad)


@pytest.mark.slow          # a long run: make test runs it, make test-fast leaves it out
def test_sweep_runs_variants_on_a_local_dask_cluster_and_reuses_them_only_with_resume(tmp_path):
    """Two variants through a local Dask cluster of one worker process (two workers compile the
    kernels twice at once, which cost the suite's other pytest worker ~25 s of CPU), each in its own
    run directory; run again with --resume, both are reused (the same resolved scene)."""
    pytest.importorskip("dask.distributed")
    cmd = [sys.executable, "-m", "taichi_mps", "sweep", str(ROOT / "scenes" / "roll_decay.yaml"), *TINY,
           "--set-range", "bodies[0].inertia=0.3,0.4", "--out", str(tmp_path), "--workers", "1"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    result = json.loads((tmp_path / "sweep.json").read_text())
    assert [v["status"] for v in result["variants"]] == ["completed", "completed"]
    runs = [Path(v["run_dir"]) for v in result["variants"]]
    assert all((d / "bodies.csv").is_file() and (d / "analysis.json").is_file() for d in runs)
    theta = [np.loadtxt(d / "bodies.csv", delimiter=",", skiprows=1, usecols=4)[-1] for d in runs]
    assert theta[0] != theta[1]                               # the variants differ in the swept key
    assert "bodies_0.inertia=0.3" in str(runs[0])
    r = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0 and r.stderr.count("reused") == 2 and "[2/2]" in r.stderr


def test_a_variant_is_reused_only_with_resume_and_only_for_the_same_scene(tmp_path, monkeypatch):
    """The decision of sweep._run_variant, the run itself stubbed: without --resume a completed variant
    runs afresh (--overwrite); with --resume it is reused if its summary holds the same resolved scene
    (time.end and output aside), continued from its checkpoint if unfinished, and run afresh if its scene
    differs (its results were made with another base --set)."""
    import taichi_mps.sweep as sweep
    from taichi_mps.scene_checks.problems import load_scene

    commands = []
    monkeypatch.setattr(sweep.subprocess, "run", lambda cmd, **kw: commands.append(cmd) or
                        subprocess.CompletedProcess(cmd, 0, "", ""))
    scene = load_scene(ROOT / "scenes" / "roll_decay.yaml").model_dump(mode="json")
    other = load_scene(ROOT / "scenes" / "roll_decay.yaml", {"bodies[0].initial_roll_deg": 5}).model_dump(mode="json")
    out = tmp_path / "v"
    (out / "checkpoints").mkdir(parents=True)
    (out / "checkpoints" / "latest.npz").write_bytes(b"")

    def decide(status, parameters, resume):
        (out / "summary.json").write_text(json.dumps({"status": status, "parameters": parameters}))
        commands.clear()
        r = sweep._run_variant("s.yaml", {}, str(out), 1, resume, scene)
        return "reused" if r.get("skipped") else ("resume" if "--resume" in commands[0] else
                                                   "afresh" if "--overwrite" in commands[0] else "?")

    assert decide("completed", scene, resume=False) == "afresh"
    assert decide("completed", scene, resume=True) == "reused"
    assert decide("completed", {**scene, "time": {**scene["time"], "end": 99.0}}, resume=True) == "reused"
    assert decide("interrupted", scene, resume=True) == "resume"
    assert decide("completed", other, resume=True) == "afresh"
    assert decide("interrupted", other, resume=True) == "afresh"


def test_the_swept_values_are_validated_not_the_scenes_own():
    """A sweep over wave heights from a base whose own height is past the breaking limit: every variant is
    valid, so the sweep is; a variant that is not is named."""
    from taichi_mps.errors import ConfigError
    from taichi_mps.sweep import variant_scenes

    scene = str(ROOT / "scenes" / "first_tank.yaml")
    scenes = variant_scenes(scene, "wavemaker.height", [0.08, 0.1], {"wavemaker.height": 0.5})
    assert [s.wavemaker.height for s in scenes.values()] == [0.08, 0.1]
    with pytest.raises(ConfigError, match="the variant wavemaker.height = 0.5"):
        variant_scenes(scene, "wavemaker.height", [0.1, 0.5], {})


def test_bad_sweep_range_is_exit_2_and_nothing_runs(tmp_path):
    r = subprocess.run([sys.executable, "-m", "taichi_mps", "sweep", str(ROOT / "scenes" / "roll_decay.yaml"),
                        "--set-range", "bodies[0].inertia=-1,0.3", "--out", str(tmp_path / "s")],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 2 and "bodies.0.inertia" in r.stderr.replace("[0]", ".0")
    assert not (tmp_path / "s").exists()


@pytest.mark.slow          # a long run: make test runs it, make test-fast leaves it out
def test_resume_with_a_body_is_bit_identical(tmp_path):
    """Deterministic run to 0.1 s, interrupted at 0.06 s (checkpoint), resumed: the same bodies.csv.
    In one process through the Python API that ``run --resume`` calls (the CLI's own resume after a
    SIGKILL is test_robustness's)."""
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.scene.overrides import parse_set_arguments
    from taichi_mps.run.simulation import Simulation

    sets = [TINY[i + 1] for i in range(0, len(TINY), 2)] + ["output.checkpoint_interval=0.06"]
    path = str(ROOT / "scenes" / "roll_decay.yaml")

    def run(out, resume=False, **over):
        scene = load_scene(path, {**parse_set_arguments(sets), **over})
        sim = Simulation(scene, out_dir=out, deterministic=True, resume=resume, frames=False)
        try:
            assert sim.run() == "completed", sim.diagnosis
            sim.finish()
        finally:
            sim.close()

    full, part = tmp_path / "full", tmp_path / "part"
    run(full)
    run(part, **{"time.end": 0.06})
    run(part, resume=True)
    assert (full / "bodies.csv").read_text() == (part / "bodies.csv").read_text()


def test_rao_plot_draws_both_theories_and_the_two_part_fit(tmp_path):
    """The RAO plot of a period sweep of the box in waves: the MPS points (plain and with the free roll
    fitted beside), open-water and tank theory; the tank's sharp resonance does not flatten the rest."""
    from taichi_mps.sweep import _plot_rao

    rows = [{"value": T, "box.rao": 0.5, "box.amplitude_deg": 2.0, "box.steady_amplitude_deg": 2.2}
            for T in (0.7, 0.9, 1.1, 1.3)]
    rows.append({"value": 1.2, "status": "failed"})
    _plot_rao(tmp_path, "wavemaker.period", rows, "scenes/box_in_waves.yaml", {})
    assert (tmp_path / "rao_box.png").stat().st_size > 10_000


def test_a_variant_with_no_steady_response_says_why_in_the_table(tmp_path, monkeypatch):
    """A variant whose record is too short for a steady roll gets the analysis's reason as a column
    (``box.note``) instead of blank RAO cells; the other variants' rows are unchanged.  The reflection
    coefficient is gathered where the analysis gave one.  (A swept key
    other than the period: the RAO plot then draws no theory, which keeps the test short.)"""
    import taichi_mps.sweep
    from taichi_mps.sweep import gather

    note = "no steady response: the window would start at 4.97 s and the record ends at 4 s"
    results = {0.3: {"bodies": {"box": {"waves": {"amplitude_deg": 2.0, "rao": 0.9}}},
                     "reflection": {"gauges": ["g1", "g2"], "reflection_coefficient": 0.12}},
               0.4: {"bodies": {"box": {"waves_note": note}}, "reflection": {"gauges": [], "error": "no pair"}}}
    monkeypatch.setattr(taichi_mps.sweep, "analyze_run",
                        lambda run_dir, scene: RunAnalysis.from_json(results[float(Path(run_dir).name)]))
    outcomes = [{"status": "completed", "run_dir": str(tmp_path / str(v))} for v in results]
    summary = gather(tmp_path, str(ROOT / "scenes" / "box_in_waves.yaml"), "bodies[0].inertia", list(results), {},
                     outcomes)
    rows = summary["variants"]
    assert rows[0]["box.rao"] == 0.9 and "box.note" not in rows[0]
    assert rows[1]["box.note"] == note and "box.rao" not in rows[1]
    assert rows[0]["reflection_coefficient"] == 0.12 and "reflection_coefficient" not in rows[1]
    header = (tmp_path / "sweep.csv").read_text().splitlines()[0].split(",")
    assert "box.note" in header


def test_a_heave_only_body_gets_its_heave_rao_gathered_and_plotted(tmp_path, monkeypatch):
    """The cylinder of ``scenes/cylinder_in_waves.yaml`` heaves and never rolls: the sweep's table takes
    its heave amplitude and RAO (a roll-only table had nothing for it), and ``rao_cylinder_heave.png``
    draws them against potential flow (stubbed here: the circle's boundary elements at 180 periods take
    40 s)."""
    import taichi_mps.sweep
    from taichi_mps.sweep import gather

    drawn = []
    monkeypatch.setattr(taichi_mps.sweep, "potential_flow_response",
                        lambda box, omega, free, *args, **kw: drawn.append(omega) or {"heave": 1.0 + 0j})

    results = {T: {"bodies": {"cylinder": {"waves_translation": {"heave": {"amplitude": 0.01 * T, "rao": T}},
                                           "potential_flow": {"heave_rao": 0.9 * T}}}}
               for T in (0.8, 1.0, 1.2)}
    monkeypatch.setattr(taichi_mps.sweep, "analyze_run",
                        lambda run_dir, scene: RunAnalysis.from_json(results[float(Path(run_dir).name)]))
    outcomes = [{"status": "completed", "run_dir": str(tmp_path / str(v))} for v in results]
    rows = gather(tmp_path, str(ROOT / "scenes" / "cylinder_in_waves.yaml"), "wavemaker.period", list(results), {},
                  outcomes)["variants"]
    assert [r["cylinder.heave_rao"] for r in rows] == [0.8, 1.0, 1.2]
    assert rows[1]["cylinder.heave_amplitude"] == 0.01 and rows[1]["cylinder.heave_rao_potential_flow"] == 0.9
    assert not any(k.endswith(".rao") for r in rows for k in r)
    assert (tmp_path / "rao_cylinder_heave.png").stat().st_size > 10_000
    assert len(drawn) == 60 + 120                           # open water and the tank, both drawn
    assert not (tmp_path / "rao_cylinder.png").exists()


def test_a_solitary_wave_height_sweep_gathers_the_runup_against_synolakis(tmp_path, monkeypatch):
    """``wavemaker.height`` swept for ``scenes/solitary_runup.yaml``: the table takes each gauge's crest
    and the highest edge with Synolakis's runup, and ``runup_edge.png`` plots them (analysis stubbed)."""
    import taichi_mps.sweep
    from taichi_mps.sweep import gather
    from taichi_mps.theory.waves import synolakis_runup

    results = {H: {"gauges": {"g100": {"crest": 1.05 * H}},
                   "runup": {"edge": {"highest": 0.7 * synolakis_runup(H, 0.2, 1 / 3)["runup"],
                                      "theory": synolakis_runup(H, 0.2, 1 / 3)}}}
               for H in (0.02, 0.03, 0.04)}
    monkeypatch.setattr(taichi_mps.sweep, "analyze_run",
                        lambda run_dir, scene: RunAnalysis.from_json(results[float(Path(run_dir).name)]))
    outcomes = [{"status": "completed", "run_dir": str(tmp_path / str(v))} for v in results]
    rows = gather(tmp_path, str(ROOT / "scenes" / "solitary_runup.yaml"), "wavemaker.height", list(results), {},
                  outcomes)["variants"]
    assert [r["g100.crest"] for r in rows] == pytest.approx([0.021, 0.0315, 0.042])
    assert rows[2]["edge.runup_synolakis"] == pytest.approx(0.2 * 2.831 * 3 ** 0.5 * 0.2 ** 1.25)
    assert rows[2]["edge.highest"] == pytest.approx(0.7 * rows[2]["edge.runup_synolakis"])
    assert not any(k.endswith((".height", ".period")) for r in rows for k in r)
    assert (tmp_path / "runup_edge.png").stat().st_size > 10_000


def test_a_held_body_sweep_gathers_its_wave_loads(tmp_path, monkeypatch):
    """A body held in the waves: the sweep's table takes each load's amplitude and both theories', and
    ``loads_box.png`` plots them per unit wave amplitude (a swept key other than the period draws no
    theory curve, which keeps the test short)."""
    import taichi_mps.sweep
    from taichi_mps.sweep import gather

    results = {T: {"bodies": {"box": {"wave_loads": {"window": [4.0, 10.0],
                                                     "M_B": {"amplitude": T, "per_wave_amplitude": T / 0.0145}},
                                      "potential_flow": {"exciting": {"M_B": {"amplitude": 2 * T}}},
                                      "potential_flow_tank": {"exciting": {"M_B": {"amplitude": 3 * T}}}}}}
               for T in (0.8, 1.2)}
    monkeypatch.setattr(taichi_mps.sweep, "analyze_run",
                        lambda run_dir, scene: RunAnalysis.from_json(results[float(Path(run_dir).name)]))
    outcomes = [{"status": "completed", "run_dir": str(tmp_path / str(v))} for v in results]
    rows = gather(tmp_path, str(ROOT / "scenes" / "box_in_waves.yaml"), "bodies[0].inertia", list(results), {},
                  outcomes)["variants"]
    assert [r["box.M_B_amplitude"] for r in rows] == [0.8, 1.2]
    assert rows[1]["box.M_B_amplitude_potential_flow"] == 2.4 and rows[1]["box.M_B_amplitude_tank"] == pytest.approx(3.6)
    assert (tmp_path / "loads_box.png").stat().st_size > 10_000


def test_a_held_body_period_sweep_draws_the_exciting_loads(tmp_path, monkeypatch):
    """Swept over the period, the loads plot draws potential flow's exciting loads in open water and in
    the tank (the box's eigenfunction expansion, cheap enough to draw whole)."""
    import taichi_mps.sweep
    import taichi_mps.theory.potential_flow
    from taichi_mps.sweep import gather

    calls = []
    real = taichi_mps.theory.potential_flow.FloatingBox.coefficients
    monkeypatch.setattr(taichi_mps.theory.potential_flow.FloatingBox, "coefficients",
                        lambda self, omega: calls.append(omega) or real(self, omega))
    results = {T: {"bodies": {"box": {"wave_loads": {"window": [4.0, 10.0],
                                                     **{c: {"amplitude": 1.0, "per_wave_amplitude": 50.0}
                                                        for c in ("Fx", "Fy", "M_B")}}}}}
               for T in (0.8, 1.2)}
    monkeypatch.setattr(taichi_mps.sweep, "analyze_run",
                        lambda run_dir, scene: RunAnalysis.from_json(results[float(Path(run_dir).name)]))
    outcomes = [{"status": "completed", "run_dir": str(tmp_path / str(v))} for v in results]
    gather(tmp_path, str(ROOT / "scenes" / "box_in_waves.yaml"), "wavemaker.period", list(results),
           {"bodies[0].free": []}, outcomes)
    assert len(calls) == 60 + 120                          # open water and the tank, all three loads at once
    assert (tmp_path / "loads_box.png").stat().st_size > 10_000
