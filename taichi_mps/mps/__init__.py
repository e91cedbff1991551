"""The MPS solver: Taichi fields and passes of one time step, its linear solvers and the rigid bodies.

Nothing here writes output: rows for the CSV files are built in :mod:`taichi_mps.run` from component state.
"""
