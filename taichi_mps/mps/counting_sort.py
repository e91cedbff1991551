"""Exclusive prefix sums and the counting sort built on them, serial (a CPU) or parallel (a GPU).

``start[0] = 0, start[k + 1] = start[k] + count[k]`` for ``k < length``: the cell list's cell offsets
and the pressure matrix's row offsets. The counting sort puts items ``i`` with key ``key[i]`` (counted
per key in ``count``) at ``sorted[start[key] ..]``, each key's items in increasing ``i``: the order
the neighbour lists, and so every sum over them, come out in.

:class:`SerialCounting` does both in single-thread loops (on a CPU the fastest: a few microseconds for a
paper-size tank's cells). :class:`ParallelCounting` computes the same values with parallel loops only: the
prefix sum by blocks (each block's total, a Hillis-Steele scan of the totals, then each block's running
sum from its offset) and the scatter by atomic slots, each key's items then put back in increasing order
by an insertion sort per key (a cell holds ~5 particles). :func:`counting_for` picks one by the policy.
"""
import math

import taichi as ti

#: items a block of the parallel prefix sum: each of its threads adds these serially
SCAN_BLOCK = 64


@ti.data_oriented
class SerialCounting:
    """Prefix sums and counting sort over ``length`` keys in single-thread loops."""

    def __init__(self, length: int):
        self.length = length

    @ti.func
    def exclusive_sum(self, count: ti.template(), start: ti.template()):
        """``start[k + 1] = start[k] + count[k]``, ``start[0] = 0``."""
        ti.loop_config(serialize=True)
        for k in range(self.length):
            if k == 0:
                start[0] = 0
            start[k + 1] = start[k] + count[k]

    @ti.func
    def sort(self, items: ti.template(), key: ti.template(), count: ti.template(), start: ti.template(),
             order: ti.template()):
        """``start`` from ``count``, then item ``i`` (of ``items``) at ``order[start[key[i]] + rank]`` in
        increasing ``i``; ``count`` is the cursor while it runs and holds the counts again at the end."""
        ti.loop_config(serialize=True)
        for k in range(self.length):
            if k == 0:
                start[0] = 0
            start[k + 1] = start[k] + count[k]
            count[k] = 0
        ti.loop_config(serialize=True)
        for i in range(items):
            c = key[i]
            order[start[c] + count[c]] = i
            count[c] += 1


@ti.data_oriented
class ParallelCounting:
    """The same prefix sums and counting sort with every loop parallel."""

    def __init__(self, length: int):
        self.length = length
        self.blocks = max(1, math.ceil(length / SCAN_BLOCK))
        #: Hillis-Steele rounds over the block totals (each adds the total 2^round blocks back)
        self.rounds = math.ceil(math.log2(self.blocks)) if self.blocks > 1 else 0
        self.totals = ti.field(ti.i32, (2, self.blocks))

    @ti.func
    def exclusive_sum(self, count: ti.template(), start: ti.template()):
        """``start[k + 1] = start[k] + count[k]``, ``start[0] = 0``, by blocks of SCAN_BLOCK."""
        m = ti.static(self.length)
        for b in range(self.blocks):
            s = 0
            for k in range(b * SCAN_BLOCK, ti.min((b + 1) * SCAN_BLOCK, m)):
                s += count[k]
            self.totals[0, b] = s
        for r in ti.static(range(self.rounds)):        # inclusive scan of the totals, ping-pong
            src, dst, reach = ti.static(r % 2, 1 - r % 2, 1 << r)
            for b in range(self.blocks):
                v = self.totals[src, b]
                if b >= reach:
                    v += self.totals[src, b - reach]
                self.totals[dst, b] = v
        last = ti.static(self.rounds % 2)
        for b in range(self.blocks):
            s = 0
            if b > 0:
                s = self.totals[last, b - 1]
            for k in range(b * SCAN_BLOCK, ti.min((b + 1) * SCAN_BLOCK, m)):
                start[k] = s
                s += count[k]
            if b == self.blocks - 1:
                start[m] = s

    @ti.func
    def sort(self, items: ti.template(), key: ti.template(), count: ti.template(), start: ti.template(),
             order: ti.template()):
        """As :meth:`SerialCounting.sort`: slots taken atomically, then each key's items sorted."""
        self.exclusive_sum(count, start)
        for k in range(self.length):
            count[k] = 0
        for i in range(items):
            c = key[i]
            order[start[c] + ti.atomic_add(count[c], 1)] = i
        for k in range(self.length):
            lo = start[k]
            for s in range(lo + 1, start[k + 1]):     # insertion sort of the key's few items
                v = order[s]
                t = s
                while t > lo and order[t - 1] > v:
                    order[t] = order[t - 1]
                    t -= 1
                order[t] = v


def counting_for(loops, length: int):
    """The prefix-sum and counting-sort variant ``loops`` (a :class:`~taichi_mps.mps.loops.LoopPolicy`)
    names, over ``length`` keys."""
    return ParallelCounting(length) if loops.parallel_scans else SerialCounting(length)
