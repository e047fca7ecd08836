# The first design of the paper's second experiment: a regular hexagon of
# 335 g (circumradius 5 cm) on the first design's hand (a palm 17 cm wide
# level with the joints). Phase 1 finds no path on it: the turn about
# vertex 0 stops at 0.4234 rad (24.3 deg), where the equilibrium at mu* turns
# singular (the torque needed grows without bound, 7 N m or 100 N m alike),
# short of the 30 deg at which the centre of gravity crosses the pivot and
# caging could take over; other sizes and placements on this hand fare the
# same (tests/test_plan.c, regular_hexagon_is_blocked; README). Its hand is
# the one the generated scenes of tests/test_plan.c are placed on.
name: regular-hexagon-level-palm
gravity: 9.81            # m/s^2
tilt_deg: 15             # support plane tilted 15 deg from vertical: in-plane g = 9.81 cos 15
palm:                    # fixed palm, CCW, narrower than the 0.20 m joint spacing
  - [[-0.085, -0.03], [0.085, -0.03], [0.085, 0.0], [-0.085, 0.0]]
fingers:
  left:
    joint: [-0.10, 0.0]
    link: [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]   # 0.15 m link
    mass: 0.12
    angle: 0.909465311832310   # lower face of the link on object vertex 4
    limits: [0.45, 2.6]
    torque_limit: 7.0
  right:
    joint: [0.10, 0.0]
    link: [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]
    mass: 0.12
    angle: 2.232127341757483   # upper face of the link on object vertex 3
    limits: [0.541592653589793, 2.691592653589793]
    torque_limit: 7.0
object:
  # written about its centroid (to 1e-6 m); edge 0 (vertex 0 to 1) rests on the palm
  polygon: [[-0.025000, -0.043301], [0.025000, -0.043301], [0.050000, -0.000000], [0.025000, 0.043301], [-0.025000, 0.043301], [-0.050000, 0.000000]]
  mass: 0.335
  pose: [0.000000, 0.043301, 0.0]
goal:
  # turned by 60.0 deg counter-clockwise about vertex 0, which has slid
  # 1 cm to the right: the object rests on its last edge
  pose: [-0.040000, 0.043301, 1.047195]
  tolerance: [0.01, 0.01, 0.05]
friction:
  bounds: [0.0, 0.1]
  nominal: 0.0
statics: { f_min: 0.001 }
planner: { seed: 1, max_iterations: 500, joint_speed: 0.5 }
trajectory: { tau_margin: 2.0, tau_caging: 0.5, segment_time: 0.5, dt: 0.001 }
plant: { dt: 0.001, kp: 60.0, kd: 1.5 }
