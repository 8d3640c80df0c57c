# CRH380A-type head car, trailer bogies, with the paper's benchmark suspension.
name: CRH380A-type head car (paper benchmark suspension)
source: >
  Masses, inertias, geometry, dampers, traction rod and bump stop: "derived"
  CRH380A-family values from a public repository, derived there from a commercial simulation model
  (plausible CRH2/CRH380A values, not official data).
  Car-body mass 40 750 kg, air springs 150/150/200 kN/m, yaw-damper series spring 35 MN/m and
  the nine design variables at their benchmark values: Zhang et al., "Optimization on the
  Crosswind Stability of Trains Using Neural Network Surrogate Model" (Chinese Journal of Mechanical Engineering).
  ASSUMPTIONS (no public value found): mounting heights of secondary elements; wheelset
  Jz = Jx (no value published); air-spring vertical damping from the same derived data set.
  Axle load: 52 917 kg over four axles, P0 = 129.8 kN (docs/model.md, 'Axle load and the H limit').
carbody:
  mass: 40750 kg
  inertia_xx: 110.2e3 kg*m^2
  inertia_yy: 1666e3 kg*m^2
  inertia_zz: 1572.2e3 kg*m^2
  cg_height: 1.52 m
bogie:
  mass: 2280 kg
  inertia_xx: 1847 kg*m^2
  inertia_yy: 1249 kg*m^2
  inertia_zz: 2280 kg*m^2
  cg_height: 0.51 m
wheelset:
  mass: 1901.8 kg
  inertia_xx: 685 kg*m^2
  inertia_yy: 76 kg*m^2
  inertia_zz: 685 kg*m^2
  cg_height: 0.43 m
geometry:
  wheel_radius: 0.43 m
  semi_wheelbase: 1.25 m
  semi_bogie_distance: 8.75 m
  primary_half_span: 1.0 m
  airspring_half_span: 1.23 m
  yaw_damper_half_span: 1.35 m
  secondary_height: 0.85 m        # ASSUMPTION: air-spring mid-height above rail
  lateral_damper_height: 0.70 m   # ASSUMPTION
  traction_rod_height: 0.55 m     # ASSUMPTION
  yaw_damper_height: 0.60 m       # ASSUMPTION
primary:   # per axle box; the design variables (paper benchmark)
  k1x: 9.198e5 N/m
  k1y: 9.198e5 N/m
  k1z: 9.475e5 N/m
  k0x: 4.6e7 N/m
  k0y: 1.38e7 N/m
  k0z: 4.6e7 N/m
  c1: 10 kN*s/m
secondary:  # per bogie
  k2x: 150 kN/m
  k2y: 150 kN/m
  k2z: 200 kN/m
  c2z: 40 kN*s/m
  lateral_damper: {c_low: 58.8 kN*s/m, knee_speed: 0.1 m/s, c_high: 24.6 kN*s/m, series_stiffness: 17.15 MN/m}
  yaw_damper: {c_low: 2452.5 kN*s/m, knee_speed: 0.004 m/s, c_high: 49.95 kN*s/m, series_stiffness: 35 MN/m}
  alpha: 1.0
  k4: 4.15e6 N*m/rad
  k5: 7.882 MN/m
  bump_stop:
    gap: 20 mm
    deflection: [26 mm, 32 mm, 38 mm, 44 mm, 48 mm]
    force: [2 kN, 5 kN, 11 kN, 25.5 kN, 49 kN]
wheel:
  profile: ../profiles/MBench_S1002_v3.prw   # S1002 (CONTACT examples, Apache-2.0; see profiles/README.md)
  flange_back_spacing: 1360 mm   # S1002 standard; the derived data set lists 1353 mm for CRH380A (LMA wheel)
  taping_line_offset: 70 mm
  transverse_radius: inf          # ASSUMPTION: conical tread for the Hertz ellipse
