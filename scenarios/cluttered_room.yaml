# A 7 x 6 m room with known furniture and six objects the robot's map does
# not have (bins, a chair, boxes): their echoes match no feature and must not
# pull the estimate, and two of them stand near the planned path, so the
# robot may bump, back off, mark the spot blocked and replan.
name: cluttered-room
units: m
map:
  boundary: [[0,0],[7,0],[7,6],[0,6]]
  obstacles:
    - [[1.5,2.0],[3.0,2.0],[3.0,2.8],[1.5,2.8]]    # table
    - [[4.5,4.2],[6.2,4.2],[6.2,4.8],[4.5,4.8]]    # shelf
    - [[4.6,1.0],[5.4,1.0],[5.4,1.8],[4.6,1.8]]    # cabinet
world:
  unknown_obstacles:
    - circle: {center: [3.6, 1.2], radius: 0.15}   # bin
    - circle: {center: [2.2, 4.2], radius: 0.2}    # chair
    - circle: {center: [5.9, 3.2], radius: 0.15}   # bin
    - polygon: [[0.4,3.4],[0.9,3.4],[0.9,3.9],[0.4,3.9]]   # box
    - polygon: [[3.7,3.1],[4.1,3.1],[4.1,3.5],[3.7,3.5]]   # box near the path
    - circle: {center: [6.4, 0.6], radius: 0.12}   # plant
robot:
  model: amigobot
  start: [0.8, 0.8, 45]
  goal: [6.2, 5.3]
sonar:
  min_range: 0.15
  max_range: 3.0
  max_incidence: 15
