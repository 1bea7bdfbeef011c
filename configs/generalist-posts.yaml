# A generalist for mazes with posts: the generalist family (3-4 x 3-4 cells
# of 70 cm), with a post in half of the through cells (dogbot maze generate
# --posts 0.5; docs/maze-format.md, "Posts"). A post stands across the
# corridor 10 cm off a side wall, so the robot hugging that wall meets it
# with the front bar alone, between its feelers. The five-node feeler
# follower, the generalist of bare mazes, passes in 60 of the 100 unseen
# test mazes 41-140 here; a program must also act on the bars.
#
# Measured (README.md, "Mazes with posts", 20 seeds): the best passes (9 of 10
# episodes) in at least 90 of the 100 unseen test mazes in 17 of 20 seeds
# (median 96), random search's in none (median 69.5), the wall follower in 4.
# Settings (chosen after seeing seeds 0-3): those of configs/generalist.yaml,
# with 24 generations, because GP's best programs here (13-47 nodes) are
# larger than the feeler follower. The gate is the shipped generalist's (all
# 10 episodes in 38 of the 40 gate mazes), and 5 of 20 runs pass it: an
# unsolved run's best is the one that did best in the gate mazes (best_by:
# validation). Looser gates stop runs early on weaker programs, since the
# stopping rule tries many candidates and keeps the first that passes. With 9
# of 10 episodes in 36 of 40 (the held-out test's criterion) seeds 1 and 2
# stopped in generations 7 and 4 on programs that pass in 87 and 90 of the 100
# unseen mazes; with all 10 in 36 of 40, in generations 9 and 6 on programs
# that pass in 87 and 89. The strict gate's picks for the same seeds pass in
# 96 and 100. No solvability filter: every layout is kept, so no selection is
# made; GP's programs pass in up to 100 of 100, so no layout seen is
# unsolvable.
name: generalist-posts
seed: 1
maze:
  cols: [3, 4]
  rows: [3, 4]
  cell: 70
  train: [0, 999999]
  test: [1000000, 1999999]
  per_generation: 2
  posts: 0.5
  solvable: null
episode:
  max_steps: 800
  steps_per_metre: 200
fitness:
  distance_metric: geodesic
gp:
  population: 400
  parents: 100
  offspring: 400
  elite: 10
evolution:
  generations: 24
  trials: 3
  memory: true
  validation: {trials: 10, mazes: 40, min_rate: 1.0, min_mazes: 0.95}
  # An unsolved run's best: of its training best, hall of fame and finalists, the
  # one that did best in the 40 gate mazes (400 episodes), not in its few training trials.
  best_by: validation
  finalists: 3
selection:
  method: lexicase
  rank: success
# The MuJoCo twin this config's gait was measured on (dogbot.sim.gait,
# docs/twin.md): trimmed to walk the paper's FORW. Used by --body twin and
# --port twin only.
twin:
  trim:
    hip_gain: {LF: 1.16, RF: 0.84, LH: 1.16, RH: 0.84}
    offset_deg: {LF: [-5, 0, 0], RF: [5, 0, 0], LH: [5, 0, 0], RH: [-5, 0, 0]}
