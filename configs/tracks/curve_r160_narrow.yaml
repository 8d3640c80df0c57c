name: narrow-gauge curve R 160 m, cant 65 mm (Hosoi & Tanifuji), smooth
source: >
  Hosoi & Tanifuji (2012): R = 160 m, transition curves 65 m, circular
  curve 100 m, cant 65 mm, gauge 1067 mm; their loads are ramped over 20 s before the curve,
  so 230 m of straight come first (20 s at 40 km/h). No irregularity (the paper's quasi-static
  overturning check). ASSUMPTION: 1130 mm between rail centres for the cant angle; UIC60 1:40
  rail and steel/friction data as straight_tbt3352.yaml (JR uses 50N rail).
rail_profile: ../profiles/MBench_UIC60_v3.prr
track_gauge: 1067 mm
friction: 0.3
young_modulus: 210 GPa
poisson_ratio: 0.28
rail_crown_radius: 300 mm
contact_damping: 1e5 N*s/m
irregularity: {kind: none}
layout:
  kind: curve
  direction: left
  radius: 160 m
  approach: 230 m
  transition_in: 65 m
  circle: 100 m
  transition_out: 65 m
  cant: 65 mm
  cant_base: 1130 mm
