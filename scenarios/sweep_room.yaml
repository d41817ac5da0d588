# The environment of the paper's Fig. 11 sweep: 24.2 square metres of floor
# (220 x 170.5 in) with a wall alcove and several obstacles, for
# `sectornav sweep --max-range 50,100,150,200,250`.
name: sweep-room
units: inch
map:
  boundary: [[0,0],[220,0],[220,170.5],[130,170.5],[130,140],[100,140],[100,170.5],[0,170.5]]
  obstacles:
    - [[30,30],[70,30],[70,55],[30,55]]
    - [[150,25],[185,25],[185,60],[150,60]]
    - [[40,100],[60,100],[60,130],[40,130]]
    - [[160,100],[190,100],[175,125]]
    - [[95,70],[115,70],[115,85],[105,85],[105,95],[95,95]]
robot:
  start: [15, 15, 0]
  goal: [200, 150]
sonar:
  min_range: 5
  max_range: 100
  max_incidence: 15
