# The first design of the paper scene (an asymmetric hexagon of 353 g, 11 cm
# wide, on a palm 17 cm wide level with the joints), kept as the case whose
# plan Phase 2 cannot execute: its path slides the object 5.8 cm right, off
# the palm's corner, and tips it about its left palm vertex while its lower
# right edge climbs the right link near the joint. That tipping is
# quasi-static at mu* = 0 only for an ideal velocity finger (it needs about
# 14 N m of the left finger, twice its limit); in the plant no tau_dyn makes
# it happen at every mu (tests/test_traj.c).
name: hexagon-far-slide
gravity: 9.81            # m/s^2
tilt_deg: 15             # support plane tilted 15 deg from vertical: in-plane g = 9.81 cos 15
palm:                    # fixed palm, CCW, narrower than the 0.20 m joint spacing
  - [[-0.085, -0.03], [0.085, -0.03], [0.085, 0.0], [-0.085, 0.0]]
fingers:
  left:
    joint: [-0.10, 0.0]
    link: [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]   # 0.15 m link
    mass: 0.12
    angle: 0.846044485190747   # lower face of the link on object vertex 4
    limits: [0.45, 2.6]
    torque_limit: 7.0
  right:
    joint: [0.10, 0.0]
    link: [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]
    mass: 0.12
    angle: 2.299595734280517   # upper face of the link on object vertex 3
    limits: [0.541592653589793, 2.691592653589793]
    torque_limit: 7.0
object:
  # written about its centroid (to 1e-6 m); edge 0 (vertex 0 to 1) rests on the palm
  polygon: [[-0.039617, -0.034624], [0.035383, -0.034624], [0.055383, 0.000376], [0.025383, 0.040376], [-0.029617, 0.035376], [-0.054617, -0.004624]]
  mass: 0.353
  pose: [-0.000383, 0.034624, 0.0]
goal:
  # turned by 63.4 deg counter-clockwise about vertex 0, which has slid
  # 1 cm to the right: the object rests on its last edge
  pose: [-0.043251, 0.050919, 1.107149]
  tolerance: [0.01, 0.01, 0.05]
friction:
  bounds: [0.0, 0.1]
  nominal: 0.0
statics: { f_min: 0.001 }
planner: { seed: 1, max_iterations: 500, joint_speed: 0.5 }
trajectory: { tau_margin: 2.0, tau_caging: 0.5, segment_time: 0.5, dt: 0.001 }
plant: { dt: 0.001, kp: 60.0, kd: 1.5 }
