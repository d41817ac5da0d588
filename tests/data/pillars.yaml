# A 7 m room, empty but for two small pillars whose faces stand 2.6 m from
# the goal: beyond the sonar's 2.54 m from the robot's centre, within it from
# the transducers (0.1-0.15 m ahead of the centre). Nothing else is in range
# at the goal (tests: GlobalLocalizer, Scenarios).
units: m
map:
  boundary: [[0,0],[7,0],[7,7],[0,7]]
  obstacles:
    - [[0.6,3.35],[0.9,3.35],[0.9,3.65],[0.6,3.65]]
    - [[3.35,0.6],[3.65,0.6],[3.65,0.9],[3.35,0.9]]
robot: {start: [2.0, 2.0, 45], goal: [3.5, 3.5]}
sonar: {min_range: 0.127, max_range: 2.54, max_incidence: 15}
