# A 7 m room whose goal is 2.3 m from the only two walls in sonar range,
# with a goal ellipse of 0.1 m: a fix there alone rarely meets it (tests:
# Scenarios.AGoalWhoseFixesAreLooserThanItsEllipseIsReachedByFusingThem).
units: m
map: {boundary: [[0,0],[7,0],[7,7],[0,7]]}
robot: {start: [1.0, 1.2, 45], goal: [2.35, 2.3]}
sonar: {min_range: 0.127, max_range: 2.54, max_incidence: 15}
navigator: {goal_ellipse: 0.1}
