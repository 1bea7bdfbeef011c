name: maze3
description: >-
  A local minimum: the robot starts under a lid, facing it up and to the
  left (125 deg; 110 until simulator model 4, where the feeler follower
  reached the goal in 93 % of 100 episodes from it, 98 % from 125), 65 cm from the
  goal just above it. The lid is closed on the right, so the way to the goal
  leads away from it first: left along the lid's underside, round its left
  end and back right above it. A straight-line distance rewards pressing
  against the lid right under the goal. Shortest path: about 294 cm
  (geodesic distance field, 2 cm grid, start to goal centre).
bounds: [240, 250]
wall_thickness: 2
walls:
  - [60, 140, 240, 140]     # the lid, open at the left
start: {x: 180, y: 100, heading: 125}
goal: {x: 180, y: 165, radius: 25}
