# A regular pentagon of circumradius 5 cm (the shipped one has 4.8 cm), 250 g. wham-planner solves it; the shipped one it cannot (the left link lands flush on its top-left edge).
name: pentagon-r050
gravity: 9.81
tilt_deg: 15
palm:
  - [[-0.085, -0.03], [0.085, -0.03], [0.085, 0.0], [-0.085, 0.0]]
fingers:
  left:
    joint: [-0.1, 0.0]
    link: [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]
    mass: 0.12
    angle: 0.8956297726065785
    limits: [0.45, 2.6]
    torque_limit: 7.0
  right:
    joint: [0.1, 0.0]
    link: [[0.0, -0.006], [0.15, -0.006], [0.15, 0.006], [0.0, 0.006]]
    mass: 0.12
    angle: 2.245962880983215
    limits: [0.541592653589793, 2.691592653589793]
    torque_limit: 7.0
object:
  polygon: [[-0.029389, -0.040451], [0.029389, -0.040451], [0.047553, 0.015451], [0.000000, 0.050000], [-0.047553, 0.015451]]
  mass: 0.25
  pose: [0.000000, 0.040451, 0.0]
goal:
  pose: [-0.048778, 0.040451, 1.256632]
  tolerance: [0.01, 0.01, 0.05]
friction:
  bounds: [0.0, 0.1]
  nominal: 0.0
statics: { f_min: 0.001 }
planner: { seed: 1, max_iterations: 500, joint_speed: 0.5 }
trajectory: { tau_margin: 2.0, tau_caging: 0.5, segment_time: 0.5, dt: 0.001 }
plant: { dt: 0.001, kp: 60.0, kd: 1.5 }
