# The paper's lab (Fig. 12): 256 x 269 in, sonar limits 5 / 100 in, desks and
# a workbench the robot knows, and a trash can (an unknown obstacle) that only
# the simulated world has. It exercises every feature kind: walls of the
# boundary and of obstacles, concave corners of the room, of two wall alcoves
# and of the L-shaped workbench.
name: paper-lab
units: inch
map:
  boundary: [[0,0],[256,0],[256,120],[236,120],[236,150],[256,150],[256,269],
             [0,269],[0,180],[24,180],[24,160],[0,160]]
  obstacles:
    - [[40,60],[100,60],[100,90],[40,90]]          # desk
    - [[150,40],[210,40],[210,70],[150,70]]        # desk
    - [[60,190],[90,190],[90,250],[60,250]]        # bookshelf
    - [[140,150],[200,150],[200,180],[170,180],[170,210],[140,210]]  # L-shaped workbench
world:
  unknown_obstacles:
    - circle: {center: [120, 128], radius: 7}      # the trash can
robot:
  model: amigobot
  start: [30, 30, 0]
  goal: [220, 240]
sonar:
  min_range: 5
  max_range: 100
  max_incidence: 15
