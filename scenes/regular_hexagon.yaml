# The paper's second experiment: a regular hexagon of 335 g (the paper gives
# only the mass) turned onto another edge, on the hand of paper_hexagon.yaml.
# Its circumradius (8.2 cm), placement and the goal's slide were chosen by
# executing Phase 2 in the plant (README, "Scenes"): seeds 1-12 all give a
# verified trajectory that reaches the goal at every mu of the bounds. The
# design is sensitive: 1 mm further right, or a goal slid 1 mm further,
# leaves 16 of 25 runs on the goal, 2 mm further left no path at all, so its
# numbers are written to the micrometre. A regular hexagon of 5 cm on the
# first design's hand has no path (tests/data/plan/regular_hexagon_level_palm.yaml).
name: regular-hexagon
gravity: 9.81            # m/s^2
tilt_deg: 15             # support plane tilted 15 deg from vertical: in-plane g = 9.81 cos 15
palm:                    # fixed palm, CCW, 0.15 m wide, its top 6.5 mm below the joint axes
  - [[-0.075, -0.0365], [0.075, -0.0365], [0.075, -0.0065], [-0.075, -0.0065]]
fingers:
  left:
    joint: [-0.10, 0.0]
    link: [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]   # 0.15 m link
    mass: 0.12
    angle: 1.1180329579563735   # lower face of the link on object vertex 5
    limits: [0.45, 2.6]
    torque_limit: 7.0
  right:
    joint: [0.10, 0.0]
    link: [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]
    mass: 0.12
    angle: 1.440464655815305    # upper face of the link on object vertex 2
    limits: [0.541592653589793, 2.691592653589793]
    torque_limit: 7.0
object:
  # circumradius 0.082151 m (0.164 m across the corners), written about its
  # centroid (to 1e-6 m); edge 0 (vertex 0 to 1) rests on the palm, 2.03 cm
  # right of the middle
  polygon: [[-0.041076, -0.071145], [0.041076, -0.071145], [0.082151, 0.000000], [0.041076, 0.071145], [-0.041076, 0.071145], [-0.082151, -0.000000]]
  mass: 0.335
  pose: [0.020271, 0.064645, 0.0]
goal:
  # turned by 60 deg counter-clockwise about vertex 0, which has slid
  # 8.5 mm to the right: the object rests on its last edge
  pose: [-0.053338, 0.064645, 1.047204]
  tolerance: [0.01, 0.01, 0.05]
friction:
  bounds: [0.0, 0.1]
  nominal: 0.0
statics: { f_min: 0.001 }
planner: { seed: 1, max_iterations: 500, joint_speed: 0.5, goal_share: 0.5 }
trajectory: { tau_margin: 2.0, tau_caging: 0.5, segment_time: 0.5, dt: 0.001 }
plant: { dt: 0.001, kp: 60.0, kd: 1.5 }
