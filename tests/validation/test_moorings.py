"""Mooring lines (``bodies[i].moorings``): linear springs from an anchor to a fairlead on the body.

The line's mechanics are checked without water against the spring-mass oscillator and the taut line's
stiffness (axial ``k e e^T`` plus the pretension's geometric ``T/l (I - e e^T)``); the theory of a moored
body against the same matrices; and one MPS run, the paper's box moored in surge in still water,
against potential flow's natural surge period.
"""
import csv
import math

import numpy as np
import pytest

from taichi_mps.mps.rigid_body import make_bodies, mooring_matrices, spec_mooring_matrices
from taichi_mps.errors import ConfigError
from taichi_mps.scene_checks.problems import load_scene


def _scene(moorings, free=("surge",), dt=0.002, end=1.0, tank=3.0, sponge=None, spacing=0.02, output=None, **body):
    b = {"name": "box", "size": [0.3, 0.1], "center": [0.5 * tank, 0.9], "mass": 15.0, "inertia": 0.36,
         "free": list(free), "moorings": moorings, **body}
    s = {"name": "moored", "discretisation": {"spacing": spacing}, "time": {"dt": dt, "end": end},
         "tank": {"length": tank, "height": 1.2}, "water": {"depth": 0.9}, "bodies": [b],
         "solver": {"preconditioner": "multigrid"}}
    if output:
        s["output"] = output
    if sponge:
        s["sponges"] = [{"side": "left", "length": sponge, "strength": 10}, {"side": "right", "length": sponge, "strength": 10}]
    return load_scene(s)


def _pair(k, rest_left, rest_right, xc=1.5, y=0.9, reach=0.5):
    """Two horizontal lines from the box's sides (0.15 m off G, at G's height) to anchors ``reach`` away."""
    return [{"anchor": [xc - reach, y], "fairlead": [xc - 0.15, y], "stiffness": k, "rest_length": rest_left},
            {"anchor": [xc + reach, y], "fairlead": [xc + 0.15, y], "stiffness": k, "rest_length": rest_right}]


def test_two_taut_lines_make_a_spring_mass_oscillator_about_their_balance():
    """No water: a 15 kg/m body on two pretensioned lines of 100 N/m swings with the period
    ``2 pi sqrt(m / 2k)`` = 1.7207 s (measured 1.7208 s) about the point where the two tensions balance
    (x0 - 15 mm here); a line never pushes."""
    scene = _scene(_pair(100.0, 0.30, 0.33), added_mass=[0, 0, 0])
    [body] = make_bodies(scene, [(0, 0)])
    lines = body.mooring_lines()
    assert [round(line["tension"], 9) for line in lines] == [5.0, 2.0]
    assert body.mooring_force() == pytest.approx([-3.0, 0.0, 0.0], abs=1e-12)
    dt = 0.002
    x = []
    for n in range(5000):
        body.advance(np.zeros(3), (n + 1) * dt, dt)
        x.append(body.state[0])
        assert all(line["tension"] >= 0.0 for line in body.mooring_lines())
    x = np.array(x)
    t = dt * np.arange(1, x.size + 1)
    centred = x - x.mean()
    ups = t[1:][(centred[:-1] < 0) & (centred[1:] >= 0)]
    assert np.mean(np.diff(ups)) == pytest.approx(2 * math.pi * math.sqrt(15.0 / 200.0), rel=2e-3)
    assert 0.5 * (x.max() + x.min()) == pytest.approx(1.5 - 0.015, abs=1e-5)
    assert 0.5 * (x.max() - x.min()) == pytest.approx(0.015, rel=1e-3)


def test_a_slack_line_carries_nothing_and_a_spring_pushes():
    """The right line is 0.4 m long at rest and 0.35 m at the start: slack, no tension, no damping
    force; with ``compression: true`` it is a spring and pushes the body left with k * 0.05 m."""
    slack = _pair(100.0, 0.30, 0.40)
    slack[1]["damping"] = 50.0
    [body] = make_bodies(_scene(slack), [(0, 0)])
    body.state[3] = 0.2                                  # moving right: the slack line shortens, no force
    assert [line["tension"] for line in body.mooring_lines()][1] == 0.0
    spring = _pair(100.0, 0.30, 0.40)
    spring[1]["compression"] = True
    [body] = make_bodies(_scene(spring), [(0, 0)])
    right = body.mooring_lines()[1]
    assert right["tension"] == pytest.approx(-5.0) and right["force"][0] == pytest.approx(-5.0)


def test_the_linearised_stiffness_of_a_sloping_taut_line():
    """One line from the floor to the box's bottom corner, 100 N/m, pretension 4 N/m: the translation
    block is ``k e e^T + T/l (I - e e^T)`` and the roll stiffness is the line's moment's derivative
    (central differences against the closed form ``r x F`` turned with the body)."""
    xc = 1.5
    line = {"anchor": [xc - 0.6, 0.0], "fairlead": [xc - 0.15, 0.85], "stiffness": 100.0}
    dx, dy = 0.6 - 0.15, 0.85
    length = math.hypot(dx, dy)
    line["rest_length"] = length - 0.04
    scene = _scene([line], free=("surge", "heave", "roll"))
    K, B = spec_mooring_matrices(scene.bodies[0], scene)
    e = np.array([dx, dy]) / length
    tension = 100.0 * 0.04
    expected = 100.0 * np.outer(e, e) + tension / length * (np.eye(2) - np.outer(e, e))
    assert K[:2, :2] == pytest.approx(expected, rel=1e-6)
    assert np.abs(B).max() == 0.0
    [body] = make_bodies(scene, [(0, 0)])

    def moment(theta):
        body.state[2] = theta
        return body.mooring_lines()[0]["moment"]

    h = 1e-5
    assert K[2, 2] == pytest.approx(-(moment(h) - moment(-h)) / (2 * h), rel=1e-5)
    damped = dict(line, damping=30.0)
    [body] = make_bodies(_scene([damped], free=("surge", "heave", "roll")), [(0, 0)])
    _, B = mooring_matrices(body)
    assert B[:2, :2] == pytest.approx(30.0 * np.outer(e, e), rel=1e-6)


def test_bad_moorings_name_their_key():
    cases = [
        (dict(moorings=_pair(100.0, 0.3, 0.3), free=()), "bodies[0].moorings", "free is empty"),
        (dict(moorings=[{"anchor": [5.0, 0.0], "fairlead": [1.35, 0.9], "stiffness": 10.0}]),
         "bodies[0].moorings[0].anchor", "outside the tank"),
        (dict(moorings=[{"anchor": [1.35, 0.9], "fairlead": [1.35, 0.9], "stiffness": 10.0}]),
         "bodies[0].moorings[0].fairlead", "needs a length"),
        (dict(moorings=_pair(1.0e6, 0.3, 0.3)), "bodies[0].moorings[0].stiffness", "too stiff"),
        (dict(moorings=[dict(_pair(100.0, 0.3, 0.3)[0], damping=1.0e5)]), "bodies[0].moorings[0].damping",
         "too damped"),
    ]
    for kw, key, why in cases:
        with pytest.raises(ConfigError) as exc:
            _scene(kw.pop("moorings"), **kw)
        assert key in [k for k, _, _ in exc.value.problems] and why in str(exc.value), exc.value
    with pytest.raises(ConfigError) as exc:
        _scene([{"anchor": [1.0, 0.9], "fairlead": [1.35, 0.9], "stiffness": -1.0}])
    assert "stiffness" in str(exc.value)


def test_potential_flow_of_a_moored_body_resonates_at_its_mooring_period():
    """The moorings' stiffness joins the restoring matrix: the moored box's surge RAO in waves peaks at
    the natural surge period of :func:`potential_flow_decay` (1.266 s on 2 x 300 N/m), where unmoored
    surge has no resonance."""
    from taichi_mps.expectations.bodies import body_theory
    from taichi_mps.analysis.bodies import potential_flow_decay, potential_flow_response

    scene = _scene(_pair(300.0, 0.30, 0.34, xc=2.05), tank=4.1)
    spec = scene.bodies[0]
    mooring = spec_mooring_matrices(spec, scene)
    assert mooring[0][0, 0] == pytest.approx(600.0, rel=1e-6)
    box = body_theory(spec, scene)
    natural = potential_flow_decay(box, mooring[0][0, 0], spec.body_mass, dof="surge")["period"]
    periods = np.linspace(0.9, 1.8, 31)
    moored = [abs(potential_flow_response(box, 2 * math.pi / T, ["surge"], spec.body_mass, spec.body_inertia, 0.0,
                                          0.01, mooring=mooring)["surge"]) for T in periods]
    free = [abs(potential_flow_response(box, 2 * math.pi / T, ["surge"], spec.body_mass, spec.body_inertia, 0.0,
                                        0.01)["surge"]) for T in periods]
    assert periods[int(np.argmax(moored))] == pytest.approx(natural, abs=0.03)
    assert max(moored) > 3 * moored[-1] and np.all(np.diff(free) > 0)


@pytest.mark.xdist_group("moorings")
def test_a_moored_box_swings_in_surge_at_potential_flows_period(tmp_path, capsys):
    """The paper's box on two horizontal lines of 300 N/m (surge stiffness 600 N/m), surge free, released
    20 mm off the lines' balance in still water, dp = 0.02, dt 2 ms, 4.1 m tank with 1 m sponges:
    ``analyze``'s first swing lasts 1.278 s against potential flow's damped 1.266 s (+0.9 %; a11 =
    9.29 kg/m; the first swing of an 8-s run; this one stops at 1.6 s, after it), within 5 %.  It damps faster than radiation alone would (about 0.42 of the amplitude
    left a cycle against 0.71; measured in docs/journal/floating-bodies.md), so only the decay's sign is held:
    each swing smaller.  ``moorings.csv`` holds each line's tension, which matches ``k (l - l0)`` of the
    body's own track in ``bodies.csv``."""
    from taichi_mps.analysis.run import analyze_run
    from taichi_mps.run.simulation import Simulation

    scene = _scene(_pair(300.0, 0.30, 0.34, xc=2.05), tank=4.1, sponge=1.0, end=1.6)
    sim = Simulation(scene, out_dir=tmp_path, frames=False)
    sim.run()
    sim.close()
    result = analyze_run(tmp_path, scene)
    d = result["bodies"]["box"]["surge_decay"]
    assert d["initial_offset"] == pytest.approx(0.02, rel=1e-6)
    assert abs(d["first_period_error"]) < 0.05, d
    swings = np.abs(np.diff(d["extrema"]))
    assert len(swings) >= 2 and np.all(np.diff(swings) < 0), d["extrema"]
    with open(tmp_path / "moorings.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    with open(tmp_path / "bodies.csv", newline="") as f:
        track = {round(float(r["t"]), 6): float(r["x"]) for r in csv.DictReader(f)}
    for r in rows[::50]:
        x = track[round(float(r["t"]), 6)]
        j = int(r["line"])
        length = (x - 0.15 - 1.55) if j == 0 else (2.55 - x - 0.15)
        rest = (0.30, 0.34)[j]
        assert float(r["length"]) == pytest.approx(length, abs=1e-9)
        assert float(r["tension"]) == pytest.approx(max(0.0, 300.0 * (length - rest)), abs=1e-6)
    kept = sim.mooring_histories()["box"][1]
    assert kept["tension"] == pytest.approx([float(r["tension"]) for r in rows if r["line"] == "1"], abs=1e-12)
    lines = result["bodies"]["box"]["moorings"]
    assert lines["0"]["max"] == pytest.approx(max(float(r["tension"]) for r in rows if r["line"] == "0"))
    from taichi_mps.cli import main

    assert main(["analyze", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert f"box: moored surge, first swing {d['periods'][0]:.4g} s" in out and "(potential flow 1.266 s" in out
    assert f"box: mooring 1 tension mean {lines['1']['mean']:.4g} N/m" in out


def test_a_resumed_run_keeps_one_mooring_row_per_output_time(tmp_path):
    """Rows the killed run wrote after its checkpoint are dropped on ``--resume`` (as for bodies.csv):
    one row a line at each output time, in order, and the rows up to the checkpoint as first written."""
    from taichi_mps.run.simulation import Simulation

    scene = _scene(_pair(300.0, 0.30, 0.34, xc=1.0), tank=2.0, end=0.1, dt=0.002,
                   output={"interval": 0.01, "checkpoint_interval": 0.05})
    part = Simulation(scene, out_dir=tmp_path, frames=False)
    assert part.run(until=0.08) == "completed"
    part.close()
    read = lambda: [(float(r["t"]), int(r["line"]), r["tension"]) for r in csv.DictReader(open(tmp_path / "moorings.csv", newline=""))]
    before = read()
    assert len(before) == 2 * 9
    resumed = Simulation(scene, out_dir=tmp_path, frames=False, resume=True)
    assert resumed.time == pytest.approx(0.05, abs=1e-12)
    assert resumed.run() == "completed"
    resumed.close()
    after = read()
    assert [(round(t, 9), j) for t, j, _ in after] == [(round(0.01 * k, 9), j) for k in range(11) for j in (0, 1)]
    assert after[:12] == before[:12]
    assert len(resumed.mooring_histories()["box"][0]["t"]) == 11


def test_potential_flows_line_tension_is_the_moorings_stiffness_along_the_line():
    """In regular waves the first-harmonic tension of a taut leg (``analyze``'s ``potential_flow`` beside
    the measured one) is ``e . K xi``: the line's direction times the moorings' linearised force
    (:func:`mooring_matrices`, whose geometric part acts across the line) for potential flow's motions.
    The measured figures (scenes/moored_box_in_waves.yaml at dp = 0.01): 4.15 / 4.11 N/m against 4.09 /
    4.14 in the tank."""
    from taichi_mps.expectations.hydrostatics import hydrostatics
    from taichi_mps.analysis.bodies import _tension_theory, potential_flow_response
    from taichi_mps.expectations.bodies import body_theory

    scene = load_scene("scenes/moored_box_in_waves.yaml")
    spec = scene.bodies[0]
    K, _ = spec_mooring_matrices(spec, scene)
    [body] = make_bodies(scene, [(0, 0)])
    box = body_theory(spec, scene)
    xi = potential_flow_response(box, 2 * math.pi / scene.wavemaker.period, spec.free, spec.body_mass,
                                 spec.body_inertia, hydrostatics(spec, scene)["C44"], 0.5 * scene.wavemaker.height,
                                 mooring=(K, np.zeros((3, 3))))
    q = np.array([xi["surge"], xi["heave"], xi["roll"]])
    for j, line in enumerate(body.mooring_lines()):
        anchor = np.array(spec.moorings[j].anchor)
        e = (np.array(line["fairlead"]) - anchor) / line["length"]
        one = spec.model_copy(update={"moorings": [spec.moorings[j]]})
        Kj, _ = spec_mooring_matrices(one, scene)
        assert _tension_theory(spec, scene)[j]["potential_flow"] == pytest.approx(abs(e @ (Kj[:2, :] @ q)), rel=1e-5)
