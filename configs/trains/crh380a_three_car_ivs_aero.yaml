# crh380a_three_car_ivs.yaml with each car's loads as ASSUMED coefficients against yaw angle
# through the paper's CFD point for that car (loads/crh380a_{head,middle,tail}_aero_assumed.yaml),
# so the loads follow the relative wind of any train and wind speed: the train for speed-limit
# searches (crosswind safe-speed, crosswind cwc). Couplings as there (ASSUMPTIONS, see that file).
# Head and tail cars motored, the middle car a trailer, as Jia et al. (2023) model their set
# (only matters with scenario.drive: traction acts on the motored cars' wheelsets).
cars:
  - {name: head, wind: ../loads/crh380a_aero_assumed.yaml}
  - {name: middle, wind: ../loads/crh380a_middle_aero_assumed.yaml, motored: false}
  - {name: tail, wind: ../loads/crh380a_tail_aero_assumed.yaml}
couplings:
  - {kind: ivs, centre_distance: 25.75 m, height: 1.0 m, coupler_stiffness: 20 MN/m, backlash: 2 mm,
     damper: 200 kN*s/m, damper_half_span: 0.6 m}
  - {kind: ivs, centre_distance: 25.75 m, height: 1.0 m, coupler_stiffness: 20 MN/m, backlash: 2 mm,
     damper: 200 kN*s/m, damper_half_span: 0.6 m}
