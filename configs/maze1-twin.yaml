# Maze 1 with the gait the MuJoCo twin predicts (docs/twin.md): BACK,
# LEFT and RIGHT as the twin fitted to the paper's FORW walks them,
#   dogbot twin gaits --cycles 100 --seeds 5 \
#     --set 'twin.trim.hip_gain={LF: 1.2, RF: 0.8, LH: 1.2, RH: 0.8}' \
#     --set 'twin.trim.offset_deg={LF: [-5, 0, 0], RF: [5, 0, 0], LH: [5, 0, 0], RH: [-5, 0, 0]}' --out gait.yaml
# (500 cycles each); FORW stays the paper's measurement (12 cm, -0.12306 rad).
# The turns are about twice the old guess (0.26 rad), BACK drifts left as FORW
# drifts right. Otherwise configs/maze1.yaml.
name: maze1-twin
seed: 1
maze: ../mazes/maze1.yaml
robot:
  gait:
    BACK: {step: -10.83, turn: 0.1342, step_sd: 0.76, turn_sd: 0.034}
    LEFT: {step: -3.44, turn: 0.5609, step_sd: 0.94, turn_sd: 0.049}
    RIGHT: {step: 2.91, turn: -0.5464, step_sd: 0.83, turn_sd: 0.041}
twin:
  trim:
    hip_gain: {LF: 1.2, RF: 0.8, LH: 1.2, RH: 0.8}
    offset_deg: {LF: [-5, 0, 0], RF: [5, 0, 0], LH: [5, 0, 0], RH: [-5, 0, 0]}
evolution:
  generations: 30
  trials: 3
  goal_trials: 10
  race: true
selection:
  rank: success
