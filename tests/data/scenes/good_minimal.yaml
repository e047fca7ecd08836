# Only the required keys: everything else takes its default.
name: minimal
palm:
  - [[-0.1, -0.02], [0.1, -0.02], [0.1, 0.0], [-0.1, 0.0]]
object:
  polygon: [[-0.04, -0.025], [0.04, -0.025], [0.04, 0.025], [-0.04, 0.025]]
  mass: 0.2
  pose: [0.0, 0.025, 0.0]
goal:
  pose: [0.01, 0.04, 1.5707963267948966]
friction:
  bounds: [0.0, 0.3]
