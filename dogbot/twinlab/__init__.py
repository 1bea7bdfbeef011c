"""The twin's commands: ``dogbot twin gaits`` (the gait table and the robot.gait block it gives)
and ``dogbot twin show`` (pictures of a behaviour). The twin itself is ``dogbot.twin``."""
