"""How the step's loops run on a backend: the loop policy, chosen once per model from the architecture.

A CPU with a few threads and a GPU with thousands want different loops for the same equations. On a CPU a
parallel dispatch costs ~0.1-0.2 ms, more than a small model's whole loop, so small models run every loop
serially, streaming loops (axpy, dot products) run serially at any size, and the short serial passes (the
counting sort's prefix sums, the sweeps that find ungrounded unknowns, the multigrid's cell levels) stay
serial because they are cheap there. On a GPU one thread is ~100 times slower than a CPU core, so every
loop must be parallel: the prefix sums become a parallel scan, the grounding search a min-label
propagation, every multigrid level a four-colour Gauss-Seidel, and CG reads its residual first where the
last step's count says it will nearly have converged, instead of after each iteration (each read waits
for the device).

:class:`LoopPolicy` holds those choices; :meth:`LoopPolicy.for_backend` picks one, and each component
takes the variant its policy names when it is built (:mod:`taichi_mps.mps.counting_sort`,
:mod:`taichi_mps.mps.grounding`), so no kernel tests a flag at run time. ``gpu`` can be forced on a CPU,
which is how the tests check that it gives the CPU path's answers (tests/integration/test_loop_policy.py).
"""
from dataclasses import dataclass

#: particle count from which kernels run their loops in parallel on a CPU (on a GPU they always do)
PARALLEL_THRESHOLD = 30000
#: a multigrid cell level with fewer cells runs serially on a CPU (a parallel dispatch costs more)
SERIAL_CELLS_ON_CPU = 8192


@dataclass(frozen=True)
class LoopPolicy:
    """The loop choices of one model.

    ``serial``: every loop runs serially, in particle order (small CPU models, ``--deterministic``: the sums
    of a step then come out the same to the bit from run to run); ``streaming_serial``: the loops that only
    stream memory do; ``parallel_scans``: the prefix sums and the counting sort's scatter run in parallel
    (else serially); ``parallel_grounding``: the ungrounded unknowns are found by parallel min-label
    propagation (else by serial sweeps); ``serial_cells``: a multigrid level with fewer cells runs
    serially (0: every level runs in parallel colours); ``cg_predicted_checks``: with a global
    preconditioner, CG reads its residual first one iteration before the last solve's count, then after
    each iteration (else after each from the first, the CPU's way)."""

    name: str
    serial: bool
    streaming_serial: bool
    parallel_scans: bool
    parallel_grounding: bool
    serial_cells: int
    cg_predicted_checks: bool

    @classmethod
    def serial_cpu(cls) -> "LoopPolicy":
        return cls("serial", True, True, False, False, SERIAL_CELLS_ON_CPU, False)

    @classmethod
    def parallel_cpu(cls) -> "LoopPolicy":
        return cls("cpu", False, True, False, False, SERIAL_CELLS_ON_CPU, False)

    @classmethod
    def gpu(cls) -> "LoopPolicy":
        return cls("gpu", False, False, True, True, 0, True)

    @classmethod
    def named(cls, name: str) -> "LoopPolicy":
        """``serial``, ``cpu`` or ``gpu``."""
        makers = {"serial": cls.serial_cpu, "cpu": cls.parallel_cpu, "gpu": cls.gpu}
        if name not in makers:
            raise ValueError(f"loop policy {name!r}: one of {', '.join(makers)}")
        return makers[name]()

    @classmethod
    def for_backend(cls, arch: str, particles: int, deterministic: bool = False) -> "LoopPolicy":
        """The policy for ``arch`` (``cpu``, ``cuda``, ``vulkan``, as :func:`running_arch` names it) and a
        model of ``particles``: serial for ``deterministic`` runs (on any backend) and small CPU models."""
        if deterministic:
            return cls.serial_cpu()
        if arch == "cpu":
            return cls.serial_cpu() if particles < PARALLEL_THRESHOLD else cls.parallel_cpu()
        return cls.gpu()
