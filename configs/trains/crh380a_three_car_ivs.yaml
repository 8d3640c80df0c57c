# Three cars of a CRH380A-type set (head, middle, tail), every car the head car's vehicle file with
# its own CFD loads from the paper's table; neighbouring car bodies joined by inter-vehicle
# suspension. Every coupling value below is an ASSUMPTION (no public source for these couplers was
# found); each says what it stands on.
cars:
  - {name: head, wind: ../loads/paper_head_car_15ms.yaml}
  - {name: middle, wind: ../loads/paper_middle_car_15ms.yaml}
  - {name: tail, wind: ../loads/paper_tail_car_15ms.yaml}
couplings:
  # centre_distance: half the head car's 26.5 m plus half the intermediate car's 25.0 m (CRH380A
  #   car lengths as published by the manufacturer); height: coupler height 1.0 m above rail
  #   (ASSUMPTION, the usual coupler height of EMUs);
  # coupler: an elastomer draft gear, free inside +-2 mm, then 20 MN/m (ASSUMPTION, order of
  #   EMU draft gears; Jia et al. 2023 use a measured curve with backlash and hysteresis they do
  #   not print, so the buffer stays elastic here: unloading_ratio 1, the default; give e.g. 0.4
  #   for a friction draft gear's hysteresis); dampers: two longitudinal inter-car dampers of 200 kN*s/m each, 0.6 m either
  #   side of the centre line, at the coupler height (ASSUMPTION; real ones sit higher on the
  #   car-body ends); lateral and vertical stiffness of the coupling point 0 (the coupler bar is
  #   pinned; windshield neglected).
  - {kind: ivs, centre_distance: 25.75 m, height: 1.0 m, coupler_stiffness: 20 MN/m, backlash: 2 mm,
     damper: 200 kN*s/m, damper_half_span: 0.6 m}
  - {kind: ivs, centre_distance: 25.75 m, height: 1.0 m, coupler_stiffness: 20 MN/m, backlash: 2 mm,
     damper: 200 kN*s/m, damper_half_span: 0.6 m}
