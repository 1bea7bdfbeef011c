name: maze2
description: >-
  Two paths round a barrier to a goal just above its left end. Walking
  forward, the robot's right drift carries it through the wide right-hand
  aperture without touching anything; it meets the right wall, turns left
  and follows the walls round to the left, along the top, to the goal. The
  left-hand gap is the short way but needs left turns in free space, which a
  reactive program cannot make. Diagonals in the top corners keep the robot
  from wedging itself there. Shortest path (through the left gap): about
  233 cm (geodesic distance field, 2 cm grid, start to goal centre).
bounds: [320, 200]
wall_thickness: 2
walls:
  - [40, 110, 200, 110]     # barrier: a 40 cm gap on the left, 120 cm on the right
  - [294, 199, 319, 174]    # top-right corner diagonal
  - [1, 174, 26, 199]       # top-left corner diagonal
start: {x: 200, y: 40, heading: 90}
goal: {x: 35, y: 145, radius: 25}
