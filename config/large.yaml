# The full-size variance-based study: Sobol' n = 1024 with second-order indices over the
# default ranges = 1024 (2 * 4 + 2) = 10,240 runs in 64 shards of 160 (about 5 min on 2 cores
# at ~50 ms per run, extrapolated from 200 runs: benchmarks/bench_study.py --sample 200).
study: large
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
outputs: [rail_disp_max_mm, contact_force_max_kN, dynamic_factor]
designs:
  sobol: {n: 1024, second_order: true, seed: 20261214}
shard_size: 160
budget: {max_steps: 200000, max_memory_mb: 2000}
