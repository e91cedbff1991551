"""The particle state every pass shares: one Taichi field per quantity, allocated once per scene.

:class:`ParticleFields` owns them; each component of the step takes the fields it reads or writes from
it in its constructor (``self.position = fields.position``), so a pass's code reads as the equation it
computes. Numpy copies are made only at output times, one launch each (:meth:`ParticleFields.state`).
"""
import numpy as np
import taichi as ti


@ti.data_oriented
class ParticleFields:
    """Positions, velocities, kinds and the scalar fields of the step, for ``n`` particles.

    ``loops``: the model's :class:`~taichi_mps.mps.loops.LoopPolicy`; its ``serial`` (every loop runs
    serially) and ``streaming_serial`` (the loops that only stream memory do) are copied here, as every
    component's loops read them."""

    def __init__(self, particles, loops):
        self.n = n = particles.kind.size
        self.loops = loops
        self.serial = loops.serial
        self.streaming_serial = loops.streaming_serial
        self.position = ti.Vector.field(2, ti.f64, n)
        self.position_n = ti.Vector.field(2, ti.f64, n)
        self.velocity = ti.Vector.field(2, ti.f64, n)
        self.rest_position = ti.Vector.field(2, ti.f64, n)
        self.acceleration = ti.Vector.field(2, ti.f64, n)
        self.kind = ti.field(ti.i32, n)
        self.boundary = ti.field(ti.i32, n)
        self.dummy_wall = ti.field(ti.i32, n)
        self.number_density = ti.field(ti.f64, n)
        self.is_surface = ti.field(ti.i32, n)
        self.is_unknown = ti.field(ti.i32, n)
        self.pressure = ti.field(ti.f64, n)
        #: the pressure of the step before the last (the projected warm start's second vector)
        self.pressure_previous = ti.field(ti.f64, n)
        #: phi(x) of eq. 21 at the particle, 1/s
        self.sponge_rate = ti.field(ti.f64, n)
        #: 0: neighbour-list overflows, 1: particles outside the cell grid (counted by the cell list)
        self.flags = ti.field(ti.i32, 2)

        self.position.from_numpy(particles.position)
        self.rest_position.from_numpy(particles.position)
        self.position_n.from_numpy(particles.position)
        self.velocity.from_numpy(particles.velocity)
        self.kind.from_numpy(particles.kind)
        self.boundary.from_numpy(particles.boundary)
        self.dummy_wall.from_numpy(particles.dummy_wall)
        self.pressure.fill(0.0)
        self.pressure_previous.fill(0.0)

    # ``Field.to_numpy`` is a kernel launch per field (~0.3 ms each, whatever the size of a small model),
    # so the copies an output or a checkpoint takes are made by one launch each.
    @ti.kernel
    def _copy_state_out(self, position: ti.types.ndarray(), velocity: ti.types.ndarray(),
                        pressure: ti.types.ndarray(), number_density: ti.types.ndarray(),
                        surface: ti.types.ndarray()):
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.n):
            for d in ti.static(range(2)):
                position[i, d] = self.position[i][d]
                velocity[i, d] = self.velocity[i][d]
            pressure[i] = self.pressure[i]
            number_density[i] = self.number_density[i]
            surface[i] = self.is_surface[i]

    def state(self) -> dict:
        """Numpy copies of position, velocity, pressure, number density and the surface flags."""
        copies = {"position": np.empty((self.n, 2)), "velocity": np.empty((self.n, 2)),
                  "pressure": np.empty(self.n), "number_density": np.empty(self.n),
                  "surface": np.empty(self.n, dtype=np.int32)}
        self._copy_state_out(copies["position"], copies["velocity"], copies["pressure"], copies["number_density"],
                             copies["surface"])
        return copies
