"""Unit tests of taichi_mps.theory, a file a module."""
