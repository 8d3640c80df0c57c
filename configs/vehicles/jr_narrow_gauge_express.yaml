# JR narrow-gauge (1067 mm) limited-express car, for the R = 160 m low-speed curve case.
name: JR narrow-gauge express car (Hosoi & Tanifuji data, gaps assumed)
source: >
  Hosoi & Tanifuji (2012) 42-DOF model: bogie frame 2.45 t, wheelset
  1.6 t, wheelbase 2.3 m, bogie centres 14.4 m, axle-spring lateral spacing 1.64 m, air-spring
  spacing 1.93 m, bogie CG 0.50 m, body CG 1.67 m, radii of gyration (roll/pitch/yaw) body
  1.5/6.5/6.0 m, bogie 0.53/0.80/0.78 m, wheelset 0.59/0.25/0.59 m (inertias = m r^2; the body's
  printed radii break the triangle inequality I_yy <= I_xx + I_zz, so its pitch radius is taken
  as sqrt(1.5^2 + 6.0^2) = 6.18 m, the largest consistent value), axle
  damper 39.2 kN*s/m, lateral damper 58.8 kN*s/m, air spring 219 kN/m longitudinal and lateral,
  371 kN/m vertical, 17.5 kN*s/m vertical damping.
  ASSUMPTIONS (values lost in the source or not given): car-body mass 28 t (a ~40 t express car
  less bogies and wheelsets); wheel radius 0.43 m (860 mm wheels); axle springs 1.0 MN/m vertical
  per box with axle-box guidance 10/5 MN/m (x/y) and a stiff arm node; no yaw dampers on this
  low-speed car (a token 1 kN*s/m keeps the element); anti-roll bar 0.5 MN*m/rad; lateral bump
  stop gap 25 mm then stiffening; mounting heights as the CRH380A file; S1002 wheel with a
  990 mm back-to-back spacing (JR narrow-gauge standard) on the UIC60 1:40 rail.
carbody:
  mass: 28000 kg
  inertia_xx: 63000 kg*m^2
  inertia_yy: 1071000 kg*m^2   # radius 6.18 m, see source
  inertia_zz: 1008000 kg*m^2
  cg_height: 1.67 m
bogie:
  mass: 2450 kg
  inertia_xx: 688 kg*m^2
  inertia_yy: 1568 kg*m^2
  inertia_zz: 1491 kg*m^2
  cg_height: 0.50 m
wheelset:
  mass: 1600 kg
  inertia_xx: 557 kg*m^2
  inertia_yy: 100 kg*m^2
  inertia_zz: 557 kg*m^2
  cg_height: 0.43 m
geometry:
  wheel_radius: 0.43 m
  semi_wheelbase: 1.15 m
  semi_bogie_distance: 7.2 m
  primary_half_span: 0.82 m
  airspring_half_span: 0.965 m
  yaw_damper_half_span: 1.2 m       # ASSUMPTION
  secondary_height: 0.85 m          # ASSUMPTION
  lateral_damper_height: 0.70 m     # ASSUMPTION
  traction_rod_height: 0.55 m       # ASSUMPTION
  yaw_damper_height: 0.60 m         # ASSUMPTION
primary:
  k1x: 10 MN/m
  k1y: 5 MN/m
  k1z: 1.0 MN/m
  k0x: 100 MN/m
  k0y: 100 MN/m
  k0z: 100 MN/m
  c1: 39.2 kN*s/m
  arm_vertical: series
secondary:
  k2x: 219 kN/m
  k2y: 219 kN/m
  k2z: 371 kN/m
  c2z: 17.5 kN*s/m
  lateral_damper: {c_low: 58.8 kN*s/m, knee_speed: 0.1 m/s, c_high: 58.8 kN*s/m, series_stiffness: 10 MN/m}
  yaw_damper: {c_low: 1 kN*s/m, knee_speed: 0.1 m/s, c_high: 1 kN*s/m, series_stiffness: 10 MN/m}
  alpha: 1.0
  k4: 0.5 MN*m/rad
  k5: 5 MN/m
  bump_stop:
    gap: 25 mm
    deflection: [30 mm, 35 mm, 40 mm, 45 mm]
    force: [2 kN, 6 kN, 15 kN, 40 kN]
wheel:
  profile: ../profiles/MBench_S1002_v3.prw
  flange_back_spacing: 990 mm
  taping_line_offset: 70 mm
  transverse_radius: inf
