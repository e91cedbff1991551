# The paper's box in waves (section 3.3; docs/validation/references.md): the wave tank of wave_making.yaml
# (5.5 m x 1.5 m, 0.9 m deep, piston, 1:2 beach from 4.0 m, 1.0 m sponge; T = 0.8 s, H = 0.029 m)
# with the 0.3 m x 0.1 m box at 1.05 m from the paddle's rest position, its centre of gravity fixed on
# the still waterline, free to roll, I = 0.36 kg m^2.  dt = 0.0004 s, 10 s, dp = 0.004 (the paper's).
# Potential flow predicts a steady roll amplitude of about 3.7 deg (M_B about 1.45 N m) in open water,
# and 2.36 deg in this tank, where the paddle 1.05 m away reflects the body's waves (`taichi-mps check`).
name: box_in_waves
physics: {gravity: 9.8, density: 1000.0, viscosity: 1.01e-6}
discretisation: {spacing: 0.004}
solver: {preconditioner: multigrid, tolerance: 1.0e-8}   # Jacobi is the reference; a multigrid step is ~4x cheaper at the paper size
time: {dt: 0.0004, end: 10.0}
tank: {length: 5.5, height: 1.5}
water: {depth: 0.9}
wavemaker: {type: piston, period: 0.8, height: 0.029, ramp_periods: 2.0}   # the paper's rigid paddle: it reflects (absorbing_tank.yaml absorbs)
beach: {start: 4.0, slope: 0.5}
sponges: [{side: right, length: 1.0, strength: 10.0}]
bodies:
  - name: box
    size: [0.3, 0.1]
    center: [1.05, 0.9]
    center_of_gravity: [1.05, 0.9]
    density: 500.0
    inertia: 0.36
    free: [roll]
gauges:
  - {name: g060, type: elevation, x: 0.6}
  - {name: g200, type: elevation, x: 2.0}
  - {name: g225, type: elevation, x: 2.25}
output: {interval: 0.01, frames: {interval: 0.04, width: 1280}, checkpoint_interval: 1.0}
