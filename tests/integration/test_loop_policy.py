"""The GPU loop policy (taichi_mps/mps/loops.py) forced on the CPU: every loop parallel, the CPU path's answers.

Taichi runs a kernel's outermost loops in parallel, except one given ``ti.loop_config(serialize=True)``;
a ``while`` at a kernel's top level and a loop under a run-time ``if`` there run on one thread. The
recorder below watches Taichi's frontend build every kernel of a run and notes each such loop, so the
first test shows that the GPU path compiles none, and (on the CPU path, which has them) that the recorder
sees them. The others run scenes on both paths and compare: the GPU path's multigrid smooths its cell
levels in four colours rather than lexicographically, so its CG takes other iterations to the same
tolerance; positions, pressures, gauges and roll then agree to what the tolerance (1e-8 of ||b||) allows.
"""
import contextlib

import numpy as np
import pytest
from taichi.lang import misc
from taichi.lang.ast.ast_transformer import ASTTransformer

from taichi_mps.run.simulation import Simulation
from taichi_mps.scene_checks.problems import load_scene


@contextlib.contextmanager
def serial_loop_recorder():
    """Yields a list that gathers (function, line, why) for every serialised outermost loop of the kernels
    built inside the block."""
    found, depth = [], {"loops": 0, "ifs": 0}
    where = {}
    originals = {name: ASTTransformer.__dict__[name] for name in ("build_For", "build_While", "build_If")}
    parallelize = misc._parallelize

    def name_of(ctx, node):
        return f"{getattr(ctx.func.func, '__qualname__', '?')}:{ctx.lineno_offset + node.lineno}"

    def build_for(ctx, node):
        static = ASTTransformer.get_decorator(ctx, node.iter) == "static"
        if not static and depth["loops"] == 0:
            if depth["ifs"]:
                found.append((name_of(ctx, node), "a loop under a run-time if"))
            if where.pop("serialize", False):
                found.append((name_of(ctx, node), "loop_config(serialize=True)"))
        depth["loops"] += 0 if static else 1
        try:
            return originals["build_For"].__func__(ctx, node)
        finally:
            depth["loops"] -= 0 if static else 1

    def build_while(ctx, node):
        if depth["loops"] == 0:
            found.append((name_of(ctx, node), "a top-level while"))
        depth["loops"] += 1
        try:
            return originals["build_While"].__func__(ctx, node)
        finally:
            depth["loops"] -= 1

    def build_if(ctx, node):
        static = ASTTransformer.get_decorator(ctx, node.test) == "static"
        depth["ifs"] += 0 if static else 1
        try:
            return originals["build_If"].__func__(ctx, node)
        finally:
            depth["ifs"] -= 0 if static else 1

    def record_parallelize(v):
        if v == 1 and depth["loops"] == 0:
            where["serialize"] = True
        return parallelize(v)

    ASTTransformer.build_For = staticmethod(build_for)
    ASTTransformer.build_While = staticmethod(build_while)
    ASTTransformer.build_If = staticmethod(build_if)
    misc._parallelize = record_parallelize
    try:
        yield found
    finally:
        for name, fn in originals.items():
            setattr(ASTTransformer, name, fn)
        misc._parallelize = parallelize


#: a scene with every kind of pass: piston, sponges, a free body, the multigrid preconditioner
SCENE = "scenes/box_in_waves.yaml"
COARSE = {"discretisation.spacing": 0.02, "time.dt": 0.002, "time.end": 0.02, "output.interval": 0.02,
          "tank.length": 2.6, "beach.start": 1.9, "sponges[0].length": 0.6,
          "wavemaker.period": 1.0, "wavemaker.height": 0.04, "wavemaker.ramp_periods": 1.0}


def run_steps(loops, steps, overrides=None, scene=SCENE):
    sim = Simulation(load_scene(scene, overrides={**COARSE, **(overrides or {})}), loops=loops, frames=False)
    its = []
    for _ in range(steps):
        sim.model.step(sim.scene.time.dt)
        its.append(sim.model.last_cg_iterations)
    return sim, its


def test_the_gpu_path_compiles_no_serialised_loop():
    with serial_loop_recorder() as found:
        sim, _ = run_steps("gpu", 3)
        sim.model.state()
    assert sim.model.loops.name == "gpu" and sim.model.mg is not None and sim.model.has_bodies
    assert found == []
    with serial_loop_recorder() as found_cpu:          # the recorder sees the CPU path's serial passes
        run_steps("cpu", 1)
    reasons = {why for _, why in found_cpu}
    assert {"loop_config(serialize=True)", "a top-level while"} <= reasons


@pytest.mark.parametrize("preconditioner", ["jacobi", "multigrid"])
def test_the_gpu_path_gives_the_cpu_paths_pressures(preconditioner):
    """20 steps of the box in waves at dp = 0.02 on each path: the same neighbour lists (the counting sort
    keeps particle order in a cell on both), pressures to the CG tolerance, the same floating groups."""
    results = {}
    for loops in ("serial", "gpu"):
        sim, its = run_steps(loops, 20, {"solver.preconditioner": preconditioner, "time.end": 0.04})
        state = sim.model.state()
        results[loops] = (state, its, sim.model.cells.state_dict(), sim.model.last_floating_groups)
    (cpu, its_cpu, lists_cpu, groups_cpu), (gpu, its_gpu, lists_gpu, groups_gpu) = results["serial"], results["gpu"]
    assert np.array_equal(lists_cpu["neighbour_count"], lists_gpu["neighbour_count"])
    assert np.array_equal(lists_cpu["neighbour"], lists_gpu["neighbour"])
    assert groups_cpu == groups_gpu
    scale = np.abs(cpu["pressure"]).max()
    assert scale > 50.0                                          # hydrostatic at 0.3 m: ~3 kPa
    assert np.abs(gpu["pressure"] - cpu["pressure"]).max() < 1e-5 * scale
    assert np.abs(gpu["position"] - cpu["position"]).max() < 1e-9
    # the parallel reductions sum in another order, so CG may cross its tolerance an iteration apart; the
    # four-colour sweeps are another (valid) Gauss-Seidel order
    assert max(abs(a - b) for a, b in zip(its_cpu, its_gpu)) <= (1 if preconditioner == "jacobi" else 3)


@pytest.mark.slow
def test_the_gpu_path_gives_the_cpu_paths_roll_and_gauges(tmp_path):
    """0.6 s of the coarse box in waves written out by each path: roll and gauges agree far below the
    regression tests' 0.05 deg."""
    out = {}
    for loops in ("serial", "gpu"):
        scene = load_scene(SCENE, overrides={**COARSE, "time.end": 0.6})
        sim = Simulation(scene, out_dir=tmp_path / loops, loops=loops, frames=False)
        sim.run()
        out[loops] = tmp_path / loops
    for name in ("bodies.csv", "gauges.csv"):
        a = np.genfromtxt(out["serial"] / name, delimiter=",", names=True)
        b = np.genfromtxt(out["gpu"] / name, delimiter=",", names=True)
        assert a.shape == b.shape and len(a) > 10
        for column in a.dtype.names:
            if np.isnan(a[column]).all():                  # a text column (the body's name)
                continue
            scale = max(np.abs(a[column]).max(), 1e-12)
            worst = np.abs(a[column] - b[column]).max() / scale
            assert worst < 1e-6, (name, column, worst)
