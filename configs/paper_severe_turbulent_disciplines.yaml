# paper_severe_disciplines.yaml with its crosswind case in turbulent wind of a 10 m/s mean (EN
# 1991-1-4 terrain II at 4 m: intensity 0.23, length scale 39 m, Annex B's spectrum; the ASSUMED
# coefficient table of loads/crh380a_aero_turbulent.yaml, anchored on the paper's CFD loads at
# 350 km/h + 15 m/s). A design chosen in gusts on crosswind alone runs to the corners of the
# design space and hunts at 385 km/h (docs/benchmarks.md, "A robust study in turbulent wind"):
# here running stability, ride, curving and gauge are constraints beside the crosswind
# objectives, as in the steady disciplines study. Each realisation seed draws the track and the
# gusts; verification on ten unseen track and wind seeds. The stability, ride and curving cases,
# raced as in the steady study, run on the designs the crosswind case promotes; in gusts those
# include the weak yaw dampers, so the critical speed is measured near its bound. What this study
# found: docs/stability.md.
extends: paper_severe_disciplines.yaml
name: paper-severe-turbulent-disciplines
description: >
  The severe robust study with running stability (385 km/h), ride (350 km/h), curving (R 400 m at
  100 km/h; R 7000 m at 350 km/h) and gauge as constraints, its crosswind case in turbulent wind of
  10 m/s mean (intensity 0.23, length scale 39 m), each realisation a track and a gust field,
  verified on ten unseen track and wind seeds.
scenario:
  wind:
    extends: loads/crh380a_aero_turbulent.yaml
    history: {mean_speed: 10 m/s}
robust:
  sources: [track, wind]
