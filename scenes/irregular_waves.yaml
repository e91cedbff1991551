# An irregular sea: a JONSWAP spectrum (H_m0 = 0.05 m, T_p = 1.2 s, gamma = 3.3) from a piston in 0.5 m of
# water, 128 components over 0.5-2.5 times the peak frequency with random phases from seed 1 (the random-
# phase method; wavemaker.IrregularMotion). The motion repeats every 64 T_p (76.8 s). A 1:2 beach from
# 5.0 m with a 2.0 m sponge (about a peak wavelength, L_p = 2.04 m) takes the waves out. analyze compares
# each gauge with linear theory's superposition of the same components at the gauge (H_m0, T_p, T_m01,
# the Welch spectrum and the wave-by-wave correlation) and with the target spectrum: spectra.csv,
# spectra.png, gauges_theory.png. The gauges at 1.0 and 1.5 m, a quarter of L_p apart, split the incident
# and reflected seas (Goda-Suzuki frequency by frequency; 94 % of the target's variance lies where they do).
name: irregular_waves
physics: {gravity: 9.81, density: 1000.0, viscosity: 1.0e-6}
discretisation: {spacing: 0.01}
solver: {preconditioner: multigrid, tolerance: 1.0e-8}
time: {dt: 0.001, end: 40.0}
tank: {length: 6.0, height: 1.0}
water: {depth: 0.5}
wavemaker: {type: piston, wave: irregular, period: 1.2, height: 0.05, gamma: 3.3, components: 128,
            band: [0.5, 2.5], seed: 1, ramp_periods: 2.0}
beach: {start: 5.0, slope: 0.5}
sponges: [{side: right, length: 2.0, strength: 10.0}]
gauges:
  - {name: g100, type: elevation, x: 1.0}
  - {name: g150, type: elevation, x: 1.5}
  - {name: g200, type: elevation, x: 2.0}
  - {name: g300, type: elevation, x: 3.0}
output: {interval: 0.02, frames: {interval: 0.1, width: 1280}, checkpoint_interval: 5.0}
