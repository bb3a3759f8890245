# The paper's one-at-a-time studies with its own discretisation (dt = 5 ms, one element
# per bay) and the linear contact spring, plus a wavelength x speed grid for the
# critical speeds. Every run takes ~10 ms.
study: paper
model: vehicle_track
fixed:
  discretisation: paper
  contact: linear
  params: {}
base: {depth_mm: 0.5, wavelength_m: 0.2, axle_load_t: 14.875, speed_kmh: 100.0}
outputs: [rail_disp_max_mm, rail_disp_mid_max_mm, contact_force_max_kN, dynamic_factor, carbody_acc_max_ms2]
designs:
  oat:
    levels:
      depth_mm: [0.0, 0.5, 1.0]
      wavelength_m: [0.2, 1.0]
      axle_load_t: [10.0, 12.0, 14.0, 14.875, 16.0, 18.0, 20.0, 22.0]
      speed_kmh: [50.0, 100.0, 150.0, 200.0]
  grid:
    factors:
      wavelength_m: [0.2, 0.4, 0.6, 0.8, 1.0]
      speed_kmh: [20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0, 110.0, 120.0,
                  130.0, 140.0, 150.0, 160.0, 170.0, 180.0, 190.0, 200.0, 220.0, 240.0,
                  260.0, 280.0, 300.0, 320.0, 340.0, 360.0, 380.0, 400.0]
histories:
  - {name: smooth_0.2m, depth_mm: 0.0, wavelength_m: 0.2, axle_load_t: 14.875, speed_kmh: 100.0}
  - {name: corrugated_0.2m, depth_mm: 0.5, wavelength_m: 0.2, axle_load_t: 14.875, speed_kmh: 100.0}
  - {name: corrugated_1m, depth_mm: 0.5, wavelength_m: 1.0, axle_load_t: 14.875, speed_kmh: 100.0}
shard_size: 50
