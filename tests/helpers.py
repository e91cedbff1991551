"""Shared builders for the tests: small scenes and models at coarse spacings."""
import numpy as np

from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.geometry.lattice import FLUID
from taichi_mps.setup.particles import build_particles
from taichi_mps.run.simulation import init_taichi
from taichi_mps.mps.model import MPSModel


def box_scene(spacing, length=0.4, height=0.4, depth=0.4, dt=1e-3, end=1.0, **over):
    data = {"name": "box", "discretisation": {"spacing": spacing}, "time": {"dt": dt, "end": end},
            "tank": {"length": length, "height": height}, "water": {"depth": depth}}
    return load_scene(data, overrides=over or None)


def model_for(scene, jitter=0.0, seed=0):
    init_taichi("cpu")
    particles = build_particles(scene)
    if jitter:
        rng = np.random.default_rng(seed)
        fl = particles.kind == FLUID
        particles.position[fl] += rng.uniform(-jitter, jitter, size=(fl.sum(), 2)) * scene.spacing
    model = MPSModel(scene, particles)
    return model, particles


def interior(particles, scene, margin):
    """Fluid particles at least ``margin`` spacings from every wall and from the top of the water."""
    p = particles.position
    dp = scene.spacing
    m = margin * dp
    return ((particles.kind == FLUID) & (p[:, 0] > m) & (p[:, 0] < scene.tank.length - m)
            & (p[:, 1] > m) & (p[:, 1] < scene.water.depth - m))


def all_unknown(particles):
    return np.zeros(particles.kind.size, dtype=np.int32)


def body_load_rows(scene, t_from=0.3):
    """Run ``scene`` and return, after ``t_from``, one row a step of body 0: ``t, Fx, Fy, M, x, y, theta,
    u, v, omega``, with the simulation."""
    from taichi_mps.run.simulation import Simulation

    sim = Simulation(scene)
    body = sim.model.bodies[0]
    rows = []
    sim.add_callback(lambda s: rows.append((s.time, *body.load, *body.state)))
    assert sim.run() == "completed", sim.diagnosis
    rows = np.array(rows)
    return sim, rows[rows[:, 0] > t_from]
