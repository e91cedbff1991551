# The demo (make demo): the paper's box, free to roll, in regular waves big enough to see, at a resolution
# that resolves them, in a shortened tank. Not the paper's case (that is box_in_waves.yaml: H = 0.029 m in
# 0.9 m of water, 141,000 particles, about an hour here): a 3.2 m tank, 0.5 m of water, T = 0.8 s
# (L = 1.0 m, kh = 3.1), H = 0.06 m (6 spacings at dp = 0.01), the box 1.05 m from the piston, a beach and
# a 0.9 m sponge at the far end. 16,357 particles, 8,000 steps, 3 min 16 s on 2 cores with frames
# (33d1965+, 2026-12-25). It ends by printing the waves and the roll against theory; measured then:
# the waves past the box 20.1 / 18.2 mm against the tank's potential flow's 21.3 / 20.6 mm, reflection
# 0.04; the roll 6.7 deg (6.4 with the free roll fitted beside it) against the tank theory's 4.97 deg:
# the paddle 1.05 m away makes the tank a resonator, and 8 s hold a free roll beating with the forced one.
name: demo
physics: {gravity: 9.81, density: 1000.0, viscosity: 1.0e-6}
discretisation: {spacing: 0.01}
time: {dt: 0.001, end: 8.0}
tank: {length: 3.2, height: 0.8}
water: {depth: 0.5}
wavemaker: {type: piston, period: 0.8, height: 0.06, ramp_periods: 2.0}
beach: {start: 2.4, slope: 0.5}
sponges: [{side: right, length: 0.9, strength: 10.0}]
bodies:
  - name: box
    size: [0.3, 0.1]
    center: [1.05, 0.5]
    center_of_gravity: [1.05, 0.5]
    density: 500.0
    inertia: 0.36
    free: [roll]
gauges:
  - {name: g060, type: elevation, x: 0.6}
  - {name: g160, type: elevation, x: 1.6}
  - {name: g185, type: elevation, x: 1.85}
output: {interval: 0.01, frames: {interval: 0.04, width: 1280}, checkpoint_interval: 1.0}
