"""Analysis: a run directory's records into results against theory.  Numpy (and scipy) only, never Taichi."""
