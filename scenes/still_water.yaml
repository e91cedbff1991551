# A tank at rest: 0.8 m long, 0.4 m of water.  The first test of any MPS: it must stay still.
name: still_water
discretisation: {spacing: 0.01}
time: {dt: 0.001, end: 10.0}
tank: {length: 0.8, height: 0.6}
water: {depth: 0.4}
gauges:
  - {name: eta_mid, type: elevation, x: 0.4}
  - {name: eta_wall, type: elevation, x: 0.01}
  - {name: p_bottom, type: pressure, point: [0.4, 0.01], radius: 0.02}
output: {interval: 0.01}
