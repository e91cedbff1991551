"""The model's assembled operators as numpy functions, for tests and tools: the PPE Laplacian, the pressure
gradient, the matrix as scipy's, and a solve with a given right-hand side.

Nothing in a run calls these; they let a test compare the solver's own operators with analytic fields,
manufactured solutions and scipy (``model.operators``).
"""
from typing import Optional

import numpy as np
import taichi as ti

from taichi_mps.geometry.lattice import DUMMY


@ti.data_oriented
class ModelOperators:
    def __init__(self, model):
        self.model = model
        self.n = model.n
        self.serial = model.serial
        self.kind = model.fields.kind
        self.is_surface = model.fields.is_surface
        self.is_unknown = model.fields.is_unknown
        self.x = model.pcg.p
        self.A = model.matrix

    @ti.kernel
    def _set_unknowns(self, dirichlet: ti.types.ndarray()):
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            self.is_surface[i] = dirichlet[i]
            self.is_unknown[i] = 1 if (self.kind[i] != DUMMY and dirichlet[i] == 0) else 0

    @ti.kernel
    def _apply_matrix(self, x: ti.types.ndarray(), y: ti.types.ndarray()):
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            self.x[i] = x[i]
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            y[i] = self.A.row_times(self.x, i) if self.is_unknown[i] == 1 else 0.0

    def assemble(self, dirichlet: Optional[np.ndarray] = None, dt: float = 1.0):
        """Assemble the PPE at the current positions, with the given Dirichlet mask (1 = P fixed at 0)
        or, without one, with the unknowns surface detection chose."""
        m = self.model
        if dirichlet is not None:
            self._set_unknowns(np.ascontiguousarray(dirichlet, dtype=np.int32))
        m.matrix.check_capacity(m.equation.count(), "assembly")
        m.equation.fill_rows(dt)

    def laplacian(self, phi: np.ndarray) -> np.ndarray:
        """The assembled PPE Laplacian applied to ``phi`` (``-A phi``; zero on non-unknowns).  With every
        non-dummy particle an unknown this is ``L0 sum_j c(r_ij) (phi_j - phi_i)`` over non-dummy ``j``."""
        y = np.zeros(self.n)
        self._apply_matrix(np.ascontiguousarray(phi, dtype=np.float64), y)
        return -y

    def pressure_gradient(self, p: np.ndarray) -> np.ndarray:
        """grad(P) at fluid particles from the solver's own gradient (eq. 15)."""
        m = self.model
        m.fields.pressure.from_numpy(np.ascontiguousarray(p, dtype=np.float64))
        m.correction.gradient()
        return -m.correction.rho * m.fields.acceleration.to_numpy()

    def export_matrix(self):
        """(scipy.sparse.csr_matrix A over the unknowns, b, index of each unknown) of the assembled PPE."""
        return self.model.matrix.to_scipy()

    def solve(self) -> tuple[int, float]:
        """CG on the assembled system from the warm start, as a step runs it; (iterations, residual)."""
        m = self.model
        tolerance = m.scene.solver.tolerance
        return m.pcg.solve(m.pcg.start_alone(tolerance), tolerance)

    def solve_with_rhs(self, rhs: np.ndarray, initial: Optional[np.ndarray] = None) -> tuple[np.ndarray, int, float]:
        """Solve the assembled matrix with a given right-hand side (``A P = rhs``) by the solver's CG, from
        ``initial`` (zero by default; the projected start takes its best multiple)."""
        m = self.model
        m.matrix.rhs.from_numpy(np.ascontiguousarray(rhs, dtype=np.float64))
        start = np.zeros(self.n) if initial is None else np.ascontiguousarray(initial, dtype=np.float64)
        m.fields.pressure.from_numpy(start)
        m.fields.pressure_previous.from_numpy(start)
        tolerance = m.scene.solver.tolerance
        its, res = m.pcg.solve(m.pcg.start_alone(tolerance), tolerance)
        return m.fields.pressure.to_numpy(), its, res
