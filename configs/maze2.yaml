# Maze 2 (paper section 5): two paths round a barrier.
# Settings for robust programs: three noisy episodes per program, and ten for
# every program that reached the goal in one of them, raced (extra trials stop
# once a program cannot enter the kept parents); parents ranked on success
# rate first. The run is solved when its best candidate reaches the goal in
# 90 of 100 fresh episodes (evolution.validation). Everything else is the
# paper's (README.md, "Experiment config"); configs/paper/maze2.yaml has the
# paper's settings throughout.
name: maze2
seed: 1
maze: ../mazes/maze2.yaml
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
