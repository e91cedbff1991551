"""Unit tests of taichi_mps.analysis, a file a module."""
