"""Unit tests of taichi_mps.scene_checks, a file a module."""
