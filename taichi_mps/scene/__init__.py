"""The scene: its schema (data only), ``--set`` overrides and YAML parsing.

This layer imports geometry and errors only; checks that need theory live in :mod:`taichi_mps.scene_checks`.
"""
