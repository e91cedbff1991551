"""Operators of docs/method/mps-step.md on analytic fields: exactness on the lattice, convergence, jitter, PPE MMS."""
import numpy as np
import pytest

from helpers import all_unknown, box_scene, interior, model_for
from taichi_mps.mps.operators import LatticeConstants, laplacian_weight_np, lattice_offsets
from taichi_mps.geometry.lattice import FLUID, WALL

K = 2 * np.pi / 0.2


def _errors(spacing, jitter=0.0):
    scene = box_scene(spacing)
    model, particles = model_for(scene, jitter=jitter)
    model.operators.assemble(all_unknown(particles))
    x, y = model.fields.position.to_numpy().T
    sel = interior(particles, scene, 4)
    smooth = np.sin(K * x) * np.cos(K * y)
    lap_smooth = np.abs(model.operators.laplacian(smooth)[sel] + 2 * K * K * smooth[sel]).max() / (2 * K * K)
    lap_quadratic = np.abs(model.operators.laplacian(x**2 + 3 * y**2 + x * y)[sel] - 8.0).max()
    grad_linear = np.abs(model.operators.pressure_gradient(1000 + 50 * x + 80 * y)[sel] - [50.0, 80.0]).max()
    g = model.operators.pressure_gradient(2.0 + smooth)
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


def test_the_normalised_laplacian_is_exact_for_r_squared_and_eq_10_is_not():
    """The solver's Laplacian gives lap(x^2 + y^2) = 4 on the lattice; eq. 10 as printed (its ``re`` factor
    restored), with eq. 9's 1/n0 (kept only as numpy functions for this comparison,
    docs/method/mps-step.md), gives 8.25 on the re = 2.3 dp lattice at any spacing."""
    scene = box_scene(0.02)
    model, particles = model_for(scene)
    model.operators.assemble(all_unknown(particles))
    x, y = model.fields.position.to_numpy().T
    sel = interior(particles, scene, 4)
    assert model.operators.laplacian(x**2 + y**2)[sel].mean() == pytest.approx(4.0, rel=1e-9)
    dp, re_ratio = 0.02, 2.3
    paper = LatticeConstants.compute(dp, re_ratio, "paper")
    off = lattice_offsets(re_ratio) * dp
    r = np.hypot(off[:, 0], off[:, 1])
    value = paper.laplacian_scale * float((laplacian_weight_np(r, re_ratio * dp, True) * r**2).sum())
    assert value == pytest.approx(8.25, abs=0.01)


def _manufactured(spacing):
    scene = box_scene(spacing, length=0.4, height=0.45, depth=0.4)
    model, particles = model_for(scene)
    x, y = particles.position.T
    depth = 0.4
    top = (particles.kind == FLUID) & (y > depth - spacing)
    model.operators.assemble(((particles.kind == WALL) | top).astype(np.int32))
    lx = 0.4 + spacing
    exact = np.sin(np.pi * (x + spacing / 2) / lx) * np.sin(np.pi * (y + spacing / 2) / depth)
    lap = -((np.pi / lx) ** 2 + (np.pi / depth) ** 2) * exact
    unknown = model.fields.is_unknown.to_numpy() == 1
    p, its, res = model.operators.solve_with_rhs(np.where(unknown, -lap, 0.0))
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


def test_half_row_surface_rows_and_gradient_are_exact_for_the_hydrostatic_field():
    """The half-row rule on the still-water lattice (dp = 0.02) with P = rho g (depth - y), zero half a row
    above the top particles: the top row solves the PPE (every surface particle is an unknown), each
    top-row row away from the walls is exact (the virtual particles' Dirichlet weight |m| / h balances the
    pairs with the rows below), and the gradient is rho g upward at every surface particle, the two beside
    the walls' dry part included (their dry neighbours count as empty support)."""
    scene = box_scene(0.02, length=0.8, height=0.6, depth=0.4)
    model, particles = model_for(scene)
    fl = particles.kind == FLUID
    x, y = particles.position.T
    surface = model.fields.is_surface.to_numpy() == 1
    top = fl & (y > 0.385)
    assert top.sum() == 40 and np.all(surface[top])
    assert np.all(model.fields.is_unknown.to_numpy()[fl] == 1)

    p = 1000.0 * 9.81 * (0.4 - y)
    model.fields.pressure.from_numpy(np.maximum(p, 0.0))
    model.correction.gradient()
    acc = model.fields.acceleration.to_numpy() / 9.81
    assert np.allclose(acc[top], [0.0, 1.0], atol=1e-9)
    corner = top & ((x < 0.015) | (x > 0.785))
    assert corner.sum() == 2
    model.operators.assemble(None, 1e-3)
    residual = model.operators.laplacian(p)
    scale = np.abs(model.matrix.diag.to_numpy() * p).max()
    mid_top = top & (x > 0.1) & (x < 0.7)
    deep = fl & (y < 0.3) & (y > 0.1) & (x > 0.1) & (x < 0.7)
    assert np.abs(residual[mid_top]).max() < 1e-12 * scale
    assert np.abs(residual[deep]).max() < 1e-12 * scale
