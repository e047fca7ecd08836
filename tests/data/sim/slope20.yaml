# A 6 x 4 cm box of 0.2 kg on a palm sloped by 20 degrees, no fingers.
# The slope's top edge runs through the origin along (cos 20deg, sin 20deg);
# the box is turned by 20 degrees and rests on it with its centroid 2 cm
# above the slope at the origin. tan(20 deg) = 0.36397.
name: slope-20deg
gravity: 9.81
tilt_deg: 0
palm:
  - [[-1.879385241572, -0.9], [0.281907786236, -0.9], [0.281907786236, 0.102606042998], [-1.879385241572, -0.684040286651]]
object:
  polygon: [[-0.03, -0.02], [0.03, -0.02], [0.03, 0.02], [-0.03, 0.02]]
  mass: 0.2
  pose: [-0.006840402867, 0.018793852416, 0.349065850399]
goal:
  pose: [-0.006840402867, 0.018793852416, 0.349065850399]
friction:
  bounds: [0.1, 0.5]
  nominal: 0.2
plant: { dt: 0.001, kp: 60.0, kd: 1.5 }
