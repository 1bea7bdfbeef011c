# Maze 3 with lexicase selection: DEAP's automatic epsilon-lexicase over the
# per-trial fitnesses (five noisy episodes per program, the same for all, as
# lexicase compares case by case), with geodesic distance. Parents are the
# programs that do well on every episode, not just on average.
name: maze3-lexicase
seed: 1
maze: ../mazes/maze3.yaml
fitness:
  distance_metric: geodesic
selection:
  method: lexicase
  rank: success
evolution:
  generations: 30
  trials: 5
# The MuJoCo twin this config's gait was measured on (dogbot.sim.gait,
# docs/twin.md): trimmed to walk the paper's FORW. Used by --body twin and
# --port twin only.
twin:
  trim:
    hip_gain: {LF: 1.16, RF: 0.84, LH: 1.16, RH: 0.84}
    offset_deg: {LF: [-5, 0, 0], RF: [5, 0, 0], LH: [5, 0, 0], RH: [-5, 0, 0]}
