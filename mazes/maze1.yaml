name: maze1
description: >-
  One path, and the robot has to turn both ways: up the start corridor, right
  over the end of its wall into a 60 cm corridor, left up the middle corridor,
  right again along the top, to the goal. A right-wall follower gets there:
  the robot drifts right, so it hugs the wall on its right, turns right when a
  wall meets its left feeler and left when one meets its right feeler or
  front bar. The short diagonal in the first concave corner keeps the robot
  from wedging itself there. Shortest path for the robot's centre: about
  340 cm (geodesic distance field, 2 cm grid, start to goal centre).
bounds: [300, 240]
wall_thickness: 2
walls:
  - [60, 0, 60, 100]        # right wall of the start corridor
  - [60, 100, 240, 100]     # floor of the first crossing corridor
  - [0, 160, 180, 160]      # its ceiling
  - [240, 100, 240, 180]    # right wall of the middle corridor
  - [180, 160, 180, 240]    # its left wall
  - [240, 180, 300, 180]    # floor of the last corridor
  - [231, 101, 239, 109]    # diagonal in the first concave corner
start: {x: 30, y: 30, heading: 90}
goal: {x: 272, y: 210, radius: 25}
