units: m
map: {boundary: [[0,0],[4,0],[4,3],[0,3]]}
robot: {start: [1, 1, 0], goal: [3, 2]}
sonar: {min_range: 0.1, max_range: 3, max_incidence: 15}
