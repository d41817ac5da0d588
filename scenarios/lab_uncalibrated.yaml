# The paper's lab with an uncalibrated robot (UMBmark Ed 1.015: the right
# wheel 1.5 % larger) that localizes only every 130 in of path: the belief is
# about 10 in off when it first scans, as in the paper's hardware trial
# (8.5 in before the first localization, 4.5 in after). The motion model is
# widened to bound the drift (without that the prior ellipse misses the
# truth and the localizer matches the wrong walls). The long stretches of
# dead reckoning still make runs bump into walls: the scenario measures the
# first localization, not the navigator.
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
slip:
  wheel_diameter_ratio: 1.015
navigator:
  strategy: fixed-interval
  interval: 130
localizer:
  alpha1: 0.01
  alpha3: 0.004
