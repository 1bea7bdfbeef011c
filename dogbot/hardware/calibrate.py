"""Gait calibration: fit each behaviour's step length and rotation from measured poses.

The paper built its simulator's mapping function from the real robot's
measured walking speed and inclined angle. Here the user runs each behaviour
for one cycle N times, writes the start and end poses into a CSV::

    behaviour,x0,y0,heading0,x1,y1,heading1
    FORW,50.0,30.0,90.0,48.4,41.9,83.1

(cm; headings in degrees counter-clockwise from +x unless ``radians``), and
gets back the ``robot:`` block of an experiment config with each behaviour's
mean and spread. Blank lines and lines starting with ``#`` are skipped.

The fit inverts the simulator's motion model: one cycle turns by ``turn`` at
a constant rate while moving ``step`` along the current heading, an arc whose
chord has length ``step * sinc(turn / 2)`` and points along the start heading
plus ``turn / 2``. So ``turn`` is the wrapped heading change and ``step`` the
displacement projected on that chord direction, divided by the sinc.
"""

from __future__ import annotations

import csv
import math
import statistics
from dataclasses import dataclass
from pathlib import Path

import pydantic
import yaml

from dogbot.atomic import write_text
from dogbot.config import RobotConfig
from dogbot.errors import ConfigError
from dogbot.validation import config_error_from, read_text
from dogbot.vocabulary import ACTIONS

COLUMNS = ("behaviour", "x0", "y0", "heading0", "x1", "y1", "heading1")


@dataclass(frozen=True)
class Observation:
    behaviour: str
    start: tuple[float, float, float]  # x cm, y cm, heading rad
    end: tuple[float, float, float]
    robot: int = 0
    """Which robot walked the cycle: a real robot's cycles are all one robot's; the twin's
    noise seeds are robots of their own."""


@dataclass(frozen=True)
class Estimate:
    """A mean and a standard deviation, each with its standard error."""

    mean: float
    mean_se: float
    sd: float
    sd_se: float


@dataclass(frozen=True)
class BehaviourFit:
    """``step`` and ``turn``: the mean over all cycles and the spread from cycle to cycle
    of one robot (pooled over the robots); ``build_step_sd`` and ``build_turn_sd``: the
    spread of the robots' means (0 with one robot)."""

    behaviour: str
    n: int
    step: Estimate
    turn: Estimate
    robots: int = 1
    build_step_sd: float = 0.0
    build_turn_sd: float = 0.0


def wrap(angle: float) -> float:
    """An angle in (-pi, pi]."""
    wrapped = math.remainder(angle, math.tau)
    return math.pi if wrapped == -math.pi else wrapped


def cycle_motion(start: tuple[float, float, float], end: tuple[float, float, float]) -> tuple[float, float]:
    """(step cm, turn rad) of one cycle from its start and end poses."""
    turn = wrap(end[2] - start[2])
    half = turn / 2
    chord_heading = start[2] + half
    along = (end[0] - start[0]) * math.cos(chord_heading) + (end[1] - start[1]) * math.sin(chord_heading)
    sinc = math.sin(half) / half if half else 1.0
    return along / sinc, turn


def arc_end(start: tuple[float, float, float], step: float, turn: float) -> tuple[float, float, float]:
    """Where a cycle of ``step`` and ``turn`` ends from ``start``: the inverse of ``cycle_motion``."""
    half = turn / 2
    chord = step * (math.sin(half) / half if half else 1.0)
    heading = start[2] + half
    return start[0] + chord * math.cos(heading), start[1] + chord * math.sin(heading), start[2] + turn


def content_lines(text: str) -> list[tuple[int, str]]:
    """(line number, line) of a CSV's header and rows: blank lines and ``#`` comments skipped,
    and a leading byte-order mark dropped (spreadsheets write one when they export UTF-8)."""
    text = text.removeprefix("\ufeff")
    return [(n, line) for n, line in enumerate(text.splitlines(), 1) if line.strip() and not line.lstrip().startswith("#")]


def read_observations(path: str | Path, *, radians: bool = False) -> list[Observation]:
    """Parse the CSV; any bad row is a one-line ConfigError naming the file and row."""
    path = Path(path)
    lines = content_lines(read_text(path))
    if not lines:
        raise ConfigError(f"no header; expected the columns {','.join(COLUMNS)}", source=path)
    rows = csv.reader(line for _, line in lines)
    header = [c.strip().lower() for c in next(rows)]
    if tuple(header) != COLUMNS:
        raise ConfigError(f"row {lines[0][0]}: expected the header {','.join(COLUMNS)}, got {','.join(header)}", source=path)
    unit = 1.0 if radians else math.pi / 180
    observations = []
    for (number, _), row in zip(lines[1:], rows):
        observations.append(_observation(path, number, row, unit))
    if not observations:
        raise ConfigError("no observations after the header", source=path)
    return observations


def _observation(path: Path, number: int, row: list[str], unit: float) -> Observation:
    where = f"row {number}"
    if len(row) != len(COLUMNS):
        raise ConfigError(f"{where}: expected {len(COLUMNS)} values, got {len(row)}", source=path)
    behaviour = row[0].strip().upper()
    if behaviour not in ACTIONS:
        raise ConfigError(f"{where}: behaviour: expected one of {', '.join(ACTIONS)}, got {row[0].strip()!r}", source=path)
    values = []
    for column, cell in zip(COLUMNS[1:], row[1:]):
        try:
            value = float(cell)
        except ValueError:
            raise ConfigError(f"{where}: {column}: not a number: {cell.strip()!r}", source=path) from None
        if not math.isfinite(value):
            raise ConfigError(f"{where}: {column}: not a finite number: {cell.strip()!r}", source=path)
        values.append(value)
    x0, y0, h0, x1, y1, h1 = values
    observation = Observation(behaviour, (x0, y0, h0 * unit), (x1, y1, h1 * unit))
    if not all(math.isfinite(v) for v in cycle_motion(observation.start, observation.end)):
        # Finite poses can still overflow in the difference (1e308 to -1e308).
        raise ConfigError(f"{where}: the cycle's step is not a finite number; are the poses in cm?", source=path)
    return observation


def _estimate(values: list[float]) -> Estimate:
    n = len(values)
    sd = statistics.stdev(values)
    return Estimate(statistics.fmean(values), sd / math.sqrt(n), sd, sd / math.sqrt(2 * (n - 1)))


def _split(by_robot: list[list[float]]) -> tuple[Estimate, float]:
    """The values' mean with the cycle-to-cycle spread pooled within the robots, and the
    spread of the robots' true means (one-way random effects: the variance of the robots'
    sample means less what their own cycles' spread puts into it, at least 0)."""
    if len(by_robot) == 1:
        return _estimate(by_robot[0]), 0.0
    values = [v for robot in by_robot for v in robot]
    n, robots = len(values), len(by_robot)
    means = [statistics.fmean(robot) for robot in by_robot]
    within = math.sqrt(sum((v - m) ** 2 for robot, m in zip(by_robot, means) for v in robot) / (n - robots))
    between = statistics.variance(means) - within**2 * statistics.fmean(1 / len(robot) for robot in by_robot)
    build = math.sqrt(max(between, 0.0))
    mean_se = math.sqrt(build**2 / robots + within**2 / n)
    return Estimate(statistics.fmean(values), mean_se, within, within / math.sqrt(2 * (n - robots))), build


def fit(observations: list[Observation], source: str | Path = "observations") -> list[BehaviourFit]:
    """One fit per behaviour that has observations, in ``ACTIONS`` order."""
    fits = []
    for behaviour in ACTIONS:
        mine = [o for o in observations if o.behaviour == behaviour]
        if not mine:
            continue
        by_robot: dict[int, list[tuple[float, float]]] = {}
        for o in mine:
            by_robot.setdefault(o.robot, []).append(cycle_motion(o.start, o.end))
        if len(mine) - len(by_robot) < 1:
            raise ConfigError(f"{behaviour}: one observation cannot give a spread; measure at least 2 cycles", source=source)
        step, build_step = _split([[m[0] for m in robot] for robot in by_robot.values()])
        turn, build_turn = _split([[m[1] for m in robot] for robot in by_robot.values()])
        fits.append(BehaviourFit(behaviour, len(mine), step, turn, len(by_robot), build_step, build_turn))
    return fits


def robot_block(fits: list[BehaviourFit], source: str, *, made_by: str = "dogbot calibrate") -> str:
    """The ``robot:`` YAML block, checked against the config schema before it is returned.
    ``made_by`` names the command in its header (``dogbot twin gaits`` fits the twin's cycles)."""
    command = f"{made_by} {source}".strip()
    lines = [f"# Gait calibrated by `{command}`; behaviours not listed keep their defaults.", "robot:", "  gait:"]
    for f in fits:
        lines += [
            f"    {f.behaviour}:  # {f.n} cycles",
            f"      step: {f.step.mean:.4f}  # cm, +- {f.step.mean_se:.4f} (standard error)",
            f"      turn: {f.turn.mean:.6f}  # rad, +- {f.turn.mean_se:.6f}",
            f"      step_sd: {f.step.sd:.4f}  # +- {f.step.sd_se:.4f}",
            f"      turn_sd: {f.turn.sd:.6f}  # +- {f.turn.sd_se:.6f}",
        ]
        if f.robots > 1:
            lines += [
                f"      build_step_sd: {f.build_step_sd:.4f}  # robot to robot, over {f.robots} robots",
                f"      build_turn_sd: {f.build_turn_sd:.6f}",
            ]
    text = "\n".join(lines) + "\n"
    try:  # never write a block the config rejects
        RobotConfig.model_validate(yaml.safe_load(text)["robot"])
    except pydantic.ValidationError as error:  # a gait too fast to simulate
        raise ConfigError(f"the fitted gait is refused: {config_error_from(error, source).message}", source=source) from None
    return text


def summary(fits: list[BehaviourFit]) -> list[str]:
    """A table of the fits with their uncertainties, turns also in degrees."""
    out = [f"{'behaviour':<9} {'n':>3}  {'step cm (mean, sd)':<28}  turn rad (mean, sd)"]
    for f in fits:
        step = f"{f.step.mean:7.2f}+-{f.step.mean_se:.2f}  sd {f.step.sd:.2f}+-{f.step.sd_se:.2f}"
        turn = f"{f.turn.mean:+.4f}+-{f.turn.mean_se:.4f} ({math.degrees(f.turn.mean):+.1f} deg)  sd {f.turn.sd:.4f}+-{f.turn.sd_se:.4f}"
        out.append(f"{f.behaviour:<9} {f.n:>3}  {step:<28}  {turn}")
    missing = [b for b in ACTIONS if b not in {f.behaviour for f in fits}]
    if missing:
        out.append(f"no observations of {', '.join(missing)}: the config keeps their defaults")
    return out


def calibrate(observations_csv: str | Path, out: str | Path | None = None, *, radians: bool = False) -> tuple[list[BehaviourFit], str, list[str]]:
    """Fit ``observations_csv``; write the robot block to ``out`` if given.
    Returns the fits, the YAML block and the summary lines."""
    observations = read_observations(observations_csv, radians=radians)
    fits = fit(observations, observations_csv)
    try:
        block = robot_block(fits, Path(observations_csv).name)
    except ConfigError as error:  # most likely poses measured in mm
        raise ConfigError(f"{error.message}; are the poses in cm?", source=observations_csv) from None
    if out is not None:
        write_text(out, block)
    return fits, block, summary(fits)
