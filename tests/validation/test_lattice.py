"""The hexagonal initial lattice (``discretisation.lattice: hexagonal``) against the square one.

Why it exists (docs/journal/floating-bodies.md): stirred water recrystallises from the square lattice into a
hexagonal one, and at the paper's re = 2.3 dp a hexagonal lattice of the same area per particle has a
number density 2.28 % above the square lattice's n0, so water held at n = n0 expands by 1.52 % in area.
"""
import math

import numpy as np
import pytest

from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.mps.operators import LatticeConstants, kernel_weight_np
from taichi_mps.geometry.lattice import DUMMY, FLUID, HEX_A, HEX_H, PISTON, WALL
from taichi_mps.setup.particles import build_particles, lattice_geometry


def _tank(**over):
    data = {"name": "hex", "discretisation": {"spacing": 0.02, "lattice": "hexagonal"}, "time": {"dt": 0.002, "end": 1},
            "tank": {"length": 2.1, "height": 1.2}, "water": {"depth": 0.9}}
    data.update(over)
    return load_scene(data)


def test_a_hexagonal_lattice_of_the_same_area_is_denser_at_the_papers_cutoff():
    """The lattice sums behind the square lattice's expansion: at re = 2.3 dp the ideal hexagonal lattice
    of area dp^2 (18 neighbours: 6 each at a, sqrt(3) a, 2a, a = 1.0746 dp) has n = 1.0228 n0(square);
    at re = 2.1 dp 0.9966 n0 (its water would shrink, as measured: README)."""
    a = HEX_A
    assert a * HEX_H == pytest.approx(1.0, rel=1e-12)
    for re_ratio, expected in ((2.3, 1.0228), (2.1, 0.9966)):
        square = LatticeConstants.compute(1.0, re_ratio).n0
        hexagonal = LatticeConstants.compute(1.0, re_ratio, cell=(HEX_A, HEX_H)).n0
        shells = [(6, a), (6, math.sqrt(3) * a), (6, 2 * a)]
        by_hand = sum(k * float(kernel_weight_np(r, re_ratio)) for k, r in shells if r < re_ratio)
        assert hexagonal == pytest.approx(by_hand, rel=1e-12)
        assert hexagonal / square == pytest.approx(expected, abs=1e-4)


def test_hexagonal_scene_fills_the_water_exactly_and_starts_at_n0():
    """The fitted lattice fills length x depth exactly (whole rows and sites), close to the ideal aspect;
    the lattice runs on into the walls, so every particle of the full support (fluid and wall, away from
    the free surface) starts at n0 exactly, as on the square lattice."""
    from taichi_mps.run.simulation import init_taichi
    from taichi_mps.mps.model import MPSModel

    scene = _tank()
    a, h = lattice_geometry(scene)
    assert h / a == pytest.approx(math.sqrt(3) / 2, rel=0.005)
    assert a * h == pytest.approx(1.0, abs=0.02)
    init_taichi("cpu")
    ps = build_particles(scene)
    model = MPSModel(scene, ps)
    fluid = ps.kind == FLUID
    assert fluid.sum() * model.particle_area == pytest.approx(2.1 * 0.9, rel=1e-12)
    assert ps.position[fluid, 1].max() == pytest.approx(0.9 - 0.5 * h * 0.02, rel=1e-12)
    n = model.fields.number_density.to_numpy() / model.n0
    deep = (ps.kind != DUMMY) & (ps.position[:, 1] < 0.9 - 3.5 * 0.02)
    assert np.abs(n[deep] - 1.0).max() < 1e-12
    # one wall layer: every wall particle has a fluid-side lattice neighbour, no dummy does
    wall, dummy = ps.kind == WALL, ps.kind == DUMMY
    assert wall.sum() > 0 and dummy.sum() > 0
    first_shell = 1.01 * 0.02 * max(a, math.hypot(0.5 * a, h))
    fl = ps.position[fluid]

    def nearest_fluid(sel):
        return np.min(np.hypot(*(ps.position[sel][:, None, :] - fl[None, :, :]).transpose(2, 0, 1)), axis=1)

    assert np.all(nearest_fluid(wall & (ps.position[:, 1] < 0.85)) < first_shell)
    assert np.all(nearest_fluid(dummy) > first_shell)


def test_operators_on_the_hexagonal_lattice():
    """test_operators' fields on the hexagonal lattice of a 0.4 m box: the corrected gradient is exact
    for a linear field; the Laplacian of a quadratic is exact up to the fitted lattice's anisotropy
    (measured 0.11 / 0.25 / 0.18 % on x^2 at aspect errors -0.28 / -0.65 / -0.46 %, dp = 0.02 / 0.01 /
    0.005; bound: half the aspect error); both are second order on a smooth field (error ratios per
    halving 3.6 / 4.0 and 3.7 / 3.9)."""
    from helpers import box_scene, interior, model_for

    k = 2 * np.pi / 0.2
    lap, grad = [], []
    for dp in (0.02, 0.01, 0.005):
        scene = box_scene(dp, **{"discretisation.lattice": "hexagonal"})
        a, h = lattice_geometry(scene)
        aspect_error = abs(h / a / (math.sqrt(3) / 2) - 1)
        model, particles = model_for(scene)
        model.operators.assemble(np.zeros(particles.kind.size, dtype=np.int32))
        x, y = model.fields.position.to_numpy().T
        sel = interior(particles, scene, 4)
        assert np.abs(model.operators.laplacian(x**2)[sel] - 2.0).max() / 2.0 < 0.5 * aspect_error + 1e-9
        assert np.abs(model.operators.pressure_gradient(1000 + 50 * x + 80 * y)[sel] - [50.0, 80.0]).max() < 1e-9
        smooth = np.sin(k * x) * np.cos(k * y)
        lap.append(np.abs(model.operators.laplacian(smooth)[sel] + 2 * k * k * smooth[sel]).max() / (2 * k * k))
        g = model.operators.pressure_gradient(2.0 + smooth)
        exact = np.column_stack([k * np.cos(k * x) * np.cos(k * y), -k * np.sin(k * x) * np.sin(k * y)])
        grad.append(np.abs(g[sel] - exact[sel]).max() / k)
    for errors in (lap, grad):
        assert all(e0 / e1 > 3.3 for e0, e1 in zip(errors[:-1], errors[1:]))


def test_hexagonal_wave_tank_has_its_piston_and_beach_and_reads_the_still_depth():
    from taichi_mps.run.probes import evaluate_gauges

    scene = _tank(tank={"length": 5.5, "height": 1.5},
                  wavemaker={"type": "piston", "period": 0.8, "height": 0.05},
                  beach={"start": 4.0, "slope": 0.5},
                  gauges=[{"name": "g", "type": "elevation", "x": 1.05}])
    ps = build_particles(scene)
    piston = ps.boundary == PISTON
    assert np.any(piston & (ps.kind == WALL)) and np.all(ps.position[piston, 0] < 0)
    fluid = ps.position[ps.kind == FLUID]
    assert np.all(fluid[:, 1] > 0.5 * (fluid[:, 0] - 4.0))
    assert np.all(ps.dummy_wall[ps.kind == DUMMY] >= 0)
    state = {"kind": ps.kind, "position": ps.position, "pressure": np.zeros(len(ps.kind))}
    assert evaluate_gauges(scene, state)["g"] == pytest.approx(0.0, abs=1e-12)


def test_stirred_hexagonal_water_keeps_its_volume():
    """Forced roll 5 deg at T = 0.8 s (test_bodies' case), dp = 0.02, dt = 4 ms, 6 s, started hexagonal.

    At dt = 4 ms (2026-12-24; 2 ms and 8 s until then, 4,000 steps against 1,500), measured with this
    test's code: started hexagonal, the area per particle -0.015 %, |psi6| 0.998, the level from the 2-4 s
    to the 4-6 s window -0.25 mm, a44 +11.1 %; the square lattice fails each of the first three as before:
    +0.64 %, 0.473, +2.57 mm (a44 +7.0 %).  To 8 s at 4 ms: hexagonal -0.030 %, 0.997, -0.51 mm (6-8 s),
    +11.2 %; square +1.01 %, 0.661, +4.26 mm.  The figures below are at 2 ms over 8 s.

    Measured with the same test on the square lattice (it fails): |psi6| 0.45 at 8 s, the interior's
    Voronoi area per particle +0.60 %, the mean level at four gauges +3.4 mm from the 2-4 s to the 6-8 s
    window, a44 +8.1 % against BEM over 1.6-8 s.  Started hexagonal (the box on the same lattice): the
    area per particle 1.0148 -> 1.0146 dp^2 (the lattice's own), |psi6| 0.99, the level -0.4 mm, a44
    0.1336 kg m^2 (+16.0 %).  Bounds: the area within 0.1 %, |psi6| above 0.95, the level within
    1.5 mm, a44 within 20 % (issue 4's 15 % is held by the square lattice's test in test_bodies.py)."""
    import tempfile
    from pathlib import Path

    from scipy.spatial import Voronoi, cKDTree

    from taichi_mps.analysis.bodies import analyze_bodies
    from taichi_mps.run.simulation import Simulation

    period, dp = 0.8, 0.02
    gauges = [{"name": f"g{k}", "type": "elevation", "x": x} for k, x in enumerate((0.35, 0.6, 1.5, 1.75))]
    scene = _tank(sponges=[{"side": "left", "length": 0.5, "strength": 10},
                           {"side": "right", "length": 0.5, "strength": 10}],
                  bodies=[{"name": "box", "size": [0.3, 0.1], "center": [1.05, 0.9], "density": 500, "inertia": 0.36,
                           "motion": {"dof": "roll", "amplitude": 5.0, "period": period, "ramp_periods": 1}}],
                  time={"dt": 0.004, "end": 6.0}, gauges=gauges,
                  solver={"preconditioner": "multigrid"}, output={"interval": 0.004})

    def packing(state):
        p = state["position"][state["kind"] == FLUID]
        inner = np.flatnonzero((p[:, 1] > 0.15) & (p[:, 1] < 0.65) & (np.abs(p[:, 0] - 1.05) > 0.3)
                               & (p[:, 0] > 0.2) & (p[:, 0] < 1.9))
        vor = Voronoi(p)
        areas = []
        for i in inner:
            v = vor.vertices[vor.regions[vor.point_region[i]]]
            areas.append(0.5 * abs(np.dot(v[:, 0], np.roll(v[:, 1], 1)) - np.dot(v[:, 1], np.roll(v[:, 0], 1))))
        tree = cKDTree(p)
        psi6 = []
        for i in inner:
            idx = [j for j in tree.query_ball_point(p[i], 1.3 * dp) if j != i]
            theta = np.arctan2(*(p[idx] - p[i])[:, ::-1].T)
            psi6.append(abs(np.exp(6j * theta).mean()))
        return np.mean(areas) / dp**2, np.mean(psi6)

    with tempfile.TemporaryDirectory() as tmp:
        sim = Simulation(scene, out_dir=tmp, frames=False)
        area0, _ = packing(sim.state())
        assert sim.run() == "completed", sim.diagnosis
        area1, psi6 = packing(sim.state())
        sim.close()
        g = np.genfromtxt(Path(tmp) / "gauges.csv", delimiter=",", names=True)
        result = analyze_bodies(Path(tmp), scene, start=2 * period)["box"]["forced"]
    level = np.column_stack([g[f"g{k}"] for k in range(4)]).mean(axis=1)
    drift = level[(g["t"] > 4) & (g["t"] <= 6)].mean() - level[(g["t"] > 2) & (g["t"] <= 4)].mean()
    assert abs(area1 / area0 - 1) < 0.001
    assert psi6 > 0.95
    assert abs(drift) < 0.0015
    assert abs(result["added_inertia_error"]) < 0.20


def test_a_box_on_the_hexagonal_lattice_owns_its_perimeter():
    """The box's sites are the lattice's inside its outline; the face segments add up to each face."""
    from taichi_mps.setup.bodies import box_particles

    scene = _tank(bodies=[{"name": "box", "size": [0.3, 0.1], "center": [1.05, 0.9], "density": 500, "free": []}])
    bp = box_particles(scene.bodies[0], 0.02, lattice_geometry(scene))
    for normal, size in (((0, -1), 0.3), ((0, 1), 0.3), ((-1, 0), 0.1), ((1, 0), 0.1)):
        total = bp.face_geometry[(bp.face_a == normal).all(axis=1), 0].sum()
        total += bp.face_geometry[(bp.face_b == normal).all(axis=1), 3].sum()
        assert total == pytest.approx(size, rel=1e-12)
    assert np.all(np.abs(bp.face_geometry[:, [1, 4]]) <= 0.02 * max(lattice_geometry(scene)) + 1e-12)
    ps = build_particles(scene)
    fluid = ps.position[ps.kind == FLUID]
    body = ps.position[ps.boundary >= 3]
    d = np.min(np.hypot(*(fluid[:, None, :] - body[None, :, :]).transpose(2, 0, 1)), axis=1)
    assert d.min() > 0.9 * 0.02 * lattice_geometry(scene)[1]       # lattice neighbours, no overlap


@pytest.mark.parametrize("degrees", [0.0, 10.0])
def test_box_on_the_hexagonal_lattice_feels_the_hydrostatic_load(degrees):
    """test_bodies' held box (0.3 m x 0.1 m, draft 0.05 m, dp = 0.01, 0.3-0.8 s) on the hexagonal lattice:
    upright, rho g A within 2 % and no moment (measured -0.39 %, -0.004 N m); heeled 10 deg, the
    wall-sided restoring moment within 5 % (+0.31 %).  Before the box was put on the fluid's lattice
    (its own square lattice in a hexagonal fluid), the upright box felt 9 % less than rho g A."""
    from taichi_mps.expectations.hydrostatics import hydrostatics, wall_sided_moment
    from taichi_mps.run.simulation import Simulation

    scene = load_scene({"name": "hold", "discretisation": {"spacing": 0.01, "lattice": "hexagonal"},
                        "time": {"dt": 1e-3, "end": 0.8}, "tank": {"length": 0.9, "height": 0.4}, "water": {"depth": 0.2},
                        "bodies": [{"name": "box", "size": [0.3, 0.1], "center": [0.45, 0.2], "density": 500.0,
                                    "initial_roll_deg": degrees, "free": []}]})
    sim = Simulation(scene)
    body = sim.model.bodies[0]
    rows = []
    sim.add_callback(lambda s: rows.append((s.time, *body.load)))
    assert sim.run() == "completed", sim.diagnosis
    rows = np.array([r for r in rows if r[0] >= 0.3])
    if degrees == 0.0:
        buoyancy = hydrostatics(scene.bodies[0], scene)["buoyancy"]
        assert abs(rows[:, 2].mean() / buoyancy - 1) < 0.02
        assert abs(rows[:, 3].mean()) < 0.02
    else:
        reference = -wall_sided_moment(scene.bodies[0], scene, math.radians(degrees))
        assert rows[:, 3].mean() == pytest.approx(reference, rel=0.05)


@pytest.mark.parametrize("dy", [-0.004, 0.0, 0.002])
def test_the_level_the_particles_fill_beside_a_box_is_reported(dy):
    """Sites are cleared whole round a body, so the water's volume is not the nominal one: for a box
    piercing the surface of a tank of length L, the particles fill the level h with
    L h = N dp^2 + B keel (the box displacing B (h - keel)).  Aligned (dy = 0) the level is the depth."""
    from taichi_mps.setup.particles import particle_fill_level

    s = load_scene({"name": "b", "discretisation": {"spacing": 0.01}, "time": {"dt": 1e-3, "end": 0.8},
                    "tank": {"length": 0.9, "height": 0.4}, "water": {"depth": 0.2},
                    "bodies": [{"name": "box", "size": [0.3, 0.1], "center": [0.45, 0.2 + dy], "density": 500.0}]})
    p = build_particles(s)
    n = int(np.count_nonzero(p.kind == FLUID))
    keel = 0.15 + dy
    expected = (n * 1e-4 - 0.3 * keel) / (0.9 - 0.3)
    fill = particle_fill_level(s, p)
    assert fill["level"] == pytest.approx(expected, abs=1e-12)
    if dy == 0.0:
        assert fill["offset"] == pytest.approx(0.0, abs=1e-12)
    else:
        assert abs(fill["offset"]) > 5e-4                                # a millimetre or more here
