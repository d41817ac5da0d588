# The kidnapped robot: the paper's lab, where the robot is picked up on its
# way and put down elsewhere (world.kidnap), facing another way. Its odometry
# sees nothing; its next localizations fail against the belief it carries,
# and after navigator.relocalize_after failed cycles it localizes globally
# (as at an unknown start) and goes on to the goal.
name: kidnapped-lab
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
  kidnap:
    - at: 20                                       # robot time, s
      to: [225, 95, 200]                           # x, y (in), heading (deg)
robot:
  model: amigobot
  start: [30, 30, 0]
  goal: [220, 240]
sonar:
  min_range: 5
  max_range: 100
  max_incidence: 15
