# Your first scene (README): a 6 m wave tank, 0.5 m of water, a piston making T = 1.2 s, H = 0.1 m waves
# (5 spacings high at dp = 0.02), a 1:2 beach under a 2 m sponge, two gauges 0.3 m apart for the reflection.
# About a minute on 2 cores. Measured (taichi-mps analyze after a run): H = 0.095 / 0.091 m, T = 1.20 s,
# phase -0.006 / -0.011 T against linear theory, reflection 0.037.
name: first_tank
discretisation: {spacing: 0.02}
time: {dt: 0.002, end: 12.0}
tank: {length: 6.0, height: 0.8}
water: {depth: 0.5}
solver: {preconditioner: multigrid}
wavemaker: {type: piston, period: 1.2, height: 0.1}
beach: {start: 4.0, slope: 0.5}
sponges: [{side: right, length: 2.0, strength: 10.0}]
gauges:
  - {name: g1, type: elevation, x: 1.2}
  - {name: g2, type: elevation, x: 1.5}
