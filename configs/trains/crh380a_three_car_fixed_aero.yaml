# crh380a_three_car_fixed.yaml (rigid connections) with each car's ASSUMED coefficients against yaw
# angle (loads/crh380a_{head,middle,tail}_aero_assumed.yaml): the fixed-connection train for
# speed-limit searches, to compare with crh380a_three_car_ivs_aero.yaml as Jia et al. (2023) do.
# Head and tail cars motored, the middle car a trailer, as Jia et al. (2023) model their set
# (only matters with scenario.drive: traction acts on the motored cars' wheelsets).
cars:
  - {name: head, wind: ../loads/crh380a_aero_assumed.yaml}
  - {name: middle, wind: ../loads/crh380a_middle_aero_assumed.yaml, motored: false}
  - {name: tail, wind: ../loads/crh380a_tail_aero_assumed.yaml}
couplings:
  - {kind: fixed, centre_distance: 25.75 m, height: 1.0 m}
  - {kind: fixed, centre_distance: 25.75 m, height: 1.0 m}
