# A multi-room office floor, 10 x 6 m: four rooms, two on either side of a
# corridor, 0.9 m doorways, 10 cm walls, a desk and a cabinet the robot knows
# and a plant it does not. It exercises planning through doorways, the corridor
# where the two long walls are parallel (relaxed localization only, except
# near doorways and ends) and subgoals that must keep the uncertainty ellipse
# inside a doorway.
name: office-floor
units: m
map:
  boundary: [[0,0],[4.95,0],[4.95,2.45],[2.4,2.45],[2.4,2.55],[7.5,2.55],[7.5,2.45],
             [5.05,2.45],[5.05,0],[10,0],[10,2.45],[8.4,2.45],[8.4,2.55],[10,2.55],
             [10,3.45],[6.9,3.45],[6.9,3.55],[10,3.55],[10,6],[5.05,6],[5.05,3.55],
             [6.0,3.55],[6.0,3.45],[3.9,3.45],[3.9,3.55],[4.95,3.55],[4.95,6],[0,6],
             [0,3.55],[3.0,3.55],[3.0,3.45],[0,3.45],[0,2.55],[1.5,2.55],[1.5,2.45],
             [0,2.45]]
  obstacles:
    - [[1.0,4.6],[2.6,4.6],[2.6,5.4],[1.0,5.4]]     # desk in the top-left room
    - [[8.2,0.3],[9.6,0.3],[9.6,0.8],[8.2,0.8]]     # cabinet in the bottom-right room
world:
  unknown_obstacles:
    - circle: {center: [9.6, 3.2], radius: 0.12}   # a plant at the corridor's end
robot:
  model: amigobot
  start: [1.0, 1.0, 0]
  goal: [8.5, 5.0]
sonar:
  min_range: 0.15
  max_range: 2.5
  max_incidence: 15
