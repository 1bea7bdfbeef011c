"""Every picture dogbot draws: mazes, the robot, episodes, runs and study reports.

``draw`` holds the primitives and ``series`` the lines by generation;
``maze``, ``episode``, ``run``, ``study`` and ``fan`` build the pictures of
each command from them. Nothing here decides anything:
callers pass in what to draw.
"""
