"""taichi_mps: a 2D numerical wave tank on the modified MPS method (Zhang, Tang & Wan 2016)."""
__version__ = "0.1.0"
