# Two bodies in one tank, a flap wave-maker and shallower water (not a case of the paper; README,
# "Other bodies"): an 8 m tank, 0.5 m deep, a bottom-hinged flap making T = 1.4 s, H = 0.04 m
# (kh = 1.22), a 1:4 beach from 6 m under a 1.5 m sponge.  A 0.4 m x 0.16 m box (density 500, G 20 mm
# below its centre) floats free in surge, heave and roll at 2 m; a circular cylinder (radius 0.12 m)
# heaves alone at 4 m.  Run at this dp = 0.01 on 2026-12-23 (12,000 steps, 18 min on 2 cores):
# roll 3.58 deg against 3.59 deg by open-water potential flow at the measured wave height, box heave
# 20.4 mm (21.4), cylinder heave 19.6 mm (20.9).  `check` warns that the sponge is 0.58 wavelengths.
# `check` warns twice, knowingly: H is 4 spacings (dp = 0.01), and the 1.5 m sponge is 0.58 wavelengths
# (it may reflect over 10 %; a longer one costs tank length).
name: two_bodies_flap
physics: {gravity: 9.81, density: 1000.0, viscosity: 1.0e-6}
discretisation: {spacing: 0.01}
solver: {preconditioner: multigrid, tolerance: 1.0e-8}
time: {dt: 0.001, end: 12.0}
tank: {length: 8.0, height: 1.0}
water: {depth: 0.5}
wavemaker: {type: flap, period: 1.4, height: 0.04, ramp_periods: 2.0}
beach: {start: 6.0, slope: 0.25}
sponges: [{side: right, length: 1.5, strength: 10.0}]
bodies:
  - name: box
    size: [0.4, 0.16]
    center: [2.0, 0.5]
    center_of_gravity: [2.0, 0.48]
    density: 500.0
    inertia: 0.5
    free: [surge, heave, roll]
  - name: cyl
    shape: circle
    radius: 0.12
    center: [4.0, 0.5]
    density: 500.0
    free: [heave]
gauges:
  - {name: g100, type: elevation, x: 1.0}
  - {name: g130, type: elevation, x: 1.3}
  - {name: g300, type: elevation, x: 3.0}
  - {name: g500, type: elevation, x: 5.0}
output: {interval: 0.02, frames: {interval: 0.1, width: 640}, checkpoint_interval: 2.0}
