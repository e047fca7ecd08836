# A regular pentagon of 250 g (circumradius 6 cm) turned by one edge, on the
# hand of paper_hexagon.yaml. The size and placement were chosen by executing
# Phase 2 in the plant (README, "Scenes"): seeds 1-12 all give a verified
# trajectory that reaches the goal at every mu of the bounds.
name: pentagon
gravity: 9.81            # m/s^2
tilt_deg: 15             # support plane tilted 15 deg from vertical: in-plane g = 9.81 cos 15
palm:                    # fixed palm, CCW, 0.15 m wide, its top 6.5 mm below the joint axes
  - [[-0.075, -0.0365], [0.075, -0.0365], [0.075, -0.0065], [-0.075, -0.0065]]
fingers:
  left:
    joint: [-0.10, 0.0]
    link: [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]   # 0.15 m link
    mass: 0.12
    angle: 0.8061173183669728   # lower face of the link on object vertex 4
    limits: [0.45, 2.6]
    torque_limit: 7.0
  right:
    joint: [0.10, 0.0]
    link: [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]
    mass: 0.12
    angle: 1.7868143127664566   # upper face of the link on object vertex 2
    limits: [0.541592653589793, 2.691592653589793]
    torque_limit: 7.0
object:
  # written about its centroid (to 1e-6 m); edge 0 (vertex 0 to 1) rests on
  # the palm, 2.35 cm right of the middle
  polygon: [[-0.035267, -0.048541], [0.035267, -0.048541], [0.057063, 0.018541], [0.000000, 0.060000], [-0.057063, 0.018541]]
  mass: 0.25
  pose: [0.023500, 0.042041, 0.0]
goal:
  # turned by 72 deg counter-clockwise about vertex 0, which has slid 4 mm
  # to the right: the object rests on its last edge
  pose: [-0.043034, 0.042041, 1.256641]
  tolerance: [0.01, 0.01, 0.05]
friction:
  bounds: [0.0, 0.1]
  nominal: 0.0
statics: { f_min: 0.001 }
planner: { seed: 1, max_iterations: 500, joint_speed: 0.5, goal_share: 0.5 }
trajectory: { tau_margin: 2.0, tau_caging: 0.5, segment_time: 0.5, dt: 0.001 }
plant: { dt: 0.001, kp: 60.0, kd: 1.5 }
