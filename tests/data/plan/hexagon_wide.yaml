# The shipped regular hexagon (side 5 cm, 335 g) stretched by 5 % along x. wham-planner solves it; the regular one it cannot (its links end up flush on two edges at 24 deg).
name: hexagon-wide
gravity: 9.81
tilt_deg: 15
palm:
  - [[-0.085, -0.03], [0.085, -0.03], [0.085, 0.0], [-0.085, 0.0]]
fingers:
  left:
    joint: [-0.1, 0.0]
    link: [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]
    mass: 0.12
    angle: 0.9181478088317568
    limits: [0.45, 2.6]
    torque_limit: 7.0
  right:
    joint: [0.1, 0.0]
    link: [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]
    mass: 0.12
    angle: 2.223444844758036
    limits: [0.541592653589793, 2.691592653589793]
    torque_limit: 7.0
object:
  polygon: [[-0.026250, -0.043301], [0.026250, -0.043301], [0.052500, 0.000000], [0.026250, 0.043301], [-0.026250, 0.043301], [-0.052500, -0.000000]]
  mass: 0.335
  pose: [0.000000, 0.043301, 0.0]
goal:
  pose: [-0.039670, 0.044895, 1.025815]
  tolerance: [0.01, 0.01, 0.05]
friction:
  bounds: [0.0, 0.1]
  nominal: 0.0
statics: { f_min: 0.001 }
planner: { seed: 1, max_iterations: 500, joint_speed: 0.5 }
trajectory: { tau_margin: 2.0, tau_caging: 0.5, segment_time: 0.5, dt: 0.001 }
plant: { dt: 0.001, kp: 60.0, kd: 1.5 }
