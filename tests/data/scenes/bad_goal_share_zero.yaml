# expect: 3: planner.goal_share: must lie in (0, 1] (a share of the goal tolerance), found 0
name: bad
planner: {goal_share: 0}
palm:
  - [[-0.085, -0.03], [0.085, -0.03], [0.085, 0.0], [-0.085, 0.0]]
fingers:
  left:
    joint: [-0.10, 0.0]
    link: [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]
    mass: 0.12
    angle: 1.1
    limits: [-0.3, 2.8]
    torque_limit: 7.0
object:
  polygon: [[-0.03, -0.02], [0.03, -0.02], [0.03, 0.02], [-0.03, 0.02]]
  mass: 0.353
  pose: [0.0, 0.02, 0.0]
goal:
  pose: [0.02, 0.05, 1.05]
friction:
  bounds: [0.0, 0.1]
  nominal: 0.0
trajectory: { tau_margin: 2.0, tau_caging: 0.5, segment_time: 0.5, dt: 0.001 }
plant: { dt: 0.001, kp: 60.0, kd: 1.5 }
