# Runup of regular long waves on a plane 1:3.3 beach (docs/journal/wave-tank.md, "Runup on the beach"): a 3.8 m tank,
# 0.25 m of water, the beach from 2.5 m (the still shoreline at 3.33 m), a piston making T = 2 s,
# H = 24 mm (kh = 0.52), no sponge.  `taichi-mps check` prints the linear shallow-water runup of Keller
# & Keller (R/a = 4.91 here) and the breaking parameter (0.66); `taichi-mps analyze` gives each swash's
# runup and rundown against it, and the beach's reflection from the two gauges.  The beach is built
# from layers parallel to the slope (`surface: plane`).  Measured (2026-12-21, dp = 0.008): swash
# amplitude 31.1 mm, reflection 0.86, R/a 4.34 on the two-gauge incident amplitude (2.59 on the
# target's 12 mm: the piston re-reflects, so neither is a clean incident wave); the default
# staircase (`surface: steps`) took most of the wave's energy: 26.0 mm, reflection 0.12-0.32.
# `check` warns twice, on purpose: H is 3 spacings (a finer dp of 0.005 costs 2.6x the particles),
# and there is no sponge, since the run-up is read before the beach's reflection returns to the paddle.
name: beach_runup
physics: {gravity: 9.81, density: 1000.0, viscosity: 1.0e-6}
discretisation: {spacing: 0.008}
solver: {preconditioner: multigrid, tolerance: 1.0e-8}
time: {dt: 0.0008, end: 12.0}
tank: {length: 3.8, height: 0.5}
water: {depth: 0.25}
wavemaker: {type: piston, period: 2.0, height: 0.024, ramp_periods: 1.0}
beach: {start: 2.5, slope: 0.3, surface: plane}
gauges:
  - {name: g100, type: elevation, x: 1.0}
  - {name: g170, type: elevation, x: 1.7}
  - {name: edge, type: runup}
output: {interval: 0.02, frames: {interval: 0.04, width: 1280}, checkpoint_interval: 1.0}
