name: straight ballastless track, TB/T 3352-2014 irregularity, UIC60 1:40
source: >
  Irregularity spectrum: TB/T 3352-2014 (Chinese ballastless high-speed track), coefficients
  as published in the standard. Rail: UIC60 already canted 1:40 (Manchester contact benchmark,
  CONTACT examples, Apache-2.0). Steel E = 210 GPa, nu = 0.28 (textbook). Friction 0.3 and
  rail crown radius 300 mm (UIC60 head) as in the Manchester benchmark.
  ASSUMPTION: normal contact damping 1e5 N*s/m (order used in the literature).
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
