# Maze 3 (paper section 5): a local minimum. The goal is close in a straight
# line but the lid stands between; the paper's straight-line distance rewards
# pressing against it. Measured along free space (geodesic), the distance no
# longer does. Trials as in configs/maze1.yaml: three per program, ten, raced,
# for programs that reached the goal; parents ranked on success rate first.
name: maze3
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
