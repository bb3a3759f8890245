# The study `make slurm-test` runs under SLURM and locally: 24 converged Hertz runs of the
# default model in 4 shards of 6 (about a second of work each), so the test measures the
# scheduler, not the solver.
study: slurm_test
model: vehicle_track
fixed: {discretisation: converged, contact: hertz, params: {}}
parameters:
  depth_mm: {min: 0.05, max: 1.0, distribution: uniform}
  wavelength_m: {min: 0.05, max: 1.0, distribution: loguniform}
  axle_load_t: {min: 10.0, max: 22.0, distribution: uniform}
  speed_kmh: {min: 50.0, max: 200.0, distribution: uniform}
base: {depth_mm: 0.5, wavelength_m: 0.2, axle_load_t: 14.875, speed_kmh: 100.0}
outputs: [rail_disp_max_mm, contact_force_max_kN, dynamic_factor]
designs:
  sobol: {n: 4, second_order: false, seed: 10}
histories: []
shard_size: 6
