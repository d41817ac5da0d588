# A 9 x 5 m room with a polished strip across the robot's way (friction 0.08
# instead of 0.7) and a pillar: on the strip the wheels spin when the robot
# accelerates or turns, odometry claims motion that did not happen, and the
# uncertainty grows faster than the motion model says. It exercises
# relocalization after slip.
name: slippery-floor
units: m
map:
  boundary: [[0,0],[9,0],[9,5],[0,5]]
  obstacles:
    - [[4.3,3.6],[4.9,3.6],[4.9,4.2],[4.3,4.2]]    # pillar
robot:
  model: amigobot
  start: [1.0, 1.2, 0]
  goal: [8.0, 3.8]
sonar:
  min_range: 0.15
  max_range: 3.0
  max_incidence: 15
slip:
  floor_patches:
    - {polygon: [[3.2,0],[4.0,0],[4.0,5],[3.2,5]], friction: 0.08}
