name: straight ballastless track, TB/T 3352-2014 spectrum scaled to the paper's severity (CALIBRATED)
source: >
  As tracks/straight_tbt3352.yaml (its sources: TB/T 3352-2014 spectrum; UIC60 1:40 rail from the
  Manchester contact benchmark, Apache-2.0; contact damping 1e5 N*s/m ASSUMED), with every
  irregularity channel's amplitude multiplied by 1.233. CALIBRATION of an unknown input: the paper's measured JingJin irregularity is not
  available, so its roughness is unknown; the scale was set so that the benchmark design's raw
  maximum derailment coefficient, averaged over six realisations (seeds 1-6, paper scenario,
  h = 1 ms, free wheel spin: MODEL_VERSION 6), equals the paper's Table 6 value 1.31
  (benchmarks/calibrate_roughness.py; under MODEL_VERSION 5, fixed spin, it was 1.046). Only that
  one number was used; the other Table 6 metrics are compared, not fitted (docs/benchmarks.md,
  "A track as severe as the paper's"). The raw maximum scatters by about 25 % between
  realisations (σ 0.41 at the calibrated scale), so the scale is known only roughly: the mean is
  steep here, 1.23 at scale 1.225 and 1.39 at 1.242, 1.55 at 1.295.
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
  amplitude_scale: 1.233
