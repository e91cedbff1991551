# The paper's numerical wave tank (Zhang, Tang & Wan 2016, section 3.2; docs/validation/references.md#wave-maker):
# 5.5 m x 1.5 m, 0.9 m deep, piston on the left, slope beach and sponge on the right, T = 0.8 s,
# H = 0.029 m (L = 1.0 m), dp = 0.004. Beach 1:2 from x = 4.0 m (it meets the right wall 0.75 m up,
# under water); sponge over the last 1.0 m, strength 10 /s. Gauges: 1.05 m (the paper's), and a
# pair a quarter wavelength apart at 2.0 / 2.25 m for the Goda-Suzuki reflection coefficient.
# Run at dp = 0.004 in full on 2026-12-17 (25,000 steps, 4 h 32 min on 2 cores): at 1.05 m H -1.9 %,
# T -0.14 %, phase -0.014 T against linear theory, reflection 0.032 (docs/journal/wave-tank.md).
name: wave_making
physics: {gravity: 9.81, density: 1000.0, viscosity: 1.0e-6}
discretisation: {spacing: 0.004}
solver: {preconditioner: multigrid, tolerance: 1.0e-8}   # Jacobi is the reference; a multigrid step is ~4x cheaper at the paper size
time: {dt: 0.0004, end: 10.0}
tank: {length: 5.5, height: 1.5}
water: {depth: 0.9}
wavemaker: {type: piston, period: 0.8, height: 0.029, ramp_periods: 2.0}   # the paper's rigid paddle: it reflects (absorbing_tank.yaml absorbs)
beach: {start: 4.0, slope: 0.5}
sponges: [{side: right, length: 1.0, strength: 10.0}]
gauges:
  - {name: g105, type: elevation, x: 1.05}
  - {name: g200, type: elevation, x: 2.0}
  - {name: g225, type: elevation, x: 2.25}
output: {interval: 0.01, frames: {interval: 0.04, width: 1280}, checkpoint_interval: 1.0}
