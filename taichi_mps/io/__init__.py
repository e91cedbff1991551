"""Files of a run directory: atomic writes, CSV writers and readers, and the columns of every file."""
