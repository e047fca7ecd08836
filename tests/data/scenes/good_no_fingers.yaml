# A box on a palm, no fingers at all.
name: no-fingers
tilt: 0.2617993877991494   # radians: 15 degrees
palm:
  - [[-0.1, -0.02], [0.1, -0.02], [0.1, 0.0], [-0.1, 0.0]]
object:
  polygon: [[0.0, 0.0], [0.05, 0.0], [0.025, 0.04]]
  mass: 0.1
  pose: [0.0, 0.001, 0.0]
goal:
  pose: [0.02, 0.001, 0.0]
  tolerance: [0.01, 0.01, 0.1]
friction: { bounds: [0.1, 0.1] }
