"""Theory: closed-form wave-maker and wave theory, potential flow, catenaries and linear sloshing.

Numbers in, numbers out; independent of the solver, and the reference every validation test compares with.
"""
