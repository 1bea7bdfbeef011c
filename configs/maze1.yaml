# Maze 1 (paper section 5): one path; the robot has to turn both ways, round
# a U-turn to the right where a program that turns left on contact walks back.
# Random programs rarely solve it: with simulator model 4 a random population
# of 100 holds a solver with a chance of about 3 % (docs/reference-programs.md).
# Settings for robust programs: three noisy episodes per program, and ten for
# every program that reached the goal in one of them, raced (extra trials stop
# once a program cannot enter the kept parents); parents ranked on success
# rate first. The run is solved when its best candidate reaches the goal in
# 90 of 100 fresh episodes (evolution.validation). Everything else is the
# paper's (README.md, "Experiment config"); configs/paper/maze1.yaml has the
# paper's settings throughout.
name: maze1
seed: 1
maze: ../mazes/maze1.yaml
# 150 steps, not the paper's 100: its path is the longest of the shipped mazes
# (378 cm), and the feeler follower takes a median of 84 steps, so at 100 it
# ran out of time in 13 % of 100 episodes (3 % at 150).
episode:
  max_steps: 150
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
