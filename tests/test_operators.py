"""Operators of docs/method/mps-step.md on analytic fields: exactness on the lattice, convergence, jitter, PPE MMS."""
import numpy as np
import pytest

from helpers import all_unknown, box_scene, interior, model_for
from taichi_mps.mps.operators import LatticeConstants
from taichi_mps.geometry.lattice import FLUID, WALL

K = 2 * np.pi / 0.2


def _errors(spacing, jitter=0.0):
    scene = box_scene(spacing)
    model, particles = model_for(scene, jitter=jitter)
    model.assemble(all_unknown(particles))
    x, y = model.position.to_numpy().T
    sel = interior(particles, scene, 4)
    smooth = np.sin(K * x) * np.cos(K * y)
    lap_smooth = np.abs(model.laplacian(smooth)[sel] + 2 * K * K * smooth[sel]).max() / (2 * K * K)
    lap_quadratic = np.abs(model.laplacian(x**2 + 3 * y**2 + x * y)[sel] - 8.0).max()
    grad_linear = np.abs(model.pressure_gradient(1000 + 50 * x + 80 * y)[sel] - [50.0, 80.0]).max()
    g = model.pressure_gradient(2.0 + smooth)
    exact = np.column_stack([K * np.cos(K * x) * np.cos(K * y), -K * np.sin(K * x) * np.sin(K * y)])
    grad_smooth = np.abs(g[sel] - exact[sel]).max() / K
    return lap_smooth, lap_quadratic, grad_linear, grad_smooth


def test_lattice_constants_match_the_paper_kernel():
    c = LatticeConstants.compute(0.01, 2.3)
    # 20 neighbours within 2.3 dp: 4 at dp, 4 at sqrt2 dp, 4 at 2 dp, 8 at sqrt5 dp (eq. 4 summed by hand)
    def w(r):
        return 2.3 / (0.85 * r + 0.15 * 2.3) - 1
    assert c.n0 == pytest.approx(4 * w(1) + 4 * w(2**0.5) + 4 * w(2) + 8 * w(5**0.5), rel=1e-12)
    paper = LatticeConstants.compute(0.01, 2.3, "paper")
    assert paper.laplacian_scale == pytest.approx(1 / paper.n0)


def test_exact_on_the_lattice_and_second_order_for_smooth_fields():
    results = [_errors(dp) for dp in (0.02, 0.01, 0.005)]
    for lap_s, lap_q, grad_l, grad_s in results:
        assert lap_q < 1e-8 * 8          # quadratic: round-off only (the normalisation of docs/method/mps-step.md)
        assert grad_l < 1e-9 * 94        # linear gradient: round-off only
    lap = [r[0] for r in results]
    grad = [r[3] for r in results]
    # second order: each halving of dp divides the error by about 4 (measured 3.65 and 3.86)
    for a, b in zip(lap[:-1], lap[1:]):
        assert a / b > 3.3
    for a, b in zip(grad[:-1], grad[1:]):
        assert a / b > 3.3


def test_jittered_lattice_errors_stay_bounded():
    """MPS operators lose consistency on disordered particles; the errors must not grow faster than
    1/dp (Laplacian) or at all (gradient).  Jitter 0.15 dp."""
    results = [(dp, _errors(dp, jitter=0.15)) for dp in (0.02, 0.01, 0.005)]
    lap_scaled = [e[0] * dp for dp, e in results]
    assert max(lap_scaled) < 1.5 * min(lap_scaled)
    grad = [e[3] for _, e in results]
    assert max(grad) < 1.5
    assert max(grad) < 2.0 * min(grad)


@pytest.mark.parametrize("laplacian", ["normalised", "paper"])
def test_paper_laplacian_is_selectable(laplacian):
    scene = box_scene(0.02, **{"discretisation.laplacian": laplacian})
    model, particles = model_for(scene)
    model.assemble(all_unknown(particles))
    x, y = model.position.to_numpy().T
    sel = interior(particles, scene, 4)
    value = model.laplacian(x**2 + y**2)[sel].mean()
    if laplacian == "normalised":
        assert value == pytest.approx(4.0, rel=1e-9)
    else:   # eq. 10 with 1/n0 is inconsistent on the lattice (docs/method/mps-step.md)
        assert abs(value - 4.0) > 0.5


def _manufactured(spacing):
    scene = box_scene(spacing, length=0.4, height=0.45, depth=0.4)
    model, particles = model_for(scene)
    x, y = particles.position.T
    depth = 0.4
    top = (particles.kind == FLUID) & (y > depth - spacing)
    model.assemble(((particles.kind == WALL) | top).astype(np.int32))
    lx = 0.4 + spacing
    exact = np.sin(np.pi * (x + spacing / 2) / lx) * np.sin(np.pi * (y + spacing / 2) / depth)
    lap = -((np.pi / lx) ** 2 + (np.pi / depth) ** 2) * exact
    unknown = model.is_unknown.to_numpy() == 1
    p, its, res = model.solve_with_rhs(np.where(unknown, -lap, 0.0))
    assert res <= scene.solver.tolerance
    return np.linalg.norm(p[unknown] - exact[unknown]) / np.linalg.norm(exact[unknown])


def test_manufactured_pressure_solution_converges():
    """Choose P (zero on the wall layer and the top row), build the right-hand side, solve, compare.
    Measured relative L2 errors 8.0 %, 3.9 %, 1.9 %: first order, from the half stencils at the
    boundaries (dummies are outside the Laplacian)."""
    errors = [_manufactured(dp) for dp in (0.02, 0.01, 0.005)]
    assert errors[-1] < 0.025
    for a, b in zip(errors[:-1], errors[1:]):
        assert a / b > 1.8


def test_dry_boundary_particles_tilt_the_corner_gradient_unless_left_out():
    """``free_surface: particles`` (P = 0 at the top row; ``half_row`` leaves dry neighbours of its surface
    particles out anyway, see the test below).  Hydrostatic pressure (clipped at 0 above the top row) in the still-water tank: with the dry wall
    particles above the surface in the gradient (the default), the top-row particle next to each wall is
    pushed away from it (0.093 g) and held by 85 % of g; with ``gradient_dry_boundary: false`` the
    corrected gradient is exact there (0 and g), and only the 10 particles within reach of a dry wall
    particle change."""
    acc = {}
    for dry in (True, False):
        scene = box_scene(0.02, length=0.8, height=0.6, depth=0.4, **{"discretisation.gradient_dry_boundary": dry,
                                                                     "discretisation.free_surface": "particles"})
        model, particles = model_for(scene)
        y = particles.position[:, 1]
        model.pressure.from_numpy(np.maximum(0.0, 1000.0 * 9.81 * (0.4 - 0.01 - y)))
        model.pressure_acceleration()
        acc[dry] = model.acceleration.to_numpy() / 9.81
    fl = particles.kind == FLUID
    x, y = particles.position[:, 0], particles.position[:, 1]
    corner = fl & (y > 0.385) & ((x < 0.015) | (x > 0.785))
    assert corner.sum() == 2
    assert np.allclose(acc[False][corner], [0.0, 1.0], atol=1e-9)
    away = np.sign(0.4 - x[corner])                         # +x at the left wall, -x at the right one
    assert np.all(acc[True][corner, 0] * away > 0.05)
    assert np.all(acc[True][corner, 1] < 0.9)
    # "changed" beyond round-off: the two variants are different compiled kernels, whose floating-point
    # contractions may differ by CPU (on an AMD EPYC host every particle differed in the last bits)
    changed = fl & np.any(np.abs(acc[True] - acc[False]) > 1e-9, axis=1)
    assert 0 < changed.sum() <= 12 and y[changed].min() > 0.34


def test_half_row_surface_rows_and_gradient_are_exact_for_the_hydrostatic_field():
    """``free_surface: half_row`` on the still-water lattice (dp = 0.02) with P = rho g (depth - y), zero
    half a row above the top particles: the top row solves the PPE (every surface particle is an unknown),
    each top-row row away from the walls is exact (the virtual particles' Dirichlet weight |m| / h
    balances the pairs with the rows below), and the gradient is rho g upward at every surface particle,
    the two beside the walls' dry part included (their dry neighbours count as empty support).  Under
    ``free_surface: particles`` those top-row rows are not in the PPE at all."""
    paper, _ = model_for(box_scene(0.02, length=0.8, height=0.6, depth=0.4,
                                   **{"discretisation.free_surface": "particles"}))
    paper_rows = paper.is_unknown.to_numpy() == 1       # (the next model_for re-initialises Taichi)
    scene = box_scene(0.02, length=0.8, height=0.6, depth=0.4, **{"discretisation.free_surface": "half_row"})
    model, particles = model_for(scene)
    fl = particles.kind == FLUID
    x, y = particles.position.T
    surface = model.is_surface.to_numpy() == 1
    top = fl & (y > 0.385)
    assert top.sum() == 40 and np.all(surface[top])
    assert np.all(model.is_unknown.to_numpy()[fl] == 1) and not np.any(paper_rows[top])

    p = 1000.0 * 9.81 * (0.4 - y)
    model.pressure.from_numpy(np.maximum(p, 0.0))
    model.pressure_acceleration()
    acc = model.acceleration.to_numpy() / 9.81
    assert np.allclose(acc[top], [0.0, 1.0], atol=1e-9)
    corner = top & ((x < 0.015) | (x > 0.785))
    assert corner.sum() == 2
    model.assemble_pressure_equation(1e-3)
    residual = model.laplacian(p)
    scale = np.abs(model.diag.to_numpy() * p).max()
    mid_top = top & (x > 0.1) & (x < 0.7)
    deep = fl & (y < 0.3) & (y > 0.1) & (x > 0.1) & (x < 0.7)
    assert np.abs(residual[mid_top]).max() < 1e-12 * scale
    assert np.abs(residual[deep]).max() < 1e-12 * scale
