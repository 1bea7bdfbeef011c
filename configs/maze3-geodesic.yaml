# Maze 3 with the distance to the goal measured along free space (a flood
# fill from the goal with the robot's clearance) instead of the straight line,
# wherever the fitness uses minDistance. The local minimum behind the wall
# then no longer looks close.
name: maze3-geodesic
seed: 1
maze: ../mazes/maze3.yaml
fitness:
  distance_metric: geodesic
evolution:
  generations: 30
  trials: 3
  goal_trials: 10
  race: true
selection:
  rank: success
# The MuJoCo twin this config's gait was measured on (dogbot.sim.gait,
# docs/twin.md): trimmed to walk the paper's FORW. Used by --body twin and
# --port twin only.
twin:
  trim:
    hip_gain: {LF: 1.16, RF: 0.84, LH: 1.16, RH: 0.84}
    offset_deg: {LF: [-5, 0, 0], RF: [5, 0, 0], LH: [5, 0, 0], RH: [-5, 0, 0]}
