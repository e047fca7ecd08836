# One (right) finger and a palm.
name: one-finger
palm:
  - [[-0.085, -0.03], [0.085, -0.03], [0.085, 0.0], [-0.085, 0.0]]
fingers:
  right:
    joint: [0.10, 0.0]
    link: [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]
    mass: 0.12
    angle: 2.0
    limits: [0.3, 3.4]
    torque_limit: 7.0
object:
  polygon: [[-0.03, -0.02], [0.03, -0.02], [0.03, 0.02], [-0.03, 0.02]]
  mass: 0.3
  pose: [0.0, 0.02, 0.0]
goal:
  pose: [-0.02, 0.02, 0.0]
friction:
  bounds: [0.0, 0.1]
