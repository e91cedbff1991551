# Classic dam break (Martin & Moyce 1952 geometry): a column a = 0.1 m wide and 2a high collapsing
# in a tank 4a long.  Non-dimensional front Z = x/a against T = t sqrt(2 g / a).
name: dam_break
discretisation: {spacing: 0.005}
# A fixed step; for a Courant-limited one (docs/performance.md, "Adaptive time step"):
#   --set time.adaptive=true --set time.dt=0.002
time: {dt: 0.0005, end: 0.6}
tank: {length: 0.4, height: 0.6}
water:
  blocks: [{x: [0.0, 0.1], y: [0.0, 0.2]}]
gauges:
  - {name: front, type: front}
  - {name: h_wall, type: column_height, x: 0.0025}
  - {name: p_wall, type: pressure, point: [0.4, 0.01]}      # a sensor on the far wall, 10 mm above the floor
output: {interval: 0.01}
