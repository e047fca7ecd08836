# Every key of a scene file, two fingers. The object is a 0.06 m x 0.04 m
# box written in a frame at its lower-left corner, resting on the palm top
# (y = 0); both fingers lean away from it.
name: full-box
gravity: 9.80          # m/s^2
tilt_deg: 15           # in-plane gravity 9.80 * cos(15 deg)
palm:
  - [[-0.085, -0.03], [0.085, -0.03], [0.085, 0.0], [-0.085, 0.0]]
  - [[-0.085, -0.06], [0.085, -0.06], [0.085, -0.03], [-0.085, -0.03]]
fingers:
  left:
    joint: [-0.10, 0.0]
    link:
      [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]
    mass: 0.12
    inertia: 0.0009
    angle: 1.1
    limits: [-0.3, 2.8]
    torque_limit: 7.0
  right:
    joint: [0.10, 0.0]
    link: [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]
    mass: 0.10           # inertia from the polygon
    angle_deg: 117
    limits_deg: [20, 197]
    torque_limit: 6.5
object:
  polygon:
    - [0.0, 0.0]
    - [0.06, 0.0]
    - [0.06, 0.04]
    - [0.0, 0.04]
  mass: 0.353
  pose: [-0.03, 0.0, 0.0]
  inertia: 0.00021
goal:
  pose: [0.05, 0.06, 1.5707963267948966]
  tolerance: [0.005, 0.006, 0.04]
friction:
  bounds: [0.02, 0.1]
  nominal: 0.05
statics: { f_min: 0.002 }
planner: { seed: 42, max_iterations: 300, joint_speed: 0.4, goal_share: 0.75 }
trajectory: { tau_margin: 1.5, tau_caging: 0.4, segment_time: 0.6, dt: 0.002 }
plant:
  dt: 0.0005
  kp: 50.0
  kd: 1.2
