# A generalist: one program for mazes it has never seen. Every
# generation evaluates every program in 2 perfect mazes drawn afresh from the
# train seeds (3-4 x 3-4 cells of 70 cm, dogbot maze generate), the same 2
# for all programs, 3 fresh episodes in each. Validation runs in the first 40
# test mazes, whose layouts no run ever trains on, and passes when the program
# reaches the goal in all 10 fresh episodes in at least 95 % of them (38 of
# 40; dogbot validate BEST --family).
#
# Why these settings (chosen with the sprawled twin's gait): the programs that
# generalise are right-wall followers (left on the right feeler, right on the
# left feeler, else forward), about 0.1 % of random programs, and "forward,
# left on a contact" is nearly as good in 6 episodes. A population of 400 holds a follower in about a third
# of seeds and breeds more. Lexicase parents (each the survivor of the 6
# episodes in a random order) keep the programs that fail in neither maze,
# where truncation kept lucky ones. Memory ranks a behaviour on all its
# episodes while it stays in the population. Why every episode: a gate of 9
# in 10 episodes let through the two-rule right-wall follower (98 % of its
# 400 gate episodes), which passes in exactly 90 of the 100 unseen mazes
# (earlier gait and family split; docs/results-history.md, "Generalisation").
#
# The strict gate also turns away programs that narrowly fail it, such as
# the three-rule wall follower (all 10 episodes in 35 of the 40 gate mazes,
# yet 96 of the 100 unseen mazes), and the hall of fame, ranked on 6
# training episodes, does not keep them. So an unsolved run's best is the
# program that did best in the gate mazes (best_by: validation), of its
# training best, its hall of fame and the 3 candidates the stopping rule
# turned away after the most gate episodes (finalists: 3).
#
# Measured with walls that rub (simulator model 4; README.md, "Results", "With
# walls that rub: the generalist"; dogbot sweep generalist --seeds 0-19): 19 of
# 20 runs are solved (median generation 3), and the best passes (9 of 10
# episodes) in at least 90 of the 100 unseen test mazes 41-140 in 19 of 20
# seeds (median 95, range 88-98); the feeler follower passes in 95 and the
# wall follower in 24. Random search with these settings (--set
# selection.method=random) solves 10 of 20, and its best passes in at least 90
# in 13 of 20 seeds: the five-node feeler follower generalises, and random
# search draws it. With the sprawled twin's gait, where these settings were
# chosen (after seeing seeds 0-12), GP solved 4 of 20 and passed in 16 of 20
# seeds, random search 0 and 4.
#
# Step limit: 200 steps per metre of the maze's shortest path, at most 800.
# The right-wall follower walks the dead ends the shortest path skips: its
# successful episodes took a median of 31 steps per metre and up to 213. In
# the first 20 test mazes (10 episodes each, the old wall follower and gait) it passes (90 %)
# in 8 at 100 per metre, 10 at 150, 12 at 200, and 10 at a flat 500 or 14 at
# a flat 800 steps (mean rates 78-88 %). Solvable: only layouts the feeler
# follower or left-on-contact solve in 2 of 4 probe episodes are kept, which
# is a selection (docs/maze-format.md, "Maze families"); with simulator model 4
# it rejects none of 200 (the wall follower, the filter before, 42).
name: generalist
seed: 1
maze:
  cols: [3, 4]
  rows: [3, 4]
  cell: 70
  train: [0, 999999]
  test: [1000000, 1999999]
  per_generation: 2
  solvable: {programs: [feeler_follower, left_on_contact], trials: 4, min_rate: 0.5}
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
  generations: 12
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
