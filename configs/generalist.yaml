# A generalist: one program for mazes it has never seen. Every
# generation evaluates every program in 3 perfect mazes drawn afresh from the
# train seeds (3-4 x 3-4 cells of 70 cm, dogbot maze generate), the same 3
# for all programs; validation runs in the first 20 test mazes, which no run
# ever trains on, and passes when the program reaches the goal in 90 % of 10
# fresh episodes in at least 90 % of them (dogbot validate BEST --family).
#
# FIRST GUESS: these settings are not tuned yet. They were chosen under the
# old guessed gait. With the twin's gait (now the default) the solvable filter
# still rejects 3 of 200 layouts (benchmarks/bench_mazes.py), and the new wall
# follower (dogbot validate maze1-wall-follower --family generalist --mazes 20
# --trials 10) passes in 17 of the first 20 test mazes (mean rate 94 %).
# The search settings are still to be tuned, and the 20-seed figures taken.
#
# Step limit: 200 steps per metre of the maze's shortest path, at most 800.
# The right-wall follower walks the dead ends the shortest path skips: its
# successful episodes took a median of 31 steps per metre and up to 213. In
# the first 20 test mazes (10 episodes each, the old wall follower and gait) it passes (90 %)
# in 8 at 100 per metre, 10 at 150, 12 at 200, and 10 at a flat 500 or 14 at
# a flat 800 steps (mean rates 78-88 %). Solvable: only layouts the wall
# follower or left-on-contact solve in 2 of 4 probe episodes are kept, which
# is a selection (docs/maze-format.md,
# "Maze families").
name: generalist
seed: 1
maze:
  cols: [3, 4]
  rows: [3, 4]
  cell: 70
  train: [0, 999999]
  test: [1000000, 1999999]
  per_generation: 3
  solvable: {programs: [wall_follower, left_on_contact], trials: 4, min_rate: 0.5}
episode:
  max_steps: 800
  steps_per_metre: 200
fitness:
  distance_metric: geodesic
gp:
  population: 200
  parents: 100
  offspring: 200
  elite: 10
evolution:
  generations: 30
  trials: 1
  goal_trials: 3
  race: true
  validation: {trials: 10, mazes: 20, min_rate: 0.9, min_mazes: 0.9}
selection:
  rank: success
# The MuJoCo twin this config's gait was measured on (dogbot.sim.gait,
# docs/twin.md): trimmed to walk the paper's FORW. Used by --body twin and
# --port twin only.
twin:
  trim:
    hip_gain: {LF: 1.2, RF: 0.8, LH: 1.2, RH: 0.8}
    offset_deg: {LF: [-5, 0, 0], RF: [5, 0, 0], LH: [5, 0, 0], RH: [-5, 0, 0]}
