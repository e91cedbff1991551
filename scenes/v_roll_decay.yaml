# Damped roll of a V-section (shape: polygon; not a case of the paper): a 90 deg wedge 0.3 m wide and
# 0.15 m deep (vertices relative to `center`, the section's centroid), density 500, released heeled 10 deg
# with G at `center` 0.4 m up (the still level), free in heave and roll.  At that height its draft is
# 0.1 m against the floating 0.1061 m, so it also sinks 6 mm and heaves (radiation alone damps heave to
# 0.17 a cycle).  A 2 m tank, 0.4 m of water, 0.5 m sponges at both ends.  `taichi-mps check` prints the
# potential-flow natural periods and radiation-only decays (boundary elements of the wetted contour);
# `taichi-mps analyze` the measured ones beside them (docs/journal/floating-bodies.md, Any convex section).
# `check` warns that the wedge starts 6 mm above its floating draft: it heaves as it rolls, which the
# decay analysis allows (heave is free).
name: v_roll_decay
physics: {gravity: 9.81, density: 1000.0, viscosity: 1.0e-6}
discretisation: {spacing: 0.005}
solver: {preconditioner: multigrid, tolerance: 1.0e-8}
time: {dt: 0.0005, end: 4.0}
tank: {length: 2.0, height: 0.8}
water: {depth: 0.4}
sponges:
  - {side: left, length: 0.5, strength: 10.0}
  - {side: right, length: 0.5, strength: 10.0}
bodies:
  - name: vee
    shape: polygon
    vertices: [[-0.15, 0.05], [0.15, 0.05], [0.0, -0.1]]
    center: [1.0, 0.4]
    density: 500.0
    initial_roll_deg: 10.0
    free: [heave, roll]
output: {interval: 0.01, frames: {interval: 0.04, width: 1280}, checkpoint_interval: 1.0}
