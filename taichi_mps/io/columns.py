"""The columns of a run directory's CSV files, named once."""
from __future__ import annotations

BODY_COLUMNS = ["t", "body", "x", "y", "theta_deg", "u", "v", "omega", "Fx", "Fy", "M_B"]


#: ``moorings.csv``: tension (N/m, per metre of span), length (m), the line's force on the body (N/m) and
#: its moment about G (N m/m), per line (numbered from 0 in the body's ``moorings``)
MOORING_COLUMNS = ["t", "body", "line", "tension", "length", "Fx", "Fy", "M"]


TANK_COLUMNS = ["t", "x", "theta_deg", "Fx", "Fy", "M"]


DIAGNOSTIC_COLUMNS = ["t", "fluid_count", "fluid_volume", "kinetic_energy", "potential_energy",
                      "surface_count", "cg_iterations", "cg_residual", "courant", "dt", "mean_level"]
