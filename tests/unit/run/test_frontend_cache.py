"""The memoised source excerpts of Taichi's frontend (taichi_mps.frontend_cache) change no message."""
import pytest
import taichi as ti
from taichi.lang.ast.ast_transformer_utils import ASTTransformerContext

from taichi_mps.run import frontend_cache
from taichi_mps.run.simulation import init_taichi


def _kernels():
    field = ti.field(ti.f64, shape=8)

    @ti.kernel
    def smooth(weight: ti.f64) -> ti.f64:
        total = 0.0
        for i in range(1, 7):
            if field[i] > 0.0:
                field[i] = (weight * field[i - 1]
                            + field[i + 1]) * 0.5
            else:
                for k in ti.static(range(2)):
                    total += field[i] * k
        return total

    return field, smooth


def test_memoised_excerpts_equal_taichi_own_on_every_node(monkeypatch):
    assert frontend_cache.install()
    memoised = ASTTransformerContext.get_pos_info
    original = memoised.__wrapped__
    seen = []

    def checking(self, node):
        text = memoised(self, node)
        assert text == original(self, node)
        seen.append(text)
        return text

    monkeypatch.setattr(ASTTransformerContext, "get_pos_info", checking)
    for _ in range(2):                  # the second materialisation is served from the cache
        ti.init(arch=ti.cpu, default_fp=ti.f64, offline_cache=True, log_level=ti.WARN)
        field, smooth = _kernels()
        field.fill(1.0)
        assert smooth(2.0) == 0.0
    half = len(seen) // 2
    assert half > 40 and seen[:half] == seen[half:]


def test_a_kernel_error_still_quotes_the_offending_line():
    init_taichi("cpu")

    @ti.kernel
    def broken() -> ti.f64:
        return undefined_name_here * 2.0  # noqa: F821

    with pytest.raises(ti.TaichiCompilationError) as err:
        broken()
    message = str(err.value)
    assert "undefined_name_here * 2.0" in message and "^^^" in message and "broken" in message
    with pytest.raises(ti.TaichiCompilationError) as again:         # the same excerpt from the cache
        broken()
    assert str(again.value) == message


def test_memoised_source_reads_equal_inspect_and_hand_out_fresh_lists():
    import inspect

    from taichi.lang import kernel_impl

    assert frontend_cache.install()
    read = kernel_impl.getsourcelines
    assert getattr(read, "_taichi_mps_memoised", False)
    first, start = read(_kernels)
    assert (first, start) == inspect.getsourcelines(_kernels)
    first.append("# a transform may edit its copy\n")
    again, _ = read(_kernels)
    assert again == inspect.getsourcelines(_kernels)[0]
    assert kernel_impl.getsourcefile(_kernels) == inspect.getsourcefile(_kernels)
