# A 16 m corridor, 1.4 m wide, with two alcoves: between the alcoves and the
# ends the sonar (2 m) hears only the two parallel side walls, so a scan can
# localize across the corridor but not along it (relaxed); precise
# localization is possible only near the alcoves and the ends. It exercises
# the choice of localizable subgoals when about half the path is not.
name: long-corridor
units: m
map:
  boundary: [[0,0],[16,0],[16,1.4],[11.2,1.4],[11.2,2.0],[10.4,2.0],[10.4,1.4],
             [5.6,1.4],[5.6,2.0],[4.8,2.0],[4.8,1.4],[0,1.4]]
robot:
  model: amigobot
  start: [0.8, 0.7, 0]
  goal: [15.2, 0.7]
sonar:
  min_range: 0.15
  max_range: 2.0
  max_incidence: 15
