"""Physics at coarse resolution: hydrostatics, still water, dam break, the CG solver against scipy."""
import math

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from helpers import box_scene
from taichi_mps.scene.schema import Body
from taichi_mps.geometry.lattice import FLUID
from taichi_mps.mps.grounding import LabelGrounding, SweepGrounding
from taichi_mps.run.simulation import Simulation


def _still(spacing, end, depth=0.4):
    scene = box_scene(spacing, length=0.8, height=0.6, depth=depth, end=end)
    return Simulation(scene), scene


def _surface_level(scene):
    """Where the scheme puts P = 0: at the water's level, half a row above the top particles' centres."""
    return scene.water.depth


def _bottom_pressure_error(sim, scene):
    st = sim.state()
    dp = scene.spacing
    fl = (st["kind"] == FLUID) & (st["position"][:, 1] < 1.5 * dp)
    fl &= (st["position"][:, 0] > 0.2) & (st["position"][:, 0] < 0.6)
    ref = scene.physics.density * scene.physics.gravity * (_surface_level(scene) - st["position"][fl, 1])
    return st["pressure"][fl].mean() / ref.mean() - 1.0, st


@pytest.mark.parametrize("spacing", [0.02, 0.01])
def test_still_water_is_hydrostatic_over_the_first_fifth_of_a_second(spacing):
    """Bottom pressure against the discrete hydrostatic rho g (level - y) (:func:`_surface_level`), time-averaged over
    0.1-0.2 s, within 2 %; maximum speed at 0.2 s below 1 % of sqrt(g h); no particle lost."""
    sim, scene = _still(spacing, 0.2)
    errors = []
    sim.add_callback(lambda s: errors.append(_bottom_pressure_error(s, scene)[0]), interval=0.02)
    assert sim.run(until=0.1) == "completed"
    errors.clear()
    assert sim.run(until=0.2) == "completed"
    assert abs(np.mean(errors)) < 0.02
    assert np.std(errors) < 0.01
    st = sim.state()
    fl = st["kind"] == FLUID
    speed = np.linalg.norm(st["velocity"][fl], axis=1)
    assert speed.max() < 0.01 * math.sqrt(scene.physics.gravity * scene.water.depth)
    top = st["position"][fl, 1].max() + spacing / 2
    assert abs(top - scene.water.depth) < spacing / 2


@pytest.fixture(scope="module", params=[(0.02, 0.4), (0.025, 0.3)], ids=["dp0.02-h0.4", "dp0.025-h0.3"])
def ten_seconds_of_still_water(request):
    """0.8 m x 0.4 m of water at dp = 0.02, and 0.8 m x 0.3 m at dp = 0.025 (issue 2: 0.3-0.5 m deep, two
    coarse spacings), 10 s each; samples every 0.1 s after the first 0.2 s."""
    from taichi_mps.geometry.surface import surface_height
    spacing, depth = request.param
    sim, scene = _still(spacing, 10.0, depth)
    dp = scene.spacing
    samples = {"vmax": [], "v99": [], "bottom": [], "surface": [], "volume": []}

    def sample(s):
        if s.time < 0.2 - 1e-9:
            return
        err, st = _bottom_pressure_error(s, scene)
        fl = st["kind"] == FLUID
        speed = np.linalg.norm(st["velocity"][fl], axis=1)
        samples["vmax"].append(speed.max())
        samples["v99"].append(np.percentile(speed, 99))
        samples["bottom"].append(err)
        pos = st["position"][fl]
        samples["surface"].append([surface_height(pos, x, dp) for x in np.arange(0.05, 0.8, 0.1)])
        n = st["number_density"][fl]
        samples["volume"].append(dp * dp * np.minimum(1.0, s.model.n0 / n).sum())

    sim.add_callback(sample, interval=0.1)
    status = sim.run()
    return status, scene, {k: np.asarray(v) for k, v in samples.items()}


def test_still_water_stays_hydrostatic_and_flat_for_ten_seconds(ten_seconds_of_still_water):
    status, scene, s = ten_seconds_of_still_water
    assert status == "completed"                                   # no particle lost or out of the tank
    c = math.sqrt(scene.physics.gravity * scene.water.depth)
    assert abs(s["bottom"].mean()) < 0.02                          # time-averaged bottom pressure
    assert s["bottom"].std() < 0.01                                 # and its fluctuation
    assert np.abs(s["surface"] - scene.water.depth).max() < scene.spacing / 2
    assert abs(s["volume"][-1] / s["volume"][0] - 1) < 0.005
    assert s["v99"].max() < 0.01 * c                               # measured 0.0044 / 0.0065 c at worst (README)


def test_still_water_maximum_speed_below_one_percent(ten_seconds_of_still_water):
    """Issue 2's criterion, met since ``free_surface: half_row`` (docs/journal/stability.md, round 10: 0.62 % at
    dp = 0.02; with the paper's P = 0 at the surface particles 2.2-3.0 %)."""
    status, scene, s = ten_seconds_of_still_water
    assert s["vmax"].max() < 0.01 * math.sqrt(scene.physics.gravity * scene.water.depth)


def _still_water_system(run_until=None):
    """The still-water tank at dp = 0.02 (run to ``run_until`` first, if given) with the next step's PPE
    assembled: (scene, model, A, b, unknown) of ``model.operators.export_matrix``."""
    sim, scene = _still(0.02, 0.05)
    if run_until is not None:
        sim.run(until=run_until)
    model = sim.model
    model.explicit.forces()
    model.explicit.advance_by(scene.time.dt)
    model.cells.update()
    model.surface.update()
    model.operators.assemble(None, scene.time.dt)
    return (scene, model) + model.operators.export_matrix()


def test_pcg_matches_scipy_on_the_still_water_system():
    scene, model, A, b, unknown = _still_water_system(run_until=0.05)
    assert abs(A - A.T).max() < 1e-9 * abs(A).max()       # symmetric
    p, its, res = model.operators.solve_with_rhs(model.matrix.rhs.to_numpy())
    tol = scene.solver.tolerance
    x = p[unknown]
    assert np.linalg.norm(b - A @ x) <= 1.001 * tol * np.linalg.norm(b)
    inv_diag = 1.0 / A.diagonal()
    M = spla.LinearOperator(A.shape, matvec=lambda v: inv_diag * v)
    ref, info = spla.cg(A, b, rtol=tol, atol=0.0, M=M, maxiter=5000)
    assert info == 0
    # both residuals are below tol ||b||: the solutions agree to the conditioning times the tolerance
    assert np.linalg.norm(x - ref) / np.linalg.norm(ref) < 1e-5


@pytest.mark.parametrize("search", [SweepGrounding, LabelGrounding])
def test_unknowns_cut_off_from_every_dirichlet_row_are_pinned_component_by_component(search):
    """Both grounding searches (the CPU's sweeps, the GPU's label propagation) against scipy's connected
    components: the still-water tank's unknowns cut by three strips wider than re into six pieces,
    Dirichlet weights kept on a few rows only (the first, the last and a middle row of some pieces, so
    the marks must travel both ways in memory order); exactly the pieces without one are pinned, their
    diagonal grown by 1e-3 and no other."""
    import scipy.sparse.csgraph as csgraph

    scene, model, A, _, unknown = _still_water_system()
    re = scene.cutoff_radius
    x, y = model.fields.position.to_numpy().T
    strips = (np.abs(x - 0.27) < 0.55 * re) | (np.abs(x - 0.53) < 0.55 * re) | (np.abs(y - 0.2) < 0.55 * re)
    kept = (model.fields.is_unknown.to_numpy() == 1) & ~strips
    kept_rows = kept[unknown]
    pieces, label = csgraph.connected_components(A[kept_rows][:, kept_rows], directed=False)
    assert pieces == 6
    rows = unknown[kept_rows]                       # particle indices, in memory order
    seeds = []
    for piece, where in ((0, 0), (2, -1), (3, None)):
        members = rows[label == piece]
        seeds.append(members[len(members) // 2] if where is None else members[where])
    weight = np.zeros(model.n)
    weight[seeds] = 1.0
    model.fields.is_unknown.from_numpy(kept.astype(np.int32))
    model.matrix.dirichlet_weight.from_numpy(weight)
    diagonal = model.matrix.diag.to_numpy()
    grounding = search(model.fields, model.matrix)
    pinned = grounding.pin()
    expected = np.isin(label, label[np.isin(rows, seeds)], invert=True)
    assert pinned == expected.sum() > 0
    grown = np.flatnonzero(model.matrix.diag.to_numpy() != diagonal)
    np.testing.assert_array_equal(grown, rows[expected])
    np.testing.assert_allclose(model.matrix.diag.to_numpy()[grown], diagonal[grown] * (1 + 1e-3), rtol=1e-15)
    np.testing.assert_array_equal(np.flatnonzero(grounding.grounded_unknowns()), rows[~expected])
    model.matrix.dirichlet_weight.from_numpy(np.zeros(model.n))
    assert grounding.pin() == kept.sum()                     # no Dirichlet row: all of them


def test_matrix_product_is_the_assembled_matrix_on_rows_of_either_parity():
    """The CG's row product sums a row's entries alternately into two running sums (MPSModel.matvec_row):
    it must still be the assembled matrix's product, on rows of odd and of even length alike."""
    _, model, A, _, unknown = _still_water_system(run_until=0.05)
    lengths = model.matrix.matrix_len.to_numpy()[unknown]
    assert (lengths % 2 == 0).any() and (lengths % 2 == 1).any()
    x = np.random.default_rng(7).standard_normal(model.n)
    product = -model.operators.laplacian(x)[unknown]
    reference = A @ x[unknown]
    assert np.abs(product - reference).max() <= 1e-12 * np.abs(reference).max()


def test_projected_warm_start_is_the_a_norm_closest_combination():
    """CG starts from the combination of the last two pressures that is
    closest to the solution in the A-norm: checked against the 2 x 2 Galerkin system built with scipy on
    the exported matrix, and against the plain start's error."""
    scene, model, A, b, unknown = _still_water_system()
    exact = spla.spsolve(A.tocsc(), b)
    y = model.fields.position.to_numpy()[:, 1]
    rng = np.random.default_rng(3)
    p = np.zeros(model.n)
    q = np.zeros(model.n)
    p[unknown] = exact * 0.9 + 50.0 * rng.standard_normal(unknown.size)       # last step's pressure
    q[unknown] = exact * 1.1 - 30.0 * y[unknown] + 50.0 * rng.standard_normal(unknown.size)
    model.fields.pressure.from_numpy(p)
    model.fields.pressure_previous.from_numpy(q)
    model.pcg.start_alone(scene.solver.tolerance)
    x0 = model.fields.pressure.to_numpy()[unknown]
    pu, qu = p[unknown], q[unknown]
    G = np.array([[pu @ A @ pu, pu @ A @ qu], [qu @ A @ pu, qu @ A @ qu]])
    a, c = np.linalg.solve(G, [pu @ b, qu @ b])
    assert np.abs(x0 - (a * pu + c * qu)).max() < 1e-9 * np.abs(x0).max()
    assert np.array_equal(model.fields.pressure_previous.to_numpy()[unknown], pu)     # P^n kept for the next step
    r = model.pcg.r.to_numpy()[unknown]
    assert np.abs(r - (b - A @ x0)).max() < 1e-9 * np.abs(b).max()

    def a_norm(e):
        return math.sqrt(e @ A @ e)

    # the span's optimum: closer than the plain start (P^n), its extrapolation and the older pressure
    for other in (pu, 2.0 * pu - qu, qu):
        assert a_norm(x0 - exact) < 0.999 * a_norm(other - exact)


def test_a_dam_break_released_leftward_mirrors_the_rightward_one():
    """The same column against the right wall with ``direction: left`` on the front gauge: front,
    wall height and every particle mirror the usual dam break's up to the impact (the solver has no
    preferred side; the probe walks from the other end).  Measured: fronts within 1e-14 m, heights
    1e-13 m, particles 1.3e-12 m after 300 steps; 1e-6 m leaves room for rounding to grow."""
    from taichi_mps.scene_checks.problems import load_scene

    def run(x0, x1, sign):
        L = 0.4
        scene = load_scene({"name": "mirror", "discretisation": {"spacing": 0.01}, "time": {"dt": 5e-4, "end": 0.15},
                            "tank": {"length": L, "height": 0.3}, "water": {"blocks": [{"x": [x0, x1], "y": [0.0, 0.2]}]},
                            "gauges": [{"name": "front", "type": "front", "direction": "right" if sign > 0 else "left"},
                                       {"name": "wall", "type": "column_height", "x": 0.005 if sign > 0 else L - 0.005}],
                            "output": {"interval": 0.01}})
        sim = Simulation(scene)
        assert sim.run() == "completed", sim.diagnosis
        h, st = sim.histories(), sim.state()
        pos = st["position"][st["kind"] == FLUID]
        if sign < 0:
            pos[:, 0] = L - pos[:, 0]
        return (h["front"] if sign > 0 else L - h["front"]), h["wall"], pos

    front_r, wall_r, pos_r = run(0.0, 0.1, +1)
    front_l, wall_l, pos_l = run(0.3, 0.4, -1)
    assert front_r[0] == pytest.approx(0.1, abs=1e-12) and front_l[0] == pytest.approx(0.1, abs=1e-12)
    assert front_r[-1] > 0.25                                       # it ran most of the way
    assert np.abs(front_r - front_l).max() < 1e-6
    assert np.abs(wall_r - wall_l).max() < 1e-6
    from scipy.spatial import cKDTree
    assert pos_r.shape == pos_l.shape and cKDTree(pos_l).query(pos_r)[0].max() < 1e-6


def test_dam_break_front_advances_monotonically():
    """Column 0.1 m x 0.2 m at dp = 0.005 through the impact on the far wall (0.4 m) to t = 0.6 s.
    The front gauge resolves one particle spacing, so 'monotonic' allows one spacing back."""
    from taichi_mps.scene_checks.problems import load_scene
    scene = load_scene("scenes/dam_break.yaml")
    sim = Simulation(scene)
    n_fluid = sim.particles.count["fluid"]
    assert sim.run() == "completed"
    h = sim.histories()
    front = h["front"]
    assert np.all(np.diff(front) > -1.0 * scene.spacing)
    assert front[-1] > scene.tank.length - scene.spacing          # it reached the far wall
    assert np.all(np.diff(h["h_wall"]) < 0.5 * scene.spacing)      # the column only falls
    st = sim.state()
    fl = st["kind"] == FLUID
    assert fl.sum() == n_fluid
    p = st["position"][fl]
    assert p[:, 0].min() > -0.5 * scene.spacing and p[:, 0].max() < scene.tank.length + 0.5 * scene.spacing
    assert p[:, 1].min() > -0.5 * scene.spacing


def test_fluid_rows_see_the_bodies_velocities_and_not_the_tanks():
    """A velocity given to the tank's wall particles, or to a held box's, changes the wall rows' right-hand
    side; the fluid rows' only for the body (its Neumann condition counted in both rows of a fluid-body
    pair, the tank's in the wall rows alone)."""
    from helpers import model_for
    from taichi_mps.geometry.lattice import FIRST_BODY, WALL

    scene = box_scene(0.02, length=0.6, height=0.4, depth=0.3)
    scene = scene.model_copy(update={"bodies": [Body(name="box", size=(0.2, 0.1), center=(0.3, 0.3), density=500.0)]})
    model, particles = model_for(scene)
    model.cells.update()
    model.surface.update()
    kind, boundary = particles.kind, particles.boundary

    def changed_rows(moving):
        def rhs(speed):
            v = np.zeros((kind.size, 2))
            v[moving] = (0.0, speed)
            model.fields.velocity.from_numpy(v)
            model.operators.assemble(None, scene.time.dt)
            return model.matrix.rhs.to_numpy()
        still, moved = rhs(0.0), rhs(0.01)
        unknown = model.fields.is_unknown.to_numpy() == 1
        return set(kind[unknown & (np.abs(moved - still) > 1e-9 * np.abs(still).max())])

    tank = changed_rows((kind == WALL) & (boundary < FIRST_BODY))
    body = changed_rows(boundary >= FIRST_BODY)
    assert WALL in tank and WALL in body
    assert FLUID not in tank
    assert FLUID in body


def _stoker_wet_bed(h0: float, h1: float, g: float) -> tuple[float, float]:
    """Stoker's (1957) shallow-water dam break onto a wet bed: a column of depth ``h0`` released onto
    still water of depth ``h1``; returns (the bore's speed S, the depth hm behind it), the root of the
    rarefaction's ``u + 2 sqrt(g h) = 2 sqrt(g h0)`` and the bore's jump conditions
    ``S = sqrt(g hm (hm + h1) / (2 h1))``, ``u = S (1 - h1 / hm)``."""
    from scipy.optimize import brentq

    def speed(hm):
        return math.sqrt(g * hm * (hm + h1) / (2.0 * h1))

    hm = brentq(lambda hm: speed(hm) * (1.0 - h1 / hm) + 2.0 * math.sqrt(g * hm) - 2.0 * math.sqrt(g * h0),
                h1 * (1.0 + 1e-9), h0)
    return speed(hm), hm


def test_a_dam_break_over_a_wet_bed_runs_a_bore_of_stokers_depth_and_speed():
    """A 0.3 m column released onto a 0.04 m bed (h1/h0 = 0.133; Stoker: S = 1.664 m/s, hm = 0.1316 m).
    The floor band of a front gauge is full from the start (``check`` warns), so the bore is read at
    ``level: 0.06``.  The depth behind the bore at 1.0 m is shallow-water theory's within 6 %
    (measured -0.6 to -1.8 % in runs of this scene).  The front's mean speed from 0.2 s to the far
    wall is only bounded, within 25 %: the bore forms as a plunging jet whose touch-downs move the
    front by up to 0.25 m at once, which shallow-water theory has no part in: +4, +12 and +14 % in
    runs of this tank at three output intervals, +1.5 % in a 2 m tank (the dry bed's front, 2 sqrt(g h0),
    would be +106 %)."""
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.scene_checks.warnings import scene_warnings

    data = {"name": "wet_bed", "discretisation": {"spacing": 0.01},
            "time": {"dt": 0.002, "end": 0.7, "adaptive": True, "courant": 0.2},
            "tank": {"length": 1.6, "height": 0.5},
            "water": {"blocks": [{"x": [0.0, 0.4], "y": [0.0, 0.3]}, {"x": [0.4, 1.6], "y": [0.0, 0.04]}]},
            "gauges": [{"name": "on_floor", "type": "front"}, {"name": "bore", "type": "front", "level": 0.06},
                       {"name": "depth", "type": "column_height", "x": 1.0}],
            "output": {"interval": 0.02}}
    scene = load_scene(data)
    warned = [w for w in scene_warnings(scene) if w.startswith("gauges[")]
    assert len(warned) == 1 and warned[0].startswith("gauges[0]") and "above 0.04 m" in warned[0]
    S, hm = _stoker_wet_bed(0.3, 0.04, scene.physics.gravity)
    assert S == pytest.approx(1.6643, abs=1e-4) and hm == pytest.approx(0.1316, abs=1e-4)
    sim = Simulation(scene)
    assert sim.run() == "completed", sim.diagnosis
    h = sim.histories()
    t, bore, depth = (np.asarray(h[k]) for k in ("t", "bore", "depth"))
    assert np.all(np.asarray(h["on_floor"]) > 1.58)              # the bed's end: what the warning says
    assert bore[0] == pytest.approx(0.4, abs=0.011)
    arrival = t[np.argmax(depth > 0.5 * (0.04 + hm))]
    behind = (t > arrival + 0.1) & (t < arrival + 0.25)
    assert behind.sum() >= 5
    assert depth[behind].mean() == pytest.approx(hm, rel=0.06)
    reach = np.argmax(bore > 1.55)
    assert reach > 0
    i0 = np.argmin(np.abs(t - 0.2))
    mean_speed = (bore[reach] - bore[i0]) / (t[reach] - t[i0])
    assert mean_speed == pytest.approx(S, rel=0.25)


@pytest.mark.parametrize("lattice", ["square", "hexagonal"])
def test_the_runup_gauge_reads_the_waters_edge_on_the_beach(lattice):
    """Still water on a 1:3.3 beach reads 0 on either lattice; the water lowered by 20 mm reads -20 mm
    to within a row; a swash tongue two particles thick run up the slope reads its top, and neither a
    drop beyond a gap along the slope nor a single stranded layer above it counts (the default
    thickness, one spacing); with ``level: 0`` the stranded layer is read as the edge."""
    from taichi_mps.scene_checks.problems import load_scene
    from taichi_mps.run.probes import evaluate_gauges
    from taichi_mps.geometry.surface import runup_elevation
    from taichi_mps.setup.particles import build_particles, lattice_geometry

    dp, depth, start, slope = 0.01, 0.25, 1.0, 0.3
    scene = load_scene({"name": "beach", "discretisation": {"spacing": dp, "lattice": lattice},
                        "time": {"dt": 0.001, "end": 0.1}, "tank": {"length": 2.0, "height": 0.5},
                        "water": {"depth": depth}, "beach": {"start": start, "slope": slope},
                        "gauges": [{"name": "edge", "type": "runup"}]})
    ps = build_particles(scene)
    state = {"kind": ps.kind, "position": ps.position, "pressure": np.zeros(len(ps.kind))}
    assert evaluate_gauges(scene, state)["edge"] == pytest.approx(0.0, abs=1e-12)
    fluid = ps.position[ps.kind == FLUID]
    cell = lattice_geometry(scene)
    half_row = 0.5 * dp * (1.0 if cell is None else cell[1])
    lowered = fluid[fluid[:, 1] < depth - 0.02]
    assert runup_elevation(lowered, dp, start, slope, depth, half_row) == pytest.approx(-0.02, abs=2 * half_row)
    # a tongue of two layers (0.6 and 1.6 dp above the slope) from the still edge 0.06 m up the slope
    shore = start + depth / slope
    normal = np.array([-slope, 1.0]) / math.sqrt(1 + slope**2)
    along = np.array([1.0, slope]) / math.sqrt(1 + slope**2)
    xs = np.arange(shore - 8 * dp, shore + 0.06 / slope, 0.8 * dp)
    bed = np.c_[xs, slope * (xs - start)]
    tongue = np.vstack([bed + 0.6 * dp * normal, bed + 1.6 * dp * normal])
    tip = tongue[-1]
    drop = tip + 5 * dp * along
    film = tongue[len(xs) - 1] + np.arange(1, 30)[:, None] * 0.9 * dp * along     # one layer, further up
    swash = np.vstack([fluid, tongue, drop, film])
    assert runup_elevation(swash, dp, start, slope, depth, half_row) == pytest.approx(tip[1] + half_row - depth,
                                                                                     abs=1e-12)
    assert tip[1] + half_row - depth > 0.05
    assert runup_elevation(swash, dp, start, slope, depth, half_row, thickness=0.0) == pytest.approx(
        film[-1, 1] + half_row - depth, abs=1e-12)
