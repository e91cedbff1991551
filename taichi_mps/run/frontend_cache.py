"""Memoise what Taichi's Python frontend re-reads and re-formats each time it transforms a kernel.

Taichi (1.7) turns each kernel's Python AST into its own IR every time a kernel is materialised: on the
first call after every ``ti.init`` and for every new instance of a ``data_oriented`` class, offline
cache or not. For each statement and expression node it formats, eagerly, the excerpt an error message
would show (``ASTTransformerContext.get_pos_info``: the source line wrapped by ``textwrap`` with a
caret line under the node). That formatting is about 40 % of the frontend's time, and the frontend is
most of the cost of building a model when the kernel cache is warm (docs/performance.md, "Building
a model with the kernel cache warm").

The excerpt depends only on the kernel's source text, where the kernel sits in its file and the node's
position, so :func:`install` caches it under those keys and returns the very string Taichi would have
built: error messages are unchanged. The frontend also re-reads each kernel's and ``ti.func``'s source
(``inspect.getsourcelines``, which tokenises the file from the function's first line: another ~20 % of
its time); that is cached by the function's code object, which fixes its source for the life of the
process, and handed out as a fresh list each time. Both patches touch private names, and only where
they have the shape this module was written against (``TAICHI_MPS_FRONTEND_CACHE=0`` turns both off).
"""
from __future__ import annotations

import ast
import os

_COMPOUND = (ast.For, ast.While, ast.FunctionDef, ast.If)


_MAX_ENTRIES = 200_000


def install() -> bool:
    """Patch Taichi's ``get_pos_info`` and its kernel module's source reads with memoising wrappers,
    once; returns whether the excerpt memo is in place."""
    if os.environ.get("TAICHI_MPS_FRONTEND_CACHE", "1") == "0":
        return False
    try:
        from taichi.lang.ast.ast_transformer_utils import ASTTransformerContext  # noqa: PLC0415  (internal)
    except ImportError:
        return False
    original = getattr(ASTTransformerContext, "get_pos_info", None)
    if original is None:
        return False
    if getattr(original, "_taichi_mps_memoised", False):
        return True
    cache: dict = {}

    def get_pos_info(self, node):
        try:
            source_key = self.__dict__.get("_taichi_mps_source_key")
            if source_key is None:
                source_key = (self.file, self.lineno_offset, self.indent, self.func.func.__name__,
                              hash(tuple(self.src)))
                self.__dict__["_taichi_mps_source_key"] = source_key
            body_line = node.body[0].lineno if isinstance(node, _COMPOUND) and node.body else None
            key = (source_key, type(node).__name__, node.lineno, node.end_lineno, node.col_offset,
                   node.end_col_offset, body_line)
        except AttributeError:
            return original(self, node)
        text = cache.get(key)
        if text is None:
            text = original(self, node)
            if len(cache) >= _MAX_ENTRIES:
                cache.clear()
            cache[key] = text
        return text

    get_pos_info._taichi_mps_memoised = True
    get_pos_info.__wrapped__ = original
    get_pos_info.__doc__ = original.__doc__
    ASTTransformerContext.get_pos_info = get_pos_info
    _memoise_source_reads()
    return True


def _memoise_source_reads():
    """Cache ``getsourcelines`` / ``getsourcefile`` as Taichi's kernel module calls them, by code object."""
    try:
        from taichi.lang import kernel_impl  # noqa: PLC0415  (internal)
    except ImportError:
        return
    lines_of, file_of = getattr(kernel_impl, "getsourcelines", None), getattr(kernel_impl, "getsourcefile", None)
    if lines_of is None or file_of is None or getattr(lines_of, "_taichi_mps_memoised", False):
        return
    getsourcelines = _by_code_object(lines_of, lambda hit: (list(hit[0]), hit[1]))   # a fresh list
    getsourcefile = _by_code_object(file_of, lambda hit: hit)
    for patched, original in ((getsourcelines, lines_of), (getsourcefile, file_of)):
        patched._taichi_mps_memoised = True
        patched.__wrapped__ = original
    kernel_impl.getsourcelines = getsourcelines
    kernel_impl.getsourcefile = getsourcefile


def _by_code_object(read, hand_out):
    """``read(obj)`` cached by ``obj.__code__`` (objects without one are read each time)."""
    cache: dict = {}

    def memoised(obj):
        code = getattr(obj, "__code__", None)
        if code is None:
            return read(obj)
        hit = cache.get(code)
        if hit is None:
            hit = cache[code] = read(obj)
        return hand_out(hit)

    return memoised
