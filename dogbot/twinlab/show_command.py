"""``dogbot twin show``: walk a few cycles of one behaviour in the twin and draw them (and film them)."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path

from dogbot.atomic import write_bytes
from dogbot.twin.gaits import WARMUP_CYCLES, episode_seeds
from dogbot.twin.model import build_model
from dogbot.twin.render import Filmer
from dogbot.twin.trace import Trace
from dogbot.twin.walker import FrameRecord, Walker
from dogbot.twinlab.settings import twin_settings
from dogbot.viz.draw import picture_format
from dogbot.viz.twin import draw_twin


def show_command(
    config_file: str | Path | None,
    *,
    behaviour: str,
    out: str | Path,
    cycles: int = 4,
    gif: str | Path | None = None,
    settings: Sequence[str] = (),
    echo: Callable[[str], object] = print,
) -> None:
    picture_format(out)  # refuse a bad extension before walking
    twin, seed, _ = twin_settings(config_file, settings)
    walker = Walker(build_model(twin))
    trace = Trace(walker)
    filmer = Filmer(walker) if gif is not None else None

    def on_frame(record: FrameRecord) -> None:
        trace(record)
        if filmer is not None:
            filmer(record)

    walker.reset(episode_seeds(seed, 1)[0])
    for _ in range(WARMUP_CYCLES):
        walker.cycle(behaviour)
    walker.on_frame = on_frame
    for _ in range(cycles):
        trace.mark_cycle()
        walker.cycle(behaviour)
    trace.mark_cycle()
    x, y, _ = walker.pose()
    x0, y0, _ = trace.poses[0]
    # Headings are wrapped to (-pi, pi]: add up the frame-to-frame turns, or a turn past
    # half a revolution would come out with the wrong sign.
    turned = sum(math.remainder(b[2] - a[2], math.tau) for a, b in zip(trace.poses, trace.poses[1:]))
    echo(f"{behaviour}: {cycles} cycles, {walker.time:.2f} s: moved {x - x0:+.1f}, {y - y0:+.1f} cm, turned {turned:+.3f} rad"
         + (" (fell)" if walker.fell else ""))
    echo(f"wrote {draw_twin(trace, behaviour, out)}")
    if filmer is not None:
        write_bytes(gif, filmer.gif_bytes())
        filmer.close()
        echo(f"wrote {gif}")
