"""The brain board: the evolved program on a fifth 68HC11 (``firmware/brain.s``).

``image`` builds the EEPROM image (firmware + gait tables + program),
``compile`` turns a loose program into HC11 code, ``emulator`` runs an image
in the ``m68hc11`` emulator against the simulator (``--port brain-sim``), and
``flash`` loads an image through bootstrap mode.
"""

BRAIN_SIM_PORT = "brain-sim"
"""``--port`` value that runs the brain image in the emulator."""

BRAIN_MAX_COUNT = 0xFFFF
"""The largest step limit or dead rule the brain's 16-bit counters hold."""
