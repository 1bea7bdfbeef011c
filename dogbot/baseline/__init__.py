"""Learning baselines on the same mazes as GP: random tables, tabular Q-learning, PPO; each run folder holds a program."""
