# The office floor of office_floor.yaml with three people walking: one
# across the goal's room, one between the top-left room and the corridor
# (across the robot's way), one in the bottom-right room. They are movers
# (world.movers): kinematic bodies the sonar hears and the map does not
# have; a person who walks into the robot is the person's contact, not the
# navigator's. Nobody walks along the corridor: at 0.9 m it is too narrow for
# a person and the robot to pass each other, and the navigator does not yet
# back out of the way. It exercises the obstacle layer's decay (a person who
# walked on stops blocking), waiting and planning around people.
name: office-people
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
  movers:
    - circle: {radius: 0.2}                         # crosses the goal's room
      path: [[5.6, 4.4], [9.4, 4.4]]
      speed: 0.5
      loop: true
    - circle: {radius: 0.2}                         # between a room and the corridor
      path: [[3.45, 5.0], [3.45, 3.0]]
      speed: 0.3
      loop: true
    - circle: {radius: 0.2}                         # in the bottom-right room
      path: [[5.8, 1.6], [9.2, 1.6]]
      speed: 0.4
      loop: true
robot:
  model: amigobot
  start: [1.0, 1.0, 0]
  goal: [8.5, 5.0]
sonar:
  min_range: 0.15
  max_range: 2.5
  max_incidence: 15
