# Staged evolution (paper section 6.1): maze 3, with the initial population
# seeded from the hall of fame of a finished maze-1 run. Run maze 1 first:
#   dogbot evolve configs/maze1.yaml --out runs/maze1-stage
#   dogbot evolve configs/maze3-staged.yaml
name: maze3-staged
seed: 1
maze: ../mazes/maze3.yaml
init:
  seed_from:
    - ../runs/maze1-stage/hall_of_fame.json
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
