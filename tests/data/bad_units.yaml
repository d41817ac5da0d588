name: bad
units: furlong
map:
  boundary: [[0,0],[10,0],[10,10],[0,10]]
robot: {start: [1,1,0], goal: [5,5]}
sonar: {min_range: 0.1, max_range: 3, max_incidence: 15}
