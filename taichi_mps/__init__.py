"""taichi_mps: a 2D numerical wave tank on the modified MPS method (Zhang, Tang & Wan 2016)."""
__version__ = "0.1.0"

from .config import ConfigError, Scene, load_scene  # noqa: E402
from .simulation import Simulation  # noqa: E402

__all__ = ["ConfigError", "Scene", "Simulation", "load_scene", "__version__"]
