"""Both prefix-sum and counting-sort variants (taichi_mps/mps/counting_sort.py) against numpy."""
import numpy as np
import pytest
import taichi as ti

from taichi_mps.mps.counting_sort import SCAN_BLOCK, ParallelCounting, SerialCounting
from taichi_mps.run.simulation import init_taichi


@ti.data_oriented
class _Harness:
    def __init__(self, variant, keys: int, items: int):
        self.counting = variant(keys)
        self.items = items
        self.count = ti.field(ti.i32, keys)
        self.start = ti.field(ti.i32, keys + 1)
        self.key = ti.field(ti.i32, max(items, 1))
        self.order = ti.field(ti.i32, max(items, 1))

    @ti.kernel
    def scan(self):
        self.counting.exclusive_sum(self.count, self.start)

    @ti.kernel
    def sort(self):
        for i in range(self.items):
            ti.atomic_add(self.count[self.key[i]], 1)
        self.counting.sort(self.items, self.key, self.count, self.start, self.order)


@pytest.mark.parametrize("variant", [SerialCounting, ParallelCounting])
@pytest.mark.parametrize("keys", [1, SCAN_BLOCK - 1, SCAN_BLOCK, SCAN_BLOCK + 1, 5 * SCAN_BLOCK + 3, 20000])
def test_exclusive_sum_is_numpys_cumulative_sum(variant, keys):
    init_taichi("cpu")
    h = _Harness(variant, keys, 0)
    count = np.random.default_rng(keys).integers(0, 40, keys).astype(np.int32)
    h.count.from_numpy(count)
    h.scan()
    np.testing.assert_array_equal(h.start.to_numpy(), np.concatenate([[0], np.cumsum(count)]))


@pytest.mark.parametrize("variant", [SerialCounting, ParallelCounting])
def test_counting_sort_orders_each_key_by_item(variant):
    """Items sorted by key, each key's items in increasing index: a stable sort, the cell list's order."""
    init_taichi("cpu")
    keys, items = 700, 5000
    key = np.random.default_rng(1).integers(0, keys, items).astype(np.int32)
    h = _Harness(variant, keys, items)
    h.key.from_numpy(key)
    h.count.fill(0)
    h.sort()
    np.testing.assert_array_equal(h.order.to_numpy(), np.argsort(key, kind="stable"))
    np.testing.assert_array_equal(h.count.to_numpy(), np.bincount(key, minlength=keys))
    np.testing.assert_array_equal(h.start.to_numpy(), np.concatenate([[0], np.cumsum(np.bincount(key, minlength=keys))]))
