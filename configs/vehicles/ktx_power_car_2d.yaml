name: KTX power car, 2-D quarter model (Kim, Song & Koo 2021)
source: >
  Kim, Song, Koo (2021), theoretical derailment under crosswind with frequency, input data
  table of the 2-D quarter model. Aerodynamics: Cy = 0.6,
  side area 70.5 m², rho = 1.275 kg/m³ from the same paper; the quarter model carries a
  quarter of the car's wind force.
  UNIT CORRECTION: the paper prints the stiffnesses in "kg/mm", but the values match kN/mm:
  k1v = 1.25 kN/mm is the sum of the primary coil (0.75 MN/m) and guide spring (0.25 MN/m)
  vertical stiffnesses plus rounding, k2l = 0.51 kN/mm and k2v = 0.74 kN/mm are of the order
  of the secondary coil springs (0.15 / 0.634 MN/m, two per side), while 1.25 kg/mm would be a
  12 kN/m spring carrying a 14 t quarter body (an 11 m static deflection).
quarter_model:
  m0: 1745 kg
  I0: 740 kg*m^2
  m1: 1210 kg
  I1: 972.5 kg*m^2
  m2: 13740 kg
  I2: 13246 kg*m^2
  h0: 0.46 m
  h1u: 0.067 m
  h1l: 0.435 m
  h2: 1.093 m
  e0: 0.7175 m
  e1: 1.0 m
  e2: 1.025 m
  d: 0.295 m
  l: 1.335 m
  k0l: 100 kN/mm
  k0v: 100 kN/mm
  k1l: 9.58 kN/mm
  k1v: 1.25 kN/mm
  k2l: 0.51 kN/mm
  k2v: 0.74 kN/mm
aerodynamics:
  side_force_coefficient: 0.6
  side_area: 70.5 m^2
  air_density: 1.275 kg/m^3
  quarter_share: 0.25
