# Free heave of a half-immersed circular cylinder (shape: circle): radius 0.1 m, density 500, so it
# floats with its centre on the still waterline; released 20 mm (0.2 R) above that, heave alone free.
# 2.1 m tank, 0.4 m of water, 0.6 m sponges at both ends (the body 0.75 m clear of each), as in
# roll_decay.yaml.  `taichi-mps analyze` gives the damped heave period, the decay per cycle and the
# draft it settles at (hydrostatics: 0.1 m).  Finer: --set discretisation.spacing=0.0025 (dt 0.00025).
# `check` warns that the cylinder starts 20 mm above its floating draft: that offset is the heave decay's
# initial displacement, on purpose.
name: cylinder_heave
physics: {gravity: 9.81, density: 1000.0, viscosity: 1.0e-6}
discretisation: {spacing: 0.005}
solver: {preconditioner: multigrid, tolerance: 1.0e-8}
time: {dt: 0.0005, end: 4.0}
tank: {length: 2.1, height: 0.7}
water: {depth: 0.4}
sponges:
  - {side: left, length: 0.6, strength: 10.0}
  - {side: right, length: 0.6, strength: 10.0}
bodies:
  - name: cylinder
    shape: circle
    radius: 0.1
    center: [1.05, 0.42]
    density: 500.0
    free: [heave]
gauges:
  - {name: eta_left, type: elevation, x: 0.7}
  - {name: eta_right, type: elevation, x: 1.4}
output: {interval: 0.01, frames: {interval: 0.04, width: 1280}, checkpoint_interval: 1.0}
