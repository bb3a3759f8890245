# Where the simple track model is enough: the default design space's speed x wavelength
# grid (depth and axle load at base) run with each of the four track models, the
# Euler-Bernoulli or Timoshenko rail on single-layer or two-layer (pad, sleeper,
# ballast) supports. The report's track_models_* figures give each output's relative
# difference from the default model (Euler-Bernoulli, single-layer) over the grid;
# docs/track-models.md describes the options. 140 runs, Hertz contact, converged.
study: track_models
model: vehicle_track
fixed:
  discretisation: converged
  contact: hertz
  params: {}
parameters:
  depth_mm: {min: 0.05, max: 1.0, distribution: uniform}
  wavelength_m: {min: 0.05, max: 1.0, distribution: loguniform}
  axle_load_t: {min: 10.0, max: 22.0, distribution: uniform}
  speed_kmh: {min: 50.0, max: 200.0, distribution: uniform}
base: {depth_mm: 0.5, wavelength_m: 0.2, axle_load_t: 14.875, speed_kmh: 100.0}
outputs: [rail_disp_max_mm, rail_disp_mid_max_mm, contact_force_max_kN, wheel_disp_max_mm]
designs:
  grid:
    factors:
      wavelength_m: [0.05, 0.1, 0.2, 0.5, 1.0]
      speed_kmh: [50.0, 75.0, 100.0, 125.0, 150.0, 175.0, 200.0]
      rail.theory: [euler_bernoulli, timoshenko]
      supports.model: [single, two_layer]
histories: []
shard_size: 20
allow_incomplete_sobol: false
budget: {max_steps: 200000, max_memory_mb: 2000}
