# A corridor 10 m long and 2 m wide with two 0.4 m boxes the map does not
# have, each 0.4 m from a wall (too close for the robot to pass there) with
# 1.2 m of free width beside it: the roadmap of the empty corridor runs
# through them. It exercises the sonar obstacle
# layer and planning around what it holds (new roadmap nodes where the
# roadmap had no way), in a place where the walls alone localize only across
# the corridor.
name: corridor-boxes
units: m
map:
  boundary: [[0,0],[10,0],[10,2],[0,2]]
world:
  unknown_obstacles:
    - polygon: [[3.3,0.4],[3.7,0.4],[3.7,0.8],[3.3,0.8]]   # a box near the lower wall
    - polygon: [[6.3,1.2],[6.7,1.2],[6.7,1.6],[6.3,1.6]]   # one near the upper wall
robot:
  model: amigobot
  start: [0.6, 1.0, 0]
  goal: [9.4, 1.0]
sonar:
  min_range: 0.15
  max_range: 2.5
  max_incidence: 15
