"""The robot's body in MuJoCo (the optional ``twin`` extra).

``settings`` is the ``twin:`` config section (no MuJoCo needed to read it);
``model`` generates and compiles the MJCF; ``legboard`` runs the leg
firmware's strokes frame by frame; ``servo`` turns pulses into slewing
setpoints; ``walker`` steps the whole robot as the host arbitrator does.
Only ``engine`` imports ``mujoco``, with a one-line error when it is missing.
"""
