"""taichi_mps: a 2D numerical wave tank on the modified MPS method (Zhang, Tang & Wan 2016).

The package is layered; each layer imports only the layers below it (``pyproject.toml``'s
import-linter contract enforces it):

    cli, sweep                   command line, parameter sweeps
    run                          the Simulation loop, probes, recorders, checkpoints
    analysis, viz                run directory -> typed results; frames, video, plots
    mps                          the solver: fields, passes, linear solvers, rigid bodies
    scene_checks, expectations,  cross-field errors and warnings; Scene -> theory;
    setup                        Scene -> particle arrays
    scene                        the schema (data only), --set overrides, parsing
    theory, io                   closed-form and potential-flow theory; files and columns
    geometry                     polygons, outlines, lattices, surface readings
    errors                       the package's exceptions

The names below are imported on first use, so ``import taichi_mps.theory.waves`` does not start Taichi.
"""
import os

__version__ = "0.1.0"

# Taichi prints a banner on stdout when it is imported: not this program's output (ENABLE_TAICHI_HEADER_PRINT=1
# brings it back)
os.environ.setdefault("ENABLE_TAICHI_HEADER_PRINT", "0")

__all__ = ["ConfigError", "Scene", "Simulation", "load_scene", "__version__"]

_LAZY = {
    "ConfigError": "taichi_mps.errors",
    "Scene": "taichi_mps.scene.schema",
    "load_scene": "taichi_mps.scene_checks.problems",
    "Simulation": "taichi_mps.run.simulation",
}


def __getattr__(name):
    if name in _LAZY:
        import importlib  # noqa: PLC0415  (PEP 562 lazy attribute)

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'taichi_mps' has no attribute {name!r}")
