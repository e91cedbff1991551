# A box on catenary moorings in waves (not a case of the paper): the paper's 0.3 m x 0.1 m box (density
# 500, G on the still waterline, I = 0.36 kg m^2) free in surge, heave and roll 2 m from the piston, held
# by two chains from anchors on the floor 1.2 m either side to its bottom corners: 1.6 m of line each,
# 4 N/m submerged, EA 2e4 N per metre of span (taichi_mps/catenary.py: part of each chain lies on the
# floor). `taichi-mps check` prints each line's tension (4.27 N/m at the start: H 0.87, V 4.18), the
# moorings' stiffness (surge 12.4 N/m) and potential flow's surge period on them, 8.4 s; the lines' weight
# pulls the box 8.4 N/m down, so it settles about 3 mm deeper. A 7 m tank, 0.9 m of water, T = 1.4 s,
# H = 0.05 m (5 spacings at this dp = 0.01), a 1:2 beach under a 2.5 m sponge (0.86 wavelengths).
# `analyze` gives the motions against potential flow with the moorings' stiffness and each line's
# tension (moorings.csv) against potential flow's dT/dq . xi.
name: catenary_box_in_waves
physics: {gravity: 9.81, density: 1000.0, viscosity: 1.0e-6}
discretisation: {spacing: 0.01}
solver: {preconditioner: multigrid, tolerance: 1.0e-8}
time: {dt: 0.001, end: 12.0}
tank: {length: 7.0, height: 1.2}
water: {depth: 0.9}
wavemaker: {type: piston, period: 1.4, height: 0.05, ramp_periods: 2.0}
beach: {start: 5.0, slope: 0.5}
sponges: [{side: right, length: 2.5, strength: 10.0}]
bodies:
  - name: box
    size: [0.3, 0.1]
    center: [2.0, 0.9]
    density: 500.0
    inertia: 0.36
    free: [surge, heave, roll]
    moorings:
      - {type: catenary, anchor: [0.8, 0.0], fairlead: [1.85, 0.85], length: 1.6, weight: 4.0, axial_stiffness: 2.0e4}
      - {type: catenary, anchor: [3.2, 0.0], fairlead: [2.15, 0.85], length: 1.6, weight: 4.0, axial_stiffness: 2.0e4}
gauges:
  - {name: g100, type: elevation, x: 1.0}
  - {name: g160, type: elevation, x: 1.6}
  - {name: g300, type: elevation, x: 3.0}
output: {interval: 0.01, frames: {interval: 0.04, width: 1280}, checkpoint_interval: 1.0}
