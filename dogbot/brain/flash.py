"""``dogbot flash-brain``: build the brain image for a program and load it through bootstrap mode.

The image is the shipped firmware with the program's data appended
(``dogbot.brain.image``); a program that does not fit the EEPROM is refused
before any port is opened. Loading is the leg boards' path: the talker through
the bootstrap ROM, every block programmed and read back, the entry written
last (a cut-short flash leaves a ``bra *`` at $B600).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

from dogbot.atomic import write_text
from dogbot.brain.image import Firmware, image_for_tree
from dogbot.brain.report import brain_image_line
from dogbot.errors import UsageError
from dogbot.experiment import Experiment
from dogbot.flash import build
from dogbot.flash.legs import DEFAULT_RETRIES, check_bootstrap, flash_image, load_talker
from dogbot.programfile import load_program

START_HINT = (
    "set the brain back to normal mode (MODB high, PE0 high) and reset it; press the start button (PA1) "
    "to start a run, hold it at the end of a step to stop one; the LED blinks why a run ended "
    "(1 time, 2 dead, 3 button, 4-8 faults: see firmware/PROTOCOL.md)"
)


def flash_brain(spec: str, port: str | None, baud: int, *, build_only: bool = False, out: str | Path | None = None,
                maze: str | Path | None = None, retries: int = DEFAULT_RETRIES, cop: bool = False,
                images_dir: Path | None = None, ask: Callable[[str], None] = input,
                say: Callable[[str], None] = print, sleep: Callable[[float], None] = time.sleep) -> Path | int:
    """Build the brain image for ``spec``; write it to ``out`` (``build_only``) or flash it on ``port``.

    The image counts the step limit of the maze the robot will walk: ``maze``, or the
    program's own, as ``replay --port brain-sim`` does, so the image checked there is
    the one flashed (with ``episode.steps_per_metre`` the limit depends on the maze)."""
    loaded = load_program(spec)
    firmware_dir = images_dir if images_dir is not None else build.SHIPPED_DIR
    if maze is None and loaded.config.episode.steps_per_metre is None:
        # The limit is the config's alone: no maze file needed (a best.json copied on its own flashes).
        limits, where = loaded.config.episode.limits(), "episode.max_steps"
    else:
        experiment = Experiment.from_config(loaded.maze_config([maze] if maze else []), loaded.file, "config.")
        limits, where = experiment.limits(0), f"maze {experiment.mazes[0].name}"
    image = image_for_tree(loaded.tree, loaded.record["typing"], limits,
                           source=loaded.source, firmware=Firmware.load(firmware_dir))
    say(brain_image_line(image))
    say(f"step limit {limits.max_steps} ({where}); dead after {limits.dead_repeats} repeats")
    if build_only:
        if out is None:
            raise UsageError("--build-only needs --out DIR")
        path = Path(out) / "brain.s19"
        write_text(path, image.s19)
        say(f"wrote {path}")
        return path
    port = check_bootstrap(port, baud)
    count = flash_image(port, "brain", baud, image.image, load_talker(firmware_dir),
                        retries=retries, sleep=sleep, cop=cop, ask=ask, say=say)
    say(f"brain: {count} bytes programmed and verified; {START_HINT}")
    return count
