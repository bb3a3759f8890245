# The full-size variance-based study, sampled until it answers: Sobol' with second-order
# indices over the default ranges, from n = 256 base samples (2,560 runs), doubled round by
# round (every earlier run from the cache) until the ST ranking of each output resolves
# (no two neighbours' 95 % intervals overlap, or both are within 0.05: tied), at most to
# n = 1024 = 1024 (2 * 4 + 2) = 10,240 runs in shards of 160 (about 10 min on 2 cores at
# ~100 ms per run: benchmarks/bench_study.py --sample 200). The report's rounds figure shows
# the intervals shrinking; its findings say at which n each output resolved, or the n the
# 1/√n trend asks for.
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
  sobol:
    n: 256
    second_order: true
    seed: 20261214
    until: {outputs: [rail_disp_max_mm, contact_force_max_kN, dynamic_factor], rule: ranked,
            width: 0.05, max_n: 1024}
shard_size: 160
budget: {max_steps: 200000, max_memory_mb: 2000}
