"""Unit tests of taichi_mps.run, a file a module."""
