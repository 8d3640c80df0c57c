name: high-speed curve R 7000 m, cant 175 mm, TB/T 3352 irregularity, UIC60 1:40
source: >
  Curve after Jia, Jin, Chen, Yang (2023): straight - clothoid - circle
  (200 m) - clothoid - straight, R = 7000 m, cant 175 mm = the balance cant for 350 km/h with
  S = 1500 mm. ASSUMPTION: transitions 590 m, the upper end of the paper's 100-590 m range (the
  paper ties each length to radius and speed without printing the table); 50 m of straight first,
  so the irregularity has faded in and the wind ramp is done before the curve at 350 km/h.
  Rail, contact and irregularity as straight_tbt3352.yaml.
rail_profile: ../profiles/MBench_UIC60_v3.prr
track_gauge: 1435 mm
friction: 0.3
young_modulus: 210 GPa
poisson_ratio: 0.28
rail_crown_radius: 300 mm
contact_damping: 1e5 N*s/m
fade_in_length: 50 m
irregularity:
  kind: spectrum
  spectrum: tbt3352
  seed: 2024
  wavelength_min: 2 m
  wavelength_max: 200 m
layout:
  kind: curve
  direction: left
  radius: 7000 m
  approach: 50 m
  transition_in: 590 m
  circle: 200 m
  transition_out: 590 m
  cant: 175 mm
  cant_base: 1500 mm
