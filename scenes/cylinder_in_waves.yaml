# A half-immersed circular cylinder heaving in regular waves (shape: circle; not a case of the paper):
# radius 0.1 m, density 500, heave alone free, 1.0 m from a piston in a 3.0 m tank, 0.4 m deep, 1.0 m
# sponge at the far end.  T = 1.0 s (L = 1.46 m, K R = 0.40), H = 0.02 m.  `taichi-mps check` prints the
# heave that linear potential flow (the boundary elements, in this tank and in open water) expects;
# `taichi-mps analyze` the measured amplitude, RAO and phase beside it.
# `check` warns three times, knowingly: H is 4 spacings; the body stands between the gauges, so there
# is no reflection coefficient; the 1.0 m sponge is 0.68 wavelengths (about 13 % reflected, docs/journal).
name: cylinder_in_waves
physics: {gravity: 9.81, density: 1000.0, viscosity: 1.0e-6}
discretisation: {spacing: 0.005}
solver: {preconditioner: multigrid, tolerance: 1.0e-8}
time: {dt: 0.0005, end: 10.0}
tank: {length: 3.0, height: 0.8}
water: {depth: 0.4}
wavemaker: {type: piston, period: 1.0, height: 0.02, ramp_periods: 2.0}
sponges: [{side: right, length: 1.0, strength: 10.0}]
bodies:
  - name: cylinder
    shape: circle
    radius: 0.1
    center: [1.0, 0.4]
    density: 500.0
    free: [heave]
gauges:
  - {name: g050, type: elevation, x: 0.5}
  - {name: g160, type: elevation, x: 1.6}
output: {interval: 0.01, frames: {interval: 0.04, width: 1280}, checkpoint_interval: 1.0}
