# The paper's first experiment: an asymmetric hexagon of 353 g turned onto another edge.
# The paper gives the hand (two 15 cm fingers, joints 20 cm apart, 7 N m),
# the tilt, the friction bounds, the mass and Phase 2's torques; the palm's
# and the object's dimensions are this scene's (the paper shows them only in
# photographs). They were chosen among designs of the same kind (palm width
# and height, object size and shape, placement) by executing Phase 2 in the
# plant: with these, the trajectory of seed 1 uses all three modes and
# reaches the goal for mu = 0, 0.025, ..., 0.1 and 20 per-contact draws
# (README, "Scenes"; the first design, which cannot, is
# tests/data/traj/hexagon_far_slide.yaml).
name: paper-hexagon
gravity: 9.81            # m/s^2
tilt_deg: 15             # support plane tilted 15 deg from vertical: in-plane g = 9.81 cos 15
palm:                    # fixed palm, CCW, 0.15 m wide, its top 6.5 mm below the joint axes
  - [[-0.075, -0.0365], [0.075, -0.0365], [0.075, -0.0065], [-0.075, -0.0065]]
fingers:
  left:
    joint: [-0.10, 0.0]
    link: [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]   # 0.15 m link
    mass: 0.12
    angle: 0.9445620090302899   # lower face of the link on object vertex 4
    limits: [0.45, 2.6]
    torque_limit: 7.0
  right:
    joint: [0.10, 0.0]
    link: [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]
    mass: 0.12
    angle: 1.3393897563749217   # upper face of the link on object vertex 2
    limits: [0.541592653589793, 2.691592653589793]
    torque_limit: 7.0
object:
  # 0.164 m wide, 0.105 m tall, written about its centroid (to 1e-6 m);
  # edge 0 (vertex 0 to 1) rests on the palm, 2.27 cm right of the middle
  polygon: [[-0.044162, -0.048508], [0.055532, -0.048508], [0.082455, 0.006031], [0.020590, 0.056020], [-0.051628, 0.046007], [-0.081598, 0.000605]]
  mass: 0.353
  pose: [0.022700, 0.042008, 0.0]
goal:
  # turned by 52.7 deg counter-clockwise about vertex 0, which has slid
  # 4.4 mm to the right: the object rests on its last edge
  pose: [-0.028869, 0.058028, 0.919506]
  tolerance: [0.01, 0.01, 0.05]
friction:
  bounds: [0.0, 0.1]
  nominal: 0.0
statics: { f_min: 0.001 }
# the plan ends within half the goal tolerance, leaving the executed run the other half
planner: { seed: 1, max_iterations: 500, joint_speed: 0.5, goal_share: 0.5 }
trajectory: { tau_margin: 2.0, tau_caging: 0.5, segment_time: 0.5, dt: 0.001 }
plant: { dt: 0.001, kp: 60.0, kd: 1.5 }
