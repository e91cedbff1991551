# A rectangular tank swayed harmonically (tank.motion): 0.6 m long, 0.2 m of water, a sway of 10 mm at
# 1.25 times the first sloshing period (ratio 0.8 of its frequency), ramped over two periods.  The
# fluid is solved in the tank's frame; tank.csv has the fluid's force on the tank.  Linear theory
# (taichi_mps/sloshing.py: sway_response) gives the wall elevation and the force to compare with.
name: sloshing_sway
discretisation: {spacing: 0.005}
time: {dt: 0.0005, end: 12.0}
solver: {preconditioner: multigrid, tolerance: 1.0e-8}
tank: {length: 0.6, height: 0.4, motion: {type: sway, amplitude: 0.01, period: 1.24, ramp_periods: 2}}
water: {depth: 0.2}
gauges:
  - {name: eta_left, type: elevation, x: 0.01}
  - {name: eta_right, type: elevation, x: 0.59}
  - {name: eta_mid, type: elevation, x: 0.3}
output: {interval: 0.01, frames: {interval: 0.05}}
