# paper_severe_turbulent.yaml at a 10 m/s mean wind, below the vehicle's limits in turbulent wind
# (at 15 m/s every design breaks them): does a design chosen in gusts then gain what the steady
# study's design gained in steady wind? The wind file's other fields (EN 1991-1-4 terrain II at
# 4 m: intensity 0.23, length scale 39 m, Annex B's spectrum; the ASSUMED coefficient table) stay
# as loads/crh380a_aero_turbulent.yaml gives them: the mapping below changes that file key by key.
extends: paper_severe_turbulent.yaml
name: paper-severe-turbulent-10
description: >
  The raced robust study on the paper-severity track (CRH380A head car, 350 km/h) in turbulent
  crosswind of 10 m/s mean (intensity 0.23, length scale 39 m), each realisation a track and a
  gust field, verified on ten unseen track and wind seeds.
scenario:
  wind:
    history:
      mean_speed: 10 m/s
