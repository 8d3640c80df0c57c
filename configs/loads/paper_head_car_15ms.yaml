name: head car, 350 km/h + 15 m/s crosswind (CFD, yaw 8.7 deg)
source: >
  Zhang, Li, Zhang, Piao (Chinese Journal of Mechanical Engineering), steady CFD loads on the head car; drag not applied.
  The paper does not state its axes: loads are applied as printed in axes x forward,
  y to leeward, z up (right-handed moments about the car-body centre of gravity).
side_force: 50744 N
lift_force: 25411 N
roll_moment: 12256 N*m
pitch_moment: -158271 N*m
yaw_moment: -376525 N*m
from_side: right
ramp_time: 2 s
