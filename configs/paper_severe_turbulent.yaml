# paper_severe_adaptive.yaml in turbulent crosswind: does the chosen design change when the gusts
# are random? The same car, track, design space, race and loop; the 15 m/s wind now a turbulent
# field of open terrain (EN 1991-1-4 terrain category II at 4 m: intensity 0.23, length scale
# 39 m, Annex B's spectrum; loads/crh380a_aero_turbulent.yaml), its loads quasi-steady through the
# ASSUMED coefficient table, which is anchored on the paper's CFD loads at 350 km/h + 15 m/s: at
# the mean wind the loads are the steady study's. Each realisation seed draws the track and the
# gusts (robust.sources); the coefficients stay nominal. Verification: the chosen design and the
# benchmark on ten unseen seeds, i.e. unseen track and unseen gusts.
extends: paper_severe_adaptive.yaml
name: paper-severe-turbulent
description: >
  The raced robust study on the paper-severity track (CRH380A head car, 350 km/h) in turbulent
  crosswind of 15 m/s mean (intensity 0.23, length scale 39 m), each realisation a track and a
  gust field, verified on ten unseen track and wind seeds.
scenario:
  wind: loads/crh380a_aero_turbulent.yaml
robust:
  sources: [track, wind]
