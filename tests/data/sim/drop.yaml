# A 6 x 4 cm box of 0.2 kg held 5 cm above a level palm (top at y = 0), no fingers.
name: drop-box
gravity: 9.81
tilt_deg: 15
palm:
  - [[-0.3, -0.03], [0.3, -0.03], [0.3, 0.0], [-0.3, 0.0]]
object:
  polygon: [[-0.03, -0.02], [0.03, -0.02], [0.03, 0.02], [-0.03, 0.02]]
  mass: 0.2
  pose: [0.0, 0.07, 0.0]
goal:
  pose: [0.0, 0.02, 0.0]
friction:
  bounds: [0.2, 0.4]
  nominal: 0.3
