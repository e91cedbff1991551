"""Expectations: the one place that maps a Scene onto theory (hydrostatics, potential flow, sloshing).

``check``, the warnings, ``analyze`` and the sweep take their reference numbers from here.
"""
