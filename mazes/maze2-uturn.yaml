name: maze2-uturn
description: >-
  Two paths round a barrier to a goal in a pocket at the top left, behind a
  fin that hangs from the top wall. Walking forward, the robot's right drift
  carries it through the wide right-hand aperture without touching
  anything; it meets the right wall, turns left and follows the top wall to
  the left until the fin turns it down. The way into the pocket is a U-turn
  to the right round the fin's free end, 60 cm above the barrier: a program
  that turns left on meeting the barrier walks back the way it came, and a
  right-wall follower (left when the right feeler touches, right when the
  left bar does) gets in. The left-hand gap leads straight up into the
  pocket but needs left turns in free space, which a reactive program
  cannot make. Diagonals in the top corners keep the robot from wedging
  itself there. Shortest paths for the robot's centre: about 276 cm through
  the right aperture and about 296 cm through the left gap (geodesic
  distance field, 2 cm grid, start to goal centre).
bounds: [320, 240]
wall_thickness: 2
walls:
  - [40, 110, 200, 110]     # barrier: a 40 cm gap on the left, 120 cm on the right
  - [100, 240, 100, 170]    # the fin, its free end 60 cm above the barrier
  - [294, 239, 319, 214]    # top-right corner diagonal
  - [1, 224, 16, 239]       # top-left corner diagonal (in the pocket)
  - [101, 224, 116, 239]    # diagonal where the top wall meets the fin
start: {x: 200, y: 40, heading: 90}
goal: {x: 50, y: 205, radius: 25}
