"""The unknowns of the pressure equation with no path to a Dirichlet row, found and pinned.

Fluid sealed from the free surface (a pocket under a body, a drop in a closed corner) makes a group of
unknowns whose rows have no Dirichlet weight: the PPE is singular there. An unknown is *grounded* when its
row has a Dirichlet weight (more than 1e-12 of its diagonal) or a grounded column; every unknown that is not
has its diagonal raised by 1e-3, which pins the group's pressure near zero offset. Two searches give the
same grounded set:

* :class:`SweepGrounding` (a CPU): serial sweeps over the rows, alternately forward and backward in memory
  order, mark a row grounded as soon as one of its columns is, so a sweep carries the mark along every
  chain of increasing (or decreasing) index at once; a tank's fluid is marked in one or two sweeps, and a
  last sweep that marks nothing ends the search.
* :class:`LabelGrounding` (a GPU): parallel min-label propagation with shortcutting. Unknown ``i`` starts
  with label ``n - 1 - i`` (naming unknown ``i``), a grounded one with -1; a round takes, for every
  unknown, the least label of its row's columns, then the label of the unknown its label names. A label is
  always -1 or names an unknown of the same connected group, and labels only fall, so the rounds end; when
  one changes nothing, every label is constant over its group, so -1 exactly on the groups that hold a
  grounded row. The shortcut carries a label along a chain in a number of rounds that grows about with the
  logarithm of its length. Labels count down from the last index because the water is laid out column by
  column from the bottom up: the least label near a particle then names one above it, toward the free
  surface where the grounded rows are, and the -1 comes down the shortcuts. On the paper-size still-water
  tank that takes 8 rounds; labels counting up (naming particles below) took 32 (docs/performance.md).
"""
import numpy as np
import taichi as ti

#: the diagonal's growth on an ungrounded unknown
PIN = 1e-3
#: rounds of label propagation a launch (the host reads the last round's changes after each launch)
ROUNDS_PER_LAUNCH = 4


@ti.data_oriented
class _Grounding:
    """What both searches share: the fields, the Dirichlet test a search starts from, and the numpy view
    of its answer (each search says, by :meth:`is_grounded`, which unknowns it found grounded)."""

    def __init__(self, fields, matrix):
        self.n = fields.n
        self.serial = fields.serial
        self.is_unknown = fields.is_unknown
        self.A = matrix

    @ti.func
    def has_dirichlet_weight(self, i) -> ti.i32:
        return self.is_unknown[i] == 1 and self.A.dirichlet_weight[i] > 1e-12 * self.A.diag[i]

    @ti.kernel
    def _grounded_out(self, out: ti.types.ndarray()):
        for i in range(self.n):
            out[i] = 1 if self.is_unknown[i] == 1 and self.is_grounded(i) else 0

    def grounded_unknowns(self) -> np.ndarray:
        """1 for each grounded unknown, else 0 (after :meth:`pin`)."""
        out = np.zeros(self.n, dtype=np.int32)
        self._grounded_out(out)
        return out


@ti.data_oriented
class SweepGrounding(_Grounding):
    """Serial forward and backward sweeps, in the launch of the caller (:meth:`pin_ungrounded`)."""

    def __init__(self, fields, matrix):
        super().__init__(fields, matrix)
        self.grounded = ti.field(ti.i32, self.n)

    @ti.func
    def is_grounded(self, i) -> ti.i32:
        return self.grounded[i] == 1

    @ti.func
    def pin_ungrounded(self) -> ti.i32:
        """Marks the grounded unknowns and pins the rest; returns how many were pinned."""
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            self.grounded[i] = 1 if self.has_dirichlet_weight(i) else 0
        marked = 1
        sweep = 0
        while marked > 0:                  # the loops nested in a while run serially
            marked = 0
            for k in range(self.n):
                i = k if sweep % 2 == 0 else self.n - 1 - k
                if self.is_unknown[i] == 1 and self.grounded[i] == 0:
                    for m in range(self.A.row_start[i], self.A.row_start[i + 1]):
                        if self.grounded[self.A.col[m]] == 1:
                            self.grounded[i] = 1
                            marked += 1
                            break
            sweep += 1
        pinned = 0
        ti.loop_config(serialize=self.serial)
        for i in range(self.n):
            if self.is_unknown[i] == 1 and self.grounded[i] == 0:
                self.A.diag[i] *= 1.0 + PIN
                pinned += 1
        return pinned

    @ti.kernel
    def pin_alone(self) -> ti.i32:
        return self.pin_ungrounded()

    def pin(self) -> int:
        """:meth:`pin_ungrounded` in a launch of its own; returns the unknowns pinned."""
        return int(self.pin_alone())


@ti.data_oriented
class LabelGrounding(_Grounding):
    """Parallel min-label propagation, ROUNDS_PER_LAUNCH rounds a launch until a round changes nothing."""

    def __init__(self, fields, matrix):
        super().__init__(fields, matrix)
        self.label = ti.field(ti.i32, self.n)
        #: 0: changes in the launch's last round, 1: unknowns pinned by the launch
        self.count = ti.field(ti.i32, 2)
        #: rounds the last :meth:`pin` took
        self.rounds = 0

    @ti.func
    def round(self) -> ti.i32:
        """One round: each unknown's label to its columns' least, then to the label of the unknown its
        label names (label ``l`` names unknown ``n - 1 - l``); returns the labels changed."""
        changed = 0
        for i in range(self.n):
            if self.is_unknown[i] == 1:
                least = self.label[i]
                for m in range(self.A.row_start[i], self.A.row_start[i + 1]):
                    least = ti.min(least, self.label[self.A.col[m]])
                if least < self.label[i]:
                    self.label[i] = least
                    changed += 1
        for i in range(self.n):
            if self.is_unknown[i] == 1:
                own = self.label[i]
                if own >= 0:
                    further = self.label[self.n - 1 - own]
                    if further < own:
                        self.label[i] = further
                        changed += 1
        return changed

    @ti.func
    def start_labels(self):
        """Unknown i names itself (label n - 1 - i); a row with a Dirichlet weight is grounded (-1)."""
        for i in range(self.n):
            self.label[i] = -1 if self.has_dirichlet_weight(i) else self.n - 1 - i

    @ti.func
    def rounds_then_pin(self):
        """ROUNDS_PER_LAUNCH rounds; if the last changed nothing, the unknowns left unlabelled pinned."""
        changed = 0
        for _ in ti.static(range(ROUNDS_PER_LAUNCH)):
            changed = self.round()
        self.count[0] = changed
        pinned = 0
        for i in range(self.n):
            if self.count[0] == 0 and self.is_unknown[i] == 1 and not self.is_grounded(i):
                self.A.diag[i] *= 1.0 + PIN
                pinned += 1
        self.count[1] = pinned

    @ti.kernel
    def first_launch(self) -> (ti.i32, ti.i32):
        self.start_labels()
        self.rounds_then_pin()
        return self.count[0], self.count[1]

    @ti.kernel
    def next_launch(self) -> (ti.i32, ti.i32):
        self.rounds_then_pin()
        return self.count[0], self.count[1]

    def pin(self) -> int:
        """Labels the grounded unknowns and pins the rest; returns how many were pinned."""
        changed, pinned = self.first_launch()
        self.rounds = ROUNDS_PER_LAUNCH
        while changed != 0:
            changed, pinned = self.next_launch()
            self.rounds += ROUNDS_PER_LAUNCH
        return int(pinned)

    @ti.func
    def is_grounded(self, i) -> ti.i32:
        return self.label[i] == -1


def grounding_for(loops, fields, matrix):
    """The grounding search ``loops`` (a :class:`~taichi_mps.mps.loops.LoopPolicy`) names."""
    return LabelGrounding(fields, matrix) if loops.parallel_grounding else SweepGrounding(fields, matrix)
