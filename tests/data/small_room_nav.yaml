# A 4 x 3 m room and a short trip: the navigator over ARCOS against serve-arcos, in real time.
units: m
map:
  boundary: [[0,0],[4,0],[4,3],[0,3]]
robot: {start: [1.0, 1.0, 0], goal: [2.0, 1.5]}
sonar: {min_range: 0.1, max_range: 2.5, max_incidence: 15}
navigator: {max_iterations: 2, scan_steps: 12}
