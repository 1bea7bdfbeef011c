"""``dogbot twin gaits``: each behaviour measured in the twin, and the ``robot.gait`` block it gives.

The table prints each behaviour's per-cycle dx, dy (cm, body frame) and dyaw
(rad) with their standard deviations, the largest roll and pitch, falls and
the share of airborne frames in which a swinging foot dragged, and how far
the feet reach sideways and ahead, beside the touch bars' reach. ``--out``
fits the simulator's arc model to the same cycles with ``dogbot calibrate``'s
own fit (every twin cycle is an observed start and end pose), so the block
has the shape and meaning of a calibrated one; ``--json`` writes the table.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

from dogbot.atomic import write_json, write_text
from dogbot.errors import ConfigError
from dogbot.hardware.calibrate import Observation, fit, robot_block
from dogbot.robot import SENSOR_SEGMENTS
from dogbot.twin.gaits import BehaviourGait, measure
from dogbot.twinlab.settings import twin_settings
from dogbot.vocabulary import ACTIONS


def bar_reach() -> tuple[float, float]:
    """How far the side bars (TS2, TS4) and the front bar (TS1) reach from the centre, cm."""
    def far(name: str, axis: int) -> float:
        segment = SENSOR_SEGMENTS[name]
        return max(abs(segment[axis]), abs(segment[axis + 2])) + segment[4]

    return min(far("TS2", 1), far("TS4", 1)), far("TS1", 0)


def table(gaits: dict[str, BehaviourGait]) -> list[str]:
    lines = [f"{'behaviour':<9} {'dx cm':>13} {'dy cm':>13} {'dyaw rad':>16} {'roll':>5} {'pitch':>5} {'falls':>5} {'drag':>6}"
             f" {'feet side':>9} {'ahead':>5}"]
    for name, gait in gaits.items():
        s = gait.summary()
        lines.append(
            f"{name:<9} {s['dx']:+6.2f} sd {s['dx_sd']:4.2f} {s['dy']:+6.2f} sd {s['dy_sd']:4.2f} "
            f"{s['dyaw']:+7.3f} sd {s['dyaw_sd']:5.3f} {s['max_roll_deg']:5.1f} {s['max_pitch_deg']:5.1f} "
            f"{s['falls']:>5} {s['drag']:6.1%} {s['side_reach_cm']:9.1f} {s['front_reach_cm']:5.1f}"
        )
    side, front = bar_reach()
    lines.append(f"the touch bars reach {side:.1f} cm to the side and {front:.1f} cm ahead")
    past = {
        "side bars": (max(gait.side_reach_cm for gait in gaits.values()) - side, "along the robot's side"),
        "front bar": (max(gait.front_reach_cm for gait in gaits.values()) - front, "ahead"),
    }
    for bar, (beyond, where) in past.items():
        if beyond > 0:
            lines.append(f"the feet reach {beyond:.1f} cm past the {bar}: a wall {where} meets a foot before the {bar}")
    return lines


def gait_block(gaits: dict[str, BehaviourGait], source: str) -> str:
    """The ``robot:`` block with each behaviour's step and turn, fitted as ``dogbot calibrate`` fits."""
    observations = [Observation(name, start, end, robot)
                    for name, gait in gaits.items() for (start, end), robot in zip(gait.cycles, gait.robots)]
    return robot_block(fit(observations, source), source, made_by="dogbot twin gaits")


def gaits_command(
    config_file: str | Path | None,
    *,
    cycles: int = 100,
    seeds: int = 5,
    settings: Sequence[str] = (),
    behaviours: Sequence[str] = ACTIONS,
    out: str | Path | None = None,
    json_out: str | Path | None = None,
    echo: Callable[[str], object] = print,
) -> dict[str, BehaviourGait]:
    twin, seed, source = twin_settings(config_file, settings)
    gaits = measure(twin, behaviours=behaviours, cycles=cycles, seeds=seeds, seed=seed)
    echo(f"{cycles} cycles x {seeds} noise seeds per behaviour ({source or 'the twin defaults'}; seed {seed})")
    echo("\n".join(table(gaits)))
    if out is not None or json_out is not None:
        _refuse_unmeasured(gaits, source)
    if out is not None:
        write_text(out, gait_block(gaits, source))
        echo(f"wrote {out}")
    if json_out is not None:
        write_json(json_out, {name: gait.summary() for name, gait in gaits.items()})
        echo(f"wrote {json_out}")
    return gaits


def _refuse_unmeasured(gaits: dict[str, BehaviourGait], source: str) -> None:
    """A behaviour whose every cycle fell has no motion to fit or summarise: say so, rather than
    write a gait that leaves it at its default, or NaN into JSON."""
    for name, gait in gaits.items():
        if len(gait.cycles) < 2:
            raise ConfigError(f"{name}: {len(gait.cycles)} cycles without a fall ({gait.falls} falls): "
                              "nothing to write; change the twin's settings or measure more cycles",
                              source=source or "the twin defaults")
