# Maze 3 with novelty search (Lehman & Stanley 2011): parents are chosen for
# ending somewhere new (final position, k = 15 nearest neighbours among the
# generation and an archive), not for their fitness. Reaching the goal still
# ends the run. novelty_weight below 1 blends in the fitness rank. Three
# trials per program (the behaviour is the mean final position), ten for those
# that reached the goal.
name: maze3-novelty
seed: 1
maze: ../mazes/maze3.yaml
selection:
  method: novelty
  k: 15
  novelty_weight: 1.0
evolution:
  generations: 30
  trials: 3
  goal_trials: 10
# The MuJoCo twin this config's gait was measured on (dogbot.sim.gait,
# docs/twin.md): trimmed to walk the paper's FORW. Used by --body twin and
# --port twin only.
twin:
  trim:
    hip_gain: {LF: 1.16, RF: 0.84, LH: 1.16, RH: 0.84}
    offset_deg: {LF: [-5, 0, 0], RF: [5, 0, 0], LH: [5, 0, 0], RH: [-5, 0, 0]}
