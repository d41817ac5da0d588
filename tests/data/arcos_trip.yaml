# A 5 x 3.5 m room with an alcove and a short trip of about 3 m: the navigator
# over ARCOS against serve-arcos with a real robot's timing, in real time.
units: m
map:
  boundary: [[0,0],[5,0],[5,1.2],[5.4,1.2],[5.4,2.0],[5,2.0],[5,3.5],[0,3.5]]
  obstacles:
    - [[2.2,1.4],[2.8,1.4],[2.8,2.0],[2.2,2.0]]
robot: {start: [0.8, 0.8, 0], goal: [4.2, 2.8]}
sonar: {min_range: 0.1, max_range: 2.5, max_incidence: 15}
navigator: {max_iterations: 6, scan_steps: 24, max_subgoal_distance: 1.8}
