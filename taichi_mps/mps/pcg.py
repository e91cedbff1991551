"""Preconditioned conjugate gradients on the pressure equation, ``A P = b``, to ``||r|| <= tolerance ||b||``.

The tolerance is relative to the right-hand side, not to the first residual (which a warm start makes
small). CG starts from the combination ``a P^n + c P^(n-1)`` of the last two pressures that is closest
to the solution in the A-norm (:meth:`PCG.start`). The solver knows an operator (:class:`CsrMatrix`)
and a preconditioner, never the model. A preconditioner is one of two kinds:

* pointwise (:class:`JacobiPreconditioner`): ``apply_row(i, r)`` gives ``z_i``, fused into CG's update
  loop, and CG runs ``CG_BLOCK`` iterations a launch;
* global (:class:`taichi_mps.mps.multigrid.CellMultigrid`): ``apply(r, z)`` returns ``r.z`` and runs between
  CG's two halves; ``prepare()`` builds it from this step's matrix.
"""
import math
from typing import Optional

import taichi as ti

#: CG iterations per kernel launch with a pointwise preconditioner (a launch costs ~0.1 ms on a CPU)
CG_BLOCK = 8

#: (r.r, state, iterations) of the CG, returned as a tuple of scalars (see :meth:`PCG.status`)
CG_STATUS = (ti.f64, ti.f64, ti.f64)


@ti.data_oriented
class JacobiPreconditioner:
    """``z = r / diag``: the reference preconditioner (about 1.5 sqrt(N) iterations a step)."""

    pointwise = True

    def __init__(self, matrix):
        self.diag = matrix.diag

    def prepare(self):
        pass

    @ti.func
    def apply_row(self, i, r):
        return r / self.diag[i]


@ti.data_oriented
class PCG:
    """CG vectors ``r, z, p, Ap`` and the scalars of one solve; ``pressure`` is the unknown, updated in place.

    ``scalar``: 0 r.z, 1 r.r, 2 target r.r, 3 beta, 4 state (0 running, 1 converged, 2 breakdown),
    5 iterations."""

    def __init__(self, fields, matrix, max_iterations: int):
        self.n = n = fields.n
        self.serial = fields.serial
        self.streaming_serial = fields.streaming_serial
        #: with a global preconditioner, the first residual read one iteration before the last solve's count
        self.predicted_checks = fields.loops.cg_predicted_checks
        #: the iterations of the last such solve
        self.last_iterations = 0
        self.is_unknown = fields.is_unknown
        self.pressure = fields.pressure
        self.pressure_previous = fields.pressure_previous
        self.A = matrix
        self.max_iterations = max_iterations
        self.r = ti.field(ti.f64, n)
        self.z = ti.field(ti.f64, n)
        self.p = ti.field(ti.f64, n)
        self.Ap = ti.field(ti.f64, n)
        self.scalar = ti.field(ti.f64, 8)
        self.preconditioner = JacobiPreconditioner(matrix)

    # ------------------------------------------------------------------ the start
    @ti.func
    def start(self, tolerance):
        """x0 = a P^n + c P^(n-1), with (a, c) minimising ||x0 - x||_A over the two pressures' span
        (the Galerkin condition ``[p.Ap, p.Aq; q.Ap, q.Aq] (a, c) = (p.b, q.b)`` on this step's matrix);
        then r = b - A x0, z = r / diag, p = 0.  Returns ||b||.

        The span holds the previous pressure (the plain warm start), its linear extrapolation
        ``2 P^n - P^(n-1)`` and a pressure that alternates from step to step, so the start is never
        further from the solution in the A-norm than the plain one.  It costs one more matrix-vector
        product: the residual ``b - a Ap - c Aq`` needs no other.  Where the two are nearly parallel (a
        steady pressure) or the older is zero (the first step), x0 is the best multiple of P^n."""
        pu = 0.0
        pv = 0.0
        qv = 0.0
        pb = 0.0
        qb = 0.0
        bb = 0.0
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.is_unknown[i] == 1:
                u = self.A.row_times(self.pressure, i)
                v = self.A.row_times(self.pressure_previous, i)
                self.Ap[i] = u
                self.z[i] = v
                p = self.pressure[i]
                q = self.pressure_previous[i]
                b = self.A.rhs[i]
                pu += p * u
                pv += p * v
                qv += q * v
                pb += p * b
                qb += q * b
                bb += b * b
        a = 1.0
        c = 0.0
        det = pu * qv - pv * pv
        if pu > 0.0 and qv > 0.0 and det > 1e-8 * pu * qv:
            a = (pb * qv - qb * pv) / det
            c = (pu * qb - pv * pb) / det
        elif pu > 0.0:
            a = pb / pu
        rz = 0.0
        rr = 0.0
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.n):
            self.p[i] = 0.0
            p = self.pressure[i]
            if self.is_unknown[i] == 1:
                r = self.A.rhs[i] - a * self.Ap[i] - c * self.z[i]
                self.pressure[i] = a * p + c * self.pressure_previous[i]
                z = r / self.A.diag[i]
                self.r[i] = r
                self.z[i] = z
                rz += r * z
                rr += r * r
            self.pressure_previous[i] = p
        target = tolerance * tolerance * bb
        self.scalar[0] = rz
        self.scalar[1] = rr
        self.scalar[2] = target
        self.scalar[3] = 0.0
        self.scalar[4] = 1.0 if rr <= target else 0.0
        self.scalar[5] = 0.0
        return ti.sqrt(bb)

    # ------------------------------------------------------------------ pointwise: one fused iteration
    @ti.func
    def pointwise_iteration(self):
        """One PCG iteration with a pointwise preconditioner (nothing after convergence or breakdown)."""
        active = self.scalar[4] == 0.0
        beta = self.scalar[3]
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.n):
            if active and self.is_unknown[i] == 1:
                self.p[i] = self.z[i] + beta * self.p[i]
        pAp = 0.0
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if active and self.is_unknown[i] == 1:
                ap = self.A.row_times(self.p, i)
                self.Ap[i] = ap
                pAp += self.p[i] * ap
        if active and pAp <= 0.0:
            self.scalar[4] = 2.0     # breakdown: the matrix is not definite
        update = self.scalar[4] == 0.0
        alpha = 0.0
        if update:
            alpha = self.scalar[0] / pAp
        rz = 0.0
        rr = 0.0
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.n):
            if update and self.is_unknown[i] == 1:
                self.pressure[i] += alpha * self.p[i]
                r = self.r[i] - alpha * self.Ap[i]
                self.r[i] = r
                z = self.preconditioner.apply_row(i, r)
                self.z[i] = z
                rz += r * z
                rr += r * r
        if update:
            self.scalar[3] = rz / self.scalar[0]
            self.scalar[0] = rz
            self.scalar[1] = rr
            self.scalar[5] += 1.0
            if rr <= self.scalar[2]:
                self.scalar[4] = 1.0

    @ti.kernel
    def pointwise_iterations(self, count: ti.template()):
        """``count`` iterations in one launch (statically unrolled; each pass is a parallel loop)."""
        for _ in ti.static(range(count)):
            self.pointwise_iteration()

    @ti.kernel
    def pointwise_solve_serial(self, max_iterations: ti.i32) -> CG_STATUS:
        """The whole loop in one launch, for serial models: loops nested in a ``while`` run serially, and
        a launch from Python costs more than a small model's iteration (~0.2 ms)."""
        while self.scalar[4] == 0.0 and self.scalar[5] < max_iterations:
            self.pointwise_iteration()
        return self.scalar[1], self.scalar[4], self.scalar[5]

    # ------------------------------------------------------------------ global: two halves an iteration
    @ti.func
    def matrix_half(self, max_iterations):
        """First half of an iteration: Ap, alpha, x += alpha p, r -= alpha Ap; nothing changes once CG has
        converged, broken down or run ``max_iterations`` (so a launch may hold more iterations than run)."""
        active = self.scalar[4] == 0.0 and self.scalar[5] < max_iterations
        pAp = 0.0
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.is_unknown[i] == 1:
                ap = self.A.row_times(self.p, i)
                self.Ap[i] = ap
                pAp += self.p[i] * ap
        if active and pAp <= 0.0:
            self.scalar[4] = 2.0
        alpha = 0.0
        if active and self.scalar[4] == 0.0:
            alpha = self.scalar[0] / pAp
        rr = 0.0
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.n):
            if self.is_unknown[i] == 1:
                self.pressure[i] += alpha * self.p[i]
                r = self.r[i] - alpha * self.Ap[i]
                self.r[i] = r
                rr += r * r
        if active and self.scalar[4] == 0.0:
            self.scalar[1] = rr
            self.scalar[5] += 1.0
            if rr <= self.scalar[2]:
                self.scalar[4] = 1.0

    @ti.func
    def precondition_half(self):
        """Second half: z = M^-1 r, beta = r.z / r.z_old, p = z + beta p."""
        rz = self.preconditioner.apply(self.r, self.z)
        beta = rz / self.scalar[0]
        self.scalar[0] = rz
        ti.loop_config(serialize=self.streaming_serial)
        for i in range(self.n):
            if self.is_unknown[i] == 1:
                self.p[i] = self.z[i] + beta * self.p[i]

    @ti.kernel
    def matrix_step(self, max_iterations: ti.i32):
        self.matrix_half(max_iterations)

    @ti.kernel
    def precondition_step(self):
        self.precondition_half()

    @ti.kernel
    def global_solve_serial(self, max_iterations: ti.i32) -> CG_STATUS:
        """The whole loop in one launch, for serial models; the same iterations as :meth:`solve`'s."""
        go = 1
        while go == 1:
            self.precondition_half()       # the first: p = z = M^-1 r0 (start left p = 0)
            self.matrix_half(max_iterations)
            go = 1 if self.scalar[4] == 0.0 and self.scalar[5] < max_iterations else 0
        return self.scalar[1], self.scalar[4], self.scalar[5]

    # ------------------------------------------------------------------ host side
    @ti.kernel
    def start_alone(self, tolerance: ti.f64) -> ti.f64:
        """:meth:`start` in a launch of its own; returns ||b||."""
        return self.start(tolerance)

    @ti.kernel
    def status(self) -> CG_STATUS:
        """(r.r, state: 0 running / 1 converged / 2 breakdown, iterations), as a tuple of scalars: a
        Taichi vector return costs ~0.1 ms more a launch from Python."""
        return self.scalar[1], self.scalar[4], self.scalar[5]

    @staticmethod
    def _result(status, bnorm: float) -> tuple[int, float]:
        """(iterations, ||r|| / ||b||) from a (r.r, state, iterations) status."""
        rr, _, its = status
        return int(its), math.sqrt(max(rr, 0.0)) / bnorm

    def solve(self, bnorm: float, tolerance: float, started: Optional[tuple] = None) -> tuple[int, float]:
        """Iterate from a start already made (``bnorm`` its ||b||; ``started`` its status where the launch
        that made it returned it). Returns (iterations, relative residual)."""
        if bnorm == 0.0:
            return 0, 0.0
        max_it = self.max_iterations
        if not self.preconditioner.pointwise:
            rr0, state0, _ = self.status() if started is None else started
            if state0 != 0.0:
                return 0, math.sqrt(max(rr0, 0.0)) / bnorm
            self.preconditioner.prepare()
            if self.serial:
                return self._result(self.global_solve_serial(max_it), bnorm)
            self.precondition_step()       # p = z = M^-1 r0 (start left p = 0)
            # launches queue on a GPU without waiting; only reading the status waits for the device. With
            # predicted checks the first read comes one iteration before the last solve's count (the warm
            # start keeps the counts close); the iterations past convergence change nothing (matrix_half),
            # so the pressures and the count are those of reading after each
            for _ in range(max(0, self.last_iterations - 2) if self.predicted_checks else 0):
                self.matrix_step(max_it)
                self.precondition_step()
            while True:
                self.matrix_step(max_it)
                status = self.status()
                if status[1] != 0.0 or status[2] >= max_it:
                    self.last_iterations = int(status[2])
                    return self._result(status, bnorm)
                self.precondition_step()
        if self.serial:
            return self._result(self.pointwise_solve_serial(max_it), bnorm)
        done = 0
        while True:
            self.pointwise_iterations(CG_BLOCK)
            done += CG_BLOCK
            status = self.status()
            if status[1] != 0.0 or done >= max_it:
                return self._result(status, bnorm)
