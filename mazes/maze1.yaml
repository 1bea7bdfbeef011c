name: maze1
description: >-
  One path, and the robot has to turn both ways. It starts in the bottom
  corridor facing its ceiling, turns left along it and walks to the
  ceiling's free end, where the way on is a U-turn to the right round that
  end. The far wall is only 70 cm beyond it, too close for the right drift
  to bring the robot round in free space, so the robot meets it, and a
  program that turns left there walks back along the bottom. A right-wall
  follower on the feelers gets round (left when the right feeler touches,
  right when the left one does), walks right along the middle corridor,
  turns left up its right-hand end and left again along the top corridor to
  the goal. The short diagonal in the middle corridor's top-left corner
  keeps the robot from wedging itself there. Shortest path for the robot's
  centre: about 378 cm (geodesic distance field, 2 cm grid, start to goal
  centre). This layout was the U-turn maze 1 until it replaced the first
  one, which random programs solved too often (docs/reference-programs.md).
bounds: [200, 220]
wall_thickness: 2
walls:
  - [70, 60, 200, 60]       # ceiling of the bottom corridor, free at its left end
  - [0, 160, 135, 160]      # ceiling of the middle corridor, free at its right end
  - [1, 144, 16, 159]       # diagonal in the middle corridor's top-left corner
start: {x: 160, y: 30, heading: 160}
goal: {x: 40, y: 190, radius: 25}
