"""``dogbot calibrate --port``: run behaviours on the robot and record the measured poses.

For each behaviour the robot walks ``cycles`` gait cycles, one at a time; after
each the user measures the robot's pose (x cm, y cm, heading degrees) and types
it in. The first pose of a behaviour is asked before its first cycle, and each
end pose is the next cycle's start, so N cycles take N + 1 measurements. Every
row is added to the observations CSV at once (rewritten atomically), so an
interrupted session keeps what was measured.

On ``--port sim`` nobody needs to measure: the virtual robot walks in an empty
room and its poses are read from the simulation, which lets the whole path
(gait tables, link, virtual board, fit) be checked against the simulator's gait.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path

from dogbot.atomic import check_target, write_text
from dogbot.errors import ConfigError
from dogbot.hardware.calibrate import COLUMNS, content_lines
from dogbot.hardware.connect import SIM_PORT, open_robot
from dogbot.hardware.safety import stop_report
from dogbot.interrupt import check_interrupt, deferred_interrupts, interruptible
from dogbot.maze.model import Goal, Maze
from dogbot.robot import Pose
from dogbot.sim.gait import SHIPPED_GAIT, GaitModel
from dogbot.sim.simulator import MazeSim
from dogbot.validation import read_text

Ask = Callable[[str], str]
"""Asks the user a question; KeyboardInterrupt when they press Ctrl-C instead of answering."""
Say = Callable[[str], None]
PoseDeg = tuple[float, float, float]  # x cm, y cm, heading degrees, as written in the CSV

ROOM = Maze("calibration room", "empty, 40 m square", 4000.0, 4000.0, (), Pose(2000.0, 2000.0, math.pi / 2), Goal(0.0, 0.0, 1.0))
"""Where the virtual robot calibrates: far from any wall for hundreds of cycles."""


def parse_pose(text: str) -> PoseDeg | None:
    """``"12.5 30 90"`` (or comma-separated) -> the pose; None if it is not three numbers."""
    parts = text.replace(",", " ").split()
    if len(parts) != 3:
        return None
    try:
        x, y, heading = (float(p) for p in parts)
    except ValueError:
        return None
    return (x, y, heading) if all(math.isfinite(v) for v in (x, y, heading)) else None


def _ask_pose(ask: Ask, say: Say, question: str) -> PoseDeg:
    while True:
        pose = parse_pose(ask(question))
        if pose is not None:
            return pose
        say("  three numbers please: x cm, y cm, heading degrees (e.g. 120 35.5 90)")


def measure(
    port: str,
    observations_csv: str | Path,
    behaviours: Sequence[str],
    cycles: int,
    *,
    ask: Ask,
    say: Say,
    gait: GaitModel = SHIPPED_GAIT,
    seed: int = 0,
) -> int:
    """Run ``cycles`` cycles of each behaviour; append one CSV row per cycle. Returns the rows written."""
    # Before the file is read or the robot walks: a FIFO would block the read, and a
    # target that cannot take the rows would fail only after the first cycle.
    path = check_target(observations_csv)
    text = read_text(path) if path.exists() else ""
    if text and not text.endswith("\n"):
        text += "\n"  # a hand-edited file without a final newline: new rows start on a line of their own
    lines = content_lines(text)
    if not lines:
        text += ",".join(COLUMNS) + "\n"  # new, empty, or comments only: the rows need their header
    if port == SIM_PORT and lines[1:]:
        # Simulated cycles appended to measured ones would be fitted together as one robot.
        raise ConfigError("already holds observations; --port sim records simulated cycles only into a new file",
                          source=path)
    written = 0
    # Signals wait for a safe point (pymunk on --port sim would swallow them, and a strobe must
    # not be cut short); only a prompt, which waits on the user, takes Ctrl-C at once.
    # deferred_interrupts outermost: a second Ctrl-C must not cut stop_report's line short.
    with deferred_interrupts(), stop_report(port, say) as bodies, \
            open_robot(port, lambda: MazeSim(ROOM, gait), sim_speed=0) as robot:
        bodies.append(robot.body)
        board = robot.board

        def pose(question: str) -> PoseDeg:
            if board is None:
                with interruptible():
                    return _ask_pose(ask, say, question)
            x, y, heading = board.pose()
            return round(x, 2), round(y, 2), round(math.degrees(heading) % 360, 2)

        try:
            robot.body.reset(seed)  # inside: a link lost here still ends with the STOP
            for behaviour in behaviours:
                say(f"{behaviour}: {cycles} cycles" + ("" if board else "; place the robot with room to walk"))
                start = pose(f"{behaviour} start pose (x y heading)")
                for cycle in range(1, cycles + 1):
                    check_interrupt()  # a signal taken during the pose prompt: no swing after it
                    robot.body.step(behaviour)
                    end = pose(f"{behaviour} after cycle {cycle}/{cycles} (x y heading)")
                    text += ",".join([behaviour, *(f"{v:g}" for v in (*start, *end))]) + "\n"
                    write_text(path, text)
                    written += 1
                    start = end
                    check_interrupt()
        finally:
            robot.body.halt()
    say(f"{written} cycles recorded in {path} ({'simulated' if port == SIM_PORT else 'measured'})")
    return written
