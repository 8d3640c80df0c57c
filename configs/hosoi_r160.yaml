# Hosoi & Tanifuji's case (2012): a narrow-gauge express car on the R = 160 m
# curve (cant 65 mm) at 40 km/h, wind from the outer side (it pushes inwards, like the cant
# excess at this speed), ramped over 20 s before the curve. For `crosswind safe-speed` and
# `crosswind cwc` (critical wind at 25 and 40 km/h). The design space brackets this car's
# assumed values (benchmark = the vehicle file).
extends: quick.yaml
name: hosoi-r160
description: >
  JR narrow-gauge express car on Hosoi & Tanifuji's R 160 m curve at 40 km/h, 30 m/s wind from
  the outer side (coefficients at 60 deg from the paper, shape ASSUMED), smooth track.
scenario:
  vehicle: vehicles/jr_narrow_gauge_express.yaml
  track: tracks/curve_r160_narrow.yaml
  wind: loads/jr_express_aero_hosoi.yaml
  speed: 40 km/h
  solver:
    end_time: 40 s
design_space:
  c1:    {unit: kN*s/m,  min: 20,     max: 60,     benchmark: 39.2}
  alpha: {unit: "-",     min: 0.5,    max: 2,      benchmark: 1}
  k0x:   {unit: N/m,     min: 5.0e7,  max: 2.0e8,  benchmark: 1.0e8}
  k0y:   {unit: N/m,     min: 5.0e7,  max: 2.0e8,  benchmark: 1.0e8}
  k0z:   {unit: N/m,     min: 5.0e7,  max: 2.0e8,  benchmark: 1.0e8}
  k1x:   {unit: N/m,     min: 5.0e6,  max: 2.0e7,  benchmark: 1.0e7}
  k1y:   {unit: N/m,     min: 2.5e6,  max: 1.0e7,  benchmark: 5.0e6}
  k1z:   {unit: N/m,     min: 5.0e5,  max: 2.0e6,  benchmark: 1.0e6}
  k4:    {unit: N*m/rad, min: 2.5e5,  max: 1.0e6,  benchmark: 5.0e5}
