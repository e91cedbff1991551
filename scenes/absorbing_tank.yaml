# The paper's box in waves (box_in_waves.yaml) in a tank that behaves as open water: the piston absorbs the
# waves the box sends back (wavemaker.absorption; docs/method/wave-maker.md, "Active absorption"), the
# beach and the sponge absorb at the far end.  The paper's own scenes keep its rigid, reflecting paddle,
# with which the box rolls at the tank's 2.36 deg; here potential flow in open water (about 3.7 deg) is the
# theory (`taichi-mps check`).  At dp = 0.01 and dt = 0.001 s (the paper's dp = 0.004 with dt = 0.0004
# takes an hour on 2 cores); 16 s, so that the steady roll has periods to settle after the transient.
name: absorbing_tank
physics: {gravity: 9.8, density: 1000.0, viscosity: 1.01e-6}
discretisation: {spacing: 0.01}
solver: {preconditioner: multigrid, tolerance: 1.0e-8}
time: {dt: 0.001, end: 16.0}
tank: {length: 5.5, height: 1.5}
water: {depth: 0.9}
wavemaker: {type: piston, period: 0.8, height: 0.029, ramp_periods: 2.0, absorption: true}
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
