# The paper's box (box_in_waves.yaml's tank, 1.05 m from the wave-maker) rolling freely from a 5 deg heel
# beside a paddle that makes no wave and absorbs what the roll sends it (wavemaker.height: 0 with
# absorption: true, its gains set at the roll's period, 1.05 s).  With the paper's rigid paddle the roll's
# own waves come back to the box; measured at dp = 0.01 (docs/validation/README.md, "Active absorption"),
# this roll decays cycle after cycle, but more slowly than in open water.  About 10 min on 2 cores.
name: absorbing_free_roll
physics: {gravity: 9.8, density: 1000.0, viscosity: 1.01e-6}
discretisation: {spacing: 0.01}
solver: {preconditioner: multigrid, tolerance: 1.0e-8}
time: {dt: 0.001, end: 8.0}
tank: {length: 5.5, height: 1.5}
water: {depth: 0.9}
wavemaker: {type: piston, period: 1.05, height: 0.0, ramp_periods: 0.0, absorption: true}
beach: {start: 4.0, slope: 0.5}
sponges: [{side: right, length: 1.0, strength: 10.0}]
bodies:
  - name: box
    size: [0.3, 0.1]
    center: [1.05, 0.9]
    center_of_gravity: [1.05, 0.9]
    density: 500.0
    inertia: 0.36
    initial_roll_deg: 5.0
    free: [roll]
gauges:
  - {name: g060, type: elevation, x: 0.6}
  - {name: g200, type: elevation, x: 2.0}
output: {interval: 0.01, frames: {interval: 0.04, width: 1280}, checkpoint_interval: 1.0}
