# The straight-track characteristic wind curve in turbulent wind: the CRH380A-type head car with the
# ASSUMED coefficient table (read from crh380a_aero_assumed.csv, its loads' uncertainty stated as an
# assumption in loads/crh380a_aero_from_csv.yaml) on TB/T 3352 track, in turbulence for open terrain
# at a car body's height: EN 1991-1-4 terrain category II (z0 = 0.05 m) at z = 4 m gives
# I_v = 1 / ln(z / z0) = 0.23 and, by Annex B (B.2), L = 300 m (z / 200 m)^(0.67 + 0.05 ln z0) = 39 m;
# the along-wind spectrum EN 1991-1-4 Annex B (B.1). Each realisation seed draws the track, the
# gusts and the coefficient factors (crosswind cwc --track-seeds ... --split-band gives each part).
extends: quick.yaml
name: cwc-turbulent
description: >
  CRH380A-type head car on straight TB/T 3352 track in turbulent crosswind (EN 1991-1-4 terrain II
  at 4 m: intensity 0.23, length scale 39 m), assumed coefficients with an assumed uncertainty,
  10 s runs at 2 ms.
scenario:
  wind: loads/crh380a_aero_turbulent.yaml
  solver:
    end_time: 10 s
