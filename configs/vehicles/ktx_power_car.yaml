name: KTX power car (full vehicle, for comparison with Kim's 2-D model)
source: >
  Masses, car-body roll inertia, heights, lateral spans and suspension stiffnesses from the
  2-D quarter model of Kim, Song & Koo (2021) (stiffnesses in
  kN/mm, see ktx_power_car_2d.yaml for the unit correction), scaled to the full car: car body
  54 960 kg with 4 x 13 246 kg·m² roll inertia (the quarter model carries a quarter of mass and
  inertia), bogie 2420 kg, wheelset 1745 kg. Heights follow the quarter model's chain
  (wheel centre 0.46 m, bogie CG +0.435 m, secondary +0.067 m, body CG +1.093 m above that).
  Anti-yaw damper curve 0 / 0.0026 / 0.01 / 0.02 / 0.3 m/s -> 0 / 11.0 / 11.6 / 12.0 / 19.0 kN
  taken as bilinear (4231 kN·s/m to 0.0026 m/s, then 26.9 kN·s/m).
  ASSUMPTIONS (no public value found): pitch and yaw inertias (box of 20 x 2.9 x 3.5 m for the
  body), bogie and wheelset inertias as the CRH380A file, semi bogie distance 7.0 m, semi
  wheelbase 1.5 m, damper series stiffnesses 10 MN/m, lateral damper, traction rod, anti-roll
  bar (none on the quarter model: a weak 0.1 MN·m/rad) and bump stop as the CRH380A file,
  guide springs acting in parallel with the coil springs vertically.
carbody:
  mass: 54960 kg
  inertia_xx: 52984 kg*m^2
  inertia_yy: 1.89e6 kg*m^2
  inertia_zz: 1.87e6 kg*m^2
  cg_height: 2.055 m
bogie:
  mass: 2420 kg
  inertia_xx: 1945 kg*m^2
  inertia_yy: 1249 kg*m^2
  inertia_zz: 2280 kg*m^2
  cg_height: 0.895 m
wheelset:
  mass: 1745 kg
  inertia_xx: 740 kg*m^2
  inertia_yy: 76 kg*m^2
  inertia_zz: 740 kg*m^2
  cg_height: 0.46 m
geometry:
  wheel_radius: 0.46 m
  semi_wheelbase: 1.5 m
  semi_bogie_distance: 7.0 m
  primary_half_span: 1.0 m
  airspring_half_span: 1.025 m
  yaw_damper_half_span: 1.25 m
  secondary_height: 0.962 m
  lateral_damper_height: 0.9 m
  traction_rod_height: 0.7 m
  yaw_damper_height: 0.8 m
primary:    # per axle box: coil 0.58/0.58/0.75 MN/m, guide spring 20.0/9.0/0.5 -> lateral 9.58, vertical 1.25 MN/m
  k1x: 0.58 MN/m
  k1y: 0.58 MN/m
  k1z: 0.75 MN/m
  k0x: 20.0 MN/m
  k0y: 9.0 MN/m
  k0z: 0.5 MN/m
  c1: 10 kN*s/m
  arm_vertical: parallel
secondary:  # per bogie side = two quarter-model springs (one per wheelset): lateral 2 x 0.51, vertical 2 x 0.74 MN/m
  k2x: 1.02 MN/m
  k2y: 1.02 MN/m
  k2z: 1.48 MN/m
  c2z: 20 kN*s/m
  lateral_damper: {c_low: 58.8 kN*s/m, knee_speed: 0.1 m/s, c_high: 24.6 kN*s/m, series_stiffness: 10 MN/m}
  yaw_damper: {c_low: 4231 kN*s/m, knee_speed: 0.0026 m/s, c_high: 26.9 kN*s/m, series_stiffness: 10 MN/m}
  alpha: 1.0
  k4: 0.1 MN*m/rad
  k5: 7.882 MN/m
  bump_stop:
    gap: 20 mm
    deflection: [26 mm, 32 mm, 38 mm, 44 mm, 48 mm]
    force: [2 kN, 5 kN, 11 kN, 25.5 kN, 49 kN]
wheel:
  profile: ../profiles/MBench_S1002_v3.prw
  flange_back_spacing: 1360 mm
  taping_line_offset: 70 mm
  transverse_radius: inf
