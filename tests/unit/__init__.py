"""Unit tests: tests/unit/<subpackage>/test_<module>.py tests taichi_mps/<subpackage>/<module>.py."""
