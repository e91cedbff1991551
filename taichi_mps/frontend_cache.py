"""Memoise the source excerpts Taichi's Python frontend formats for every AST node it transforms.

Taichi (1.7) turns each kernel's Python AST into its own IR every time a kernel is materialised: on the
first call after every ``ti.init`` and for every new instance of a ``data_oriented`` class, offline
cache or not. For each statement and expression node it formats, eagerly, the excerpt an error message
would show (``ASTTransformerContext.get_pos_info``: the source line wrapped by ``textwrap`` with a
caret line under the node). That formatting is about 40 % of the frontend's time, and the frontend is
most of the cost of building a model when the kernel cache is warm (README, "Start-up").

The excerpt depends only on the kernel's source text, where the kernel sits in its file and the node's
position, so :func:`install` caches it under those keys and returns the very string Taichi would have
built: error messages are unchanged. It patches one private method, and only where that method has the
shape this module was written against (``TAICHI_MPS_FRONTEND_CACHE=0`` turns it off).
"""
from __future__ import annotations

import ast
import os

_COMPOUND = (ast.For, ast.While, ast.FunctionDef, ast.If)
_MAX_ENTRIES = 200_000


def install() -> bool:
    """Patch Taichi's ``get_pos_info`` with a memoising wrapper once; returns whether it is in place."""
    if os.environ.get("TAICHI_MPS_FRONTEND_CACHE", "1") == "0":
        return False
    try:
        from taichi.lang.ast.ast_transformer_utils import ASTTransformerContext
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
    return True
