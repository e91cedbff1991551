"""The multigrid preconditioner (solver.preconditioner: multigrid) against Jacobi and scipy."""
import numpy as np
import pytest
import scipy.sparse.linalg as spla

from helpers import box_scene, model_for
from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.run.simulation import Simulation


def _assembled(scene, steps=3):
    model, _ = model_for(scene)
    dt = scene.time.dt
    for _ in range(steps):
        model.step(dt)
    model.explicit.forces()
    model.explicit.advance_by(dt)
    model.cells.update()
    model.surface.update()
    model.operators.assemble(None, dt)
    return model


@pytest.mark.parametrize("spacing", [0.02, pytest.param(0.01, marks=pytest.mark.slow)])   # 0.01: make test only
def test_multigrid_pcg_solves_the_same_system_in_far_fewer_iterations(spacing):
    results = {}
    for pre in ("jacobi", "multigrid"):
        model = _assembled(box_scene(spacing, length=0.8, height=0.6, depth=0.4, **{"solver.preconditioner": pre}))
        A, b, unknown = model.operators.export_matrix()
        p, its, res = model.operators.solve_with_rhs(model.matrix.rhs.to_numpy())
        results[pre] = (p[unknown], its, res)
    x = spla.spsolve(A.tocsc(), b)
    for pre, (p, its, res) in results.items():
        assert res <= 1e-8
        assert np.linalg.norm(p - x) / np.linalg.norm(x) < 1e-6, pre
    assert results["multigrid"][1] * 4 < results["jacobi"][1]


@pytest.mark.parametrize("variant", ["gauss-seidel", "gauss-seidel, finest level in colours"])
def test_the_v_cycle_is_a_symmetric_positive_definite_preconditioner(variant):
    """CG needs ``M`` symmetric and positive definite: ``x.(M y) = y.(M x)`` and ``x.(M x) > 0`` for random
    vectors on the unknowns of a dam break (water on part of the floor, so the occupied box is not the
    grid).  Fails if a backward sweep stops being the adjoint of its forward one (the way up made forward
    too: 3e-4 of the product of the norms, against the 1e-12 allowed) or the stencil reads a wrong
    neighbour."""
    import taichi as ti

    from taichi_mps.mps.multigrid import CellMultigrid

    scene = load_scene("scenes/dam_break.yaml", overrides={"solver.preconditioner": "multigrid"})
    model = _assembled(scene, steps=2)
    model.mg = mg = CellMultigrid(model.fields, model.cells, model.matrix, model.pcg.Ap, scene.spacing)
    if variant.endswith("colours"):
        mg.first_serial_level, mg.level_serial[0] = 1, False
    mg.build()
    box = mg.box.to_numpy()
    assert 0 < box[1] - box[0] + 1 < mg.shape[0][0] and 0 < box[3] - box[2] + 1 < mg.shape[0][1]
    r, z = ti.field(ti.f64, model.n), ti.field(ti.f64, model.n)

    @ti.kernel
    def apply():
        mg.vcycle(r, z)

    unknown = model.fields.is_unknown.to_numpy() == 1
    rng = np.random.default_rng(3)
    x, y = (np.where(unknown, rng.standard_normal(model.n), 0.0) for _ in range(2))

    def precondition(v):
        r.from_numpy(v)
        z.fill(0.0)
        apply()
        return np.where(unknown, z.to_numpy(), 0.0)

    mx, my = precondition(x), precondition(y)
    assert abs(x @ my - y @ mx) < 1e-12 * np.linalg.norm(x) * np.linalg.norm(my)
    assert x @ mx > 0 and y @ my > 0


def test_the_second_sweeps_coarse_term_is_the_prolonged_correction_times_a():
    """The V-cycle's second sweep takes ``A P e`` from each row's nine cell sums (``coupling``), or from
    the row itself where a pair lies more than a cell apart (which the nine sums lump): checked against
    the exported matrix times the prolonged ``e`` on particles moved off the lattice by up to 0.4 dp,
    so that both kinds of row occur.  Fails if such a row took the lumped sums (the far pair's term
    moved to the own cell) or a cell offset were wrong."""
    import taichi as ti

    scene = box_scene(0.02, length=0.6, height=0.4, depth=0.3, **{"solver.preconditioner": "multigrid"})
    model, _ = model_for(scene)
    fluid = model.fields.kind.to_numpy() == 0
    x = model.fields.position.to_numpy()
    rng = np.random.default_rng(5)
    x[fluid] += rng.uniform(-0.4, 0.4, (fluid.sum(), 2)) * scene.spacing
    model.fields.position.from_numpy(x)
    model.cells.update()
    model.surface.update()
    model.operators.assemble(None, scene.time.dt)
    mg = model.mg
    mg.build()
    A, _, unknown = model.operators.export_matrix()
    far = mg.has_far_pair.to_numpy()[unknown] == 1
    assert 0 < far.sum() < far.size
    cell = mg.fine_cell.to_numpy()
    e = np.zeros(mg.total)
    e[mg.offsets[0]:mg.offsets[1]] = rng.standard_normal(mg.offsets[1] - mg.offsets[0])
    mg.e.from_numpy(e)
    out = ti.field(ti.f64, model.n)

    @ti.kernel
    def apply():
        for i in range(model.n):
            c = mg.fine_cell[i]
            if c >= 0:
                out[i] = mg.prolonged_product(i, c)

    apply()
    reference = A @ e[cell[unknown]]
    got = out.to_numpy()[unknown]
    scale = np.abs(reference).max()
    assert np.abs(got - reference)[~far].max() < 1e-12 * scale
    assert np.abs(got - reference)[far].max() < 1e-12 * scale


def test_the_serial_hierarchy_visits_every_occupied_cell_and_few_empty_ones():
    """The serial V-cycle visits, per column of every level, only the rows ``column_first .. column_last``
    (an unvisited cell keeps a stale correction, which is harmless only where its row and couplings are
    zero).  On a collapsing dam break's matrix every cell holding unknowns must lie in its column's range
    on every level, and the ranges must hold fewer cells than the occupied box (the floor's wall layer
    spans the tank, the water only part of it).  Fails if a coarse column took its rows from one child
    column only (both ends of a 2-column pair must count) or the rows were not halved per level."""
    scene = load_scene("scenes/dam_break.yaml", overrides={"solver.preconditioner": "multigrid"})
    model = _assembled(scene, steps=2)
    mg = model.mg
    mg.build()
    inverse_diagonal = mg.inverse_diagonal.to_numpy()
    first, last = mg.column_first.to_numpy(), mg.column_last.to_numpy()
    box = mg.box.to_numpy()
    for level, (nx, ny) in enumerate(mg.shape):
        occupied = inverse_diagonal[mg.offsets[level]:mg.offsets[level] + nx * ny].reshape(nx, ny) != 0.0
        rows = np.arange(ny)
        lo = first[mg.column_offsets[level]:mg.column_offsets[level] + nx]
        hi = last[mg.column_offsets[level]:mg.column_offsets[level] + nx]
        inside = (rows[None, :] >= lo[:, None]) & (rows[None, :] <= hi[:, None])
        assert not (occupied & ~inside).any(), f"level {level}: occupied cells outside their column's rows"
        if level == 0:
            boxed = (box[1] - box[0] + 1) * (box[3] - box[2] + 1)
            assert inside.sum() < 0.8 * boxed, (inside.sum(), boxed)


def test_multigrid_still_water_is_hydrostatic():
    scene = box_scene(0.01, length=0.8, height=0.6, depth=0.4, end=0.2, **{"solver.preconditioner": "multigrid"})
    sim = Simulation(scene)
    assert sim.run() == "completed"
    st = sim.state()
    dp = scene.spacing
    fl = (st["kind"] == 0) & (st["position"][:, 1] < 1.5 * dp) & (np.abs(st["position"][:, 0] - 0.4) < 0.2)
    ref = 1000 * 9.81 * (0.4 - dp / 2 - st["position"][fl, 1])
    assert abs(st["pressure"][fl].mean() / ref.mean() - 1) < 0.02
    assert max(sim._cg_iterations) < 40


def test_multigrid_dam_break_with_a_floating_box_runs():
    """Splashes, a dry bottom, pockets and a body: the V-cycle stays a valid preconditioner."""
    scene = load_scene({"name": "mg", "discretisation": {"spacing": 0.01}, "time": {"dt": 0.001, "end": 0.25},
                        "tank": {"length": 0.8, "height": 0.5}, "water": {"blocks": [{"x": [0.0, 0.2], "y": [0.0, 0.3]},
                                                                                   {"x": [0.2, 0.8], "y": [0.0, 0.1]}]},
                        "bodies": [{"name": "b", "size": [0.1, 0.05], "center": [0.5, 0.1], "density": 500,
                                    "free": ["surge", "heave", "roll"]}],
                        "solver": {"preconditioner": "multigrid"}})
    sim = Simulation(scene)
    assert sim.run() == "completed", sim.diagnosis
    assert sim._cg_residual_max <= 1e-8 * 1.0001


@pytest.mark.parametrize("preconditioner", ["jacobi", "multigrid"])
def test_parallel_loops_give_the_serial_step(preconditioner):
    """Models above PARALLEL_THRESHOLD (and every model on a GPU) run parallel loops and drive the CG from
    Python; small ones run the fused serial kernels.  The same 40 dam-break steps both ways: the same CG
    iterations and positions to round-off (parallel reductions may add in another order).  With
    multigrid also the GPU form of the cell hierarchy: the large levels unrolled into parallel loops (here
    the finest, forced), the rest one serial task (each unrolled level adds ~3 s of compile on a CPU: all
    six took 27 s, so one is tested).  An unrolled level's Gauss-Seidel sweeps go colour by colour, not
    in the serial hierarchy's order, so that preconditioner is another one: the CG still stops at the
    same tolerance, within an iteration of the serial one each step, and the positions agree to far below
    what the tolerance allows (1e-8 of the pressure equation's right-hand side)."""
    from taichi_mps.setup.particles import build_particles
    from taichi_mps.run.simulation import init_taichi
    from taichi_mps.mps.loops import LoopPolicy
    from taichi_mps.mps.model import MPSModel

    scene = load_scene("scenes/dam_break.yaml", overrides={"solver.preconditioner": preconditioner})
    init_taichi("cpu")
    runs = []
    for variant in ("serial", "parallel") + (("parallel, finest cell level unrolled",) if preconditioner == "multigrid" else ()):
        model = MPSModel(scene, build_particles(scene),
                         loops=LoopPolicy.serial_cpu() if variant == "serial" else LoopPolicy.parallel_cpu())
        if variant.endswith("unrolled"):
            mg = model.mg
            assert mg.hierarchy_serial and mg.levels > 2
            mg.first_serial_level, mg.level_serial[0] = 1, False
        its = []
        for _ in range(40):
            model.step(scene.time.dt)
            its.append(model.last_cg_iterations)
        runs.append((variant, model.fields.position.to_numpy(), its, model.max_speed))
    _, x_serial, its_serial, v_serial = runs[0]
    assert min(its_serial) > 0 and v_serial > 0.1
    for variant, x_parallel, its_parallel, v_parallel in runs[1:]:
        if variant.endswith("unrolled"):
            assert max(abs(a - b) for a, b in zip(its_serial, its_parallel)) <= 1
            assert np.abs(x_serial - x_parallel).max() < 1e-10
            assert v_parallel == pytest.approx(v_serial, rel=1e-8)
            continue
        assert its_serial == its_parallel
        assert np.abs(x_serial - x_parallel).max() < 1e-12
        assert v_parallel == pytest.approx(v_serial, rel=1e-9)

