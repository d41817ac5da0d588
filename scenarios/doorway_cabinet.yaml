# Two rooms of 4 x 4 m joined by a 1.3 m doorway that a cabinet the map does
# not have half blocks: 0.8 m stay free beside it, enough for the AmigoBot
# (0.42 m across) with room to spare. The planner's first way runs through
# the doorway's middle; the robot must see the cabinet, stop short of it and
# pass beside it.
name: doorway-cabinet
units: m
map:
  boundary: [[0,0],[4,0],[4,1.35],[4.1,1.35],[4.1,0],[8.1,0],[8.1,4],[4.1,4],[4.1,2.65],
             [4,2.65],[4,4],[0,4]]
world:
  unknown_obstacles:
    - polygon: [[3.7,2.15],[4.4,2.15],[4.4,2.65],[3.7,2.65]]   # a cabinet in the doorway
robot:
  model: amigobot
  start: [1.0, 2.0, 0]
  goal: [7.0, 2.0]
sonar:
  min_range: 0.15
  max_range: 2.5
  max_incidence: 15
