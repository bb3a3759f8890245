# Which single-layer track reproduces the paper's reported rail displacements (docs/model.md,
# last section)? Support stiffness, support damping and the (linear) contact stiffness are
# calibrated against the reports whose scenario the paper states; the converged
# discretisation and linear contact (the paper's law). A few minutes on 2 cores.
#
# Targets, and why these: the axle-load series (Fig. 4: 100 km/h, λ 0.2 m, d 0.5 mm) and the
# speed series (Fig. 5: 14 t, λ 0.2 m, d 0.5 mm) state every input; the smooth rail's 2 mm
# (Fig. 2) is a near-static deflection, so its unstated speed hardly matters (100 km/h
# taken) and the vehicle is Table 1's (14.875 t). Left out: "0.5 mm -> 3 mm" and "1 mm ~ 4 mm"
# (Fig. 2 states neither wavelength nor speed; at the λ 0.2 m, 100 km/h of the other figures
# 3 mm also contradicts Fig. 5's 3.8 mm at 14 t), and "λ 0.2 -> 1 m: 40 % less" (a ratio
# under unstated conditions).
study: calibration_paper
model: vehicle_track
fixed:
  discretisation: converged
  contact: linear
  params: {}
base: {depth_mm: 0.5, wavelength_m: 0.2, axle_load_t: 14.875, speed_kmh: 100.0}
outputs: [rail_disp_max_mm]
calibration:
  parameters:
    supports.stiffness_n_per_m: {min: 3.0e+6, max: 1.2e+8, distribution: loguniform}
    supports.damping_n_s_per_m: {min: 2.0e+3, max: 4.0e+5, distribution: loguniform}
    contact.linear_stiffness_n_per_m: {min: 2.0e+8, max: 5.0e+9, distribution: loguniform}
  targets:
    - {name: smooth, depth_mm: 0.0, wavelength_m: 0.2, axle_load_t: 14.875, speed_kmh: 100.0,
       output: rail_disp_max_mm, value: 2.0, note: "Fig. 2, smooth rail; speed not stated"}
    - {name: axle_10t, depth_mm: 0.5, wavelength_m: 0.2, axle_load_t: 10.0, speed_kmh: 100.0,
       output: rail_disp_max_mm, value: 2.4, note: "Fig. 4"}
    - {name: axle_22t, depth_mm: 0.5, wavelength_m: 0.2, axle_load_t: 22.0, speed_kmh: 100.0,
       output: rail_disp_max_mm, value: 3.97, note: "Fig. 4"}
    - {name: speed_50, depth_mm: 0.5, wavelength_m: 0.2, axle_load_t: 14.0, speed_kmh: 50.0,
       output: rail_disp_max_mm, value: 3.1, note: "Fig. 5"}
    - {name: speed_100, depth_mm: 0.5, wavelength_m: 0.2, axle_load_t: 14.0, speed_kmh: 100.0,
       output: rail_disp_max_mm, value: 3.8, note: "Fig. 5"}
    - {name: speed_150, depth_mm: 0.5, wavelength_m: 0.2, axle_load_t: 14.0, speed_kmh: 150.0,
       output: rail_disp_max_mm, value: 4.7, note: "Fig. 5"}
    - {name: speed_200, depth_mm: 0.5, wavelength_m: 0.2, axle_load_t: 14.0, speed_kmh: 200.0,
       output: rail_disp_max_mm, value: 4.6, note: "Fig. 5"}
  samples: 64
  seed: 20261214
  best: 5
  max_evaluations: 40
  # The paper quotes 2-5 mm to 0.1 mm: 2-5 %.
  tolerance_pct: 5
  plausible:
    supports.stiffness_n_per_m:
      min: 6.0e+6
      max: 6.0e+7
      source: >-
        track modulus k_s/a of 10-100 MN/m² at a = 0.6 m, the range of ballasted track
        (e.g. Selig & Li 1994, Transportation Research Record 1470)
    supports.damping_n_s_per_m:
      min: 1.0e+4
      max: 1.5e+5
      source: >-
        per rail seat, about a factor 2 around the pad (7.5e4) and ballast (5.88e4 N·s/m)
        damping of Zhai, Wang & Cai 2009 (Vehicle System Dynamics 47(11))
    contact.linear_stiffness_n_per_m:
      min: 8.0e+8
      max: 1.7e+9
      source: >-
        linearised Hertz 1.5 P0^(1/3)/G at the targets' 10-22 t (1.06e9-1.38e9 N/m, docs/model.md,
        G for a 0.43 m wheel), ±25 % for wheel radius and profile
shard_size: 64
