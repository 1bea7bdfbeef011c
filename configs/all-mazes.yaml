# One program for all three mazes (the paper's aim: "solve the problem in many
# environments"). Every trial runs in each maze; validation reports each maze
# and passes only when the program reaches the goal in 90 % of fresh episodes
# in every one. Geodesic distance, so that maze 3's local minimum does not
# mislead; trials as in configs/maze1.yaml.
name: all-mazes
seed: 1
maze:
  - ../mazes/maze1.yaml
  - ../mazes/maze2.yaml
  - ../mazes/maze3.yaml
# 150 steps in every maze, as maze 1's config gives it (its path is 378 cm).
episode:
  max_steps: 150
fitness:
  distance_metric: geodesic
evolution:
  generations: 30
  trials: 2
  goal_trials: 6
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
