# Not a paper case: a dam break onto a wet bed that carries a floating box, which the bore strikes and
# throws against the far wall (README, "A dam break onto a wet bed").  A 0.3 m x 0.4 m column released
# onto a 0.1 m bed; the 0.2 m x 0.06 m box, density 500, floats at its draft of 0.03 m 1.0 m from the
# left wall, free in surge, heave and roll.  The tank is 1.2 m tall: at 0.6 m the splash off the far
# wall goes over it (the run stops with that diagnosis).  dp = 0.01 with an adaptive step: 3 s in about
# 3,700 steps.  `taichi-mps analyze` gives each motion's extremes and motion_box.png.
name: bore_on_box
discretisation: {spacing: 0.01}
time: {dt: 0.001, end: 3.0, adaptive: true}
tank: {length: 1.6, height: 1.2}
water:
  blocks: [{x: [0.0, 0.3], y: [0.0, 0.4]}, {x: [0.3, 1.6], y: [0.0, 0.1]}]
bodies:
  - name: box
    size: [0.2, 0.06]
    center: [1.0, 0.1]
    density: 500.0
    free: [surge, heave, roll]
gauges:
  - {name: front, type: front, level: 0.12}        # the bore's leading edge above the bed (a floor band would read the far wall)
  - {name: h_far, type: column_height, x: 1.55}
output: {interval: 0.01, frames: {interval: 0.02, width: 960}}
