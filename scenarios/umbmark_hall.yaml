# An empty 8 x 8 m hall for UMBmark-style odometry tests
# (`sectornav drive scenarios/umbmark_hall.yaml --square 4`): the robot starts
# in the middle, and its drive carries the systematic errors that UMBmark
# measures (Borenstein and Feng 1996): a right wheel 0.5% larger than the left
# (Ed) and a wheelbase 1% wider than nominal (Eb), plus a polished patch.
name: umbmark-hall
units: m
map:
  boundary: [[0,0],[8,0],[8,8],[0,8]]
robot:
  start: [4, 4, 0]
  goal: [6, 6]
sonar:
  min_range: 0.13
  max_range: 2.54
  max_incidence: 15
slip:
  friction: 0.7
  wheel_diameter_ratio: 1.005
  wheelbase_ratio: 1.01
  slip_noise: 0.005
  floor_patches:
    - {polygon: [[0.5,0.5],[2.5,0.5],[2.5,2.5],[0.5,2.5]], friction: 0.05}
sim:
  seed: 1
