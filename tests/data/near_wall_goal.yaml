# A 4 m x 3 m room with a box, its goal 0.15 m from the east wall: nearer
# than the robot (0.18 m radius, the roadmap's 3 cm margin) may stand. The
# plans end where it fits nearest the goal (docs/navigation.md).
units: m
map:
  boundary: [[0,0],[4,0],[4,3],[0,3]]
  obstacles: [[[1.8,1.2],[2.2,1.2],[2.2,1.6],[1.8,1.6]]]
robot: {start: [0.6, 0.6, 0], goal: [3.85, 1.5]}
sonar: {min_range: 0.127, max_range: 2.54, max_incidence: 15}
