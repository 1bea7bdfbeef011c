# Maze 1 of the paper (section 5) with the paper's settings, for reproduction:
# one path; the robot has to turn both ways (round a U-turn).
# Every key left out takes the paper's value: 100 initial programs of at most
# four levels, keep the best 100, breed 500 (reproduction 10 %, crossover 60 %,
# mutation 20 %, permutation 10 %), 100-step episodes, the paper's fitness and
# one noisy episode per program and generation. A run counts as solved only
# when its best candidate passes validation (evolution.validation).
name: paper-maze1
seed: 1
maze: ../../mazes/maze1.yaml
# One departure from the paper: 150 steps, not 100. This maze 1 is longer
# than the paper's (378 cm), and the feeler follower, its reference program,
# runs out of time at 100 steps in 13 % of episodes (3 % at 150).
episode:
  max_steps: 150
evolution:
  generations: 30
# The MuJoCo twin this config's gait was measured on (dogbot.sim.gait,
# docs/twin.md): trimmed to walk the paper's FORW. Used by --body twin and
# --port twin only.
twin:
  trim:
    hip_gain: {LF: 1.16, RF: 0.84, LH: 1.16, RH: 0.84}
    offset_deg: {LF: [-5, 0, 0], RF: [5, 0, 0], LH: [5, 0, 0], RH: [-5, 0, 0]}
