"""Unit tests of taichi_mps.mps, a file a module."""
