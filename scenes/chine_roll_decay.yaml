# Damped roll of a hard-chine barge section (shape: polygon; not a case of the paper): 0.3 m wide,
# 0.12 m deep, its bilges cut 0.06 m in and 0.04 m up, floating at half its depth with G held on the still
# waterline at its centre line, free to roll from a 10 deg heel; the inertia a uniform section's about G.
# roll_decay.yaml's tank: 2.1 m, 0.4 m of water, 0.6 m sponges at both ends.  `taichi-mps check` prints the
# natural roll period and radiation-only decay of linear potential flow (the boundary elements of the
# wetted contour); `taichi-mps analyze` the measured ones beside them.
name: chine_roll_decay
physics: {gravity: 9.81, density: 1000.0, viscosity: 1.0e-6}
discretisation: {spacing: 0.005}
solver: {preconditioner: multigrid, tolerance: 1.0e-8}
time: {dt: 0.0005, end: 4.0}
tank: {length: 2.1, height: 0.8}
water: {depth: 0.4}
sponges:
  - {side: left, length: 0.6, strength: 10.0}
  - {side: right, length: 0.6, strength: 10.0}
bodies:
  - name: barge
    shape: polygon
    vertices: [[-0.15, 0.06], [-0.15, -0.02], [-0.09, -0.06], [0.09, -0.06], [0.15, -0.02], [0.15, 0.06]]
    center: [1.05, 0.4]
    center_of_gravity: [1.05, 0.4]
    mass: 15.6             # kg/m: what its draft of 0.06 m displaces (the section's density 464 kg/m^3)
    initial_roll_deg: 10.0
    free: [roll]
gauges:
  - {name: eta_left, type: elevation, x: 0.7}
  - {name: eta_right, type: elevation, x: 1.4}
output: {interval: 0.01, frames: {interval: 0.04, width: 1280}, checkpoint_interval: 1.0}
