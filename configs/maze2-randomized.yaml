# Maze 2 with the gait randomised per episode (Jakobi's "envelope of noise"):
# every episode's mean turns are drawn within +-35 % of the calibrated values
# and its mean step lengths within +-10 %, from the episode's seed. Programs
# evolved so should keep working on a robot that drifts more or less than the
# calibrated one, e.g. validated with --set robot.gait.FORW.turn=-0.16.
name: maze2-randomized
seed: 1
maze: ../mazes/maze2.yaml
robot:
  randomize: {turn: 0.35, step: 0.1}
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
