# Not a paper case: one solitary wave from Goring's piston, run up a plane 1:3 beach.  h = 0.2 m,
# H = 0.04 m (H/h = 0.2, under Synolakis's breaking criterion 0.241 for this slope).  Boussinesq's wave:
# c = sqrt(g (h + H)) = 1.53 m/s; Synolakis's runup law R = 2.831 h sqrt(cot b) (H/h)^1.25 = 0.131 m.
# `taichi-mps analyze` compares the crest at each gauge with the target wave, the celerity between the
# gauges with c, and the highest edge on the beach with Synolakis.
name: solitary_runup
physics: {gravity: 9.81, density: 1000.0, viscosity: 1.0e-6}
discretisation: {spacing: 0.005}
solver: {preconditioner: multigrid, tolerance: 1.0e-8}
time: {dt: 0.0005, end: 4.5}
tank: {length: 4.3, height: 0.6}
water: {depth: 0.2}
wavemaker: {type: piston, wave: solitary, height: 0.04}
beach: {start: 3.0, slope: 0.3333333333, surface: plane}
gauges:
  - {name: g100, type: elevation, x: 1.0}
  - {name: g200, type: elevation, x: 2.0}
  - {name: g280, type: elevation, x: 2.8}
  - {name: edge, type: runup}
output: {interval: 0.01, frames: {interval: 0.04, width: 1280}, checkpoint_interval: 1.0}
