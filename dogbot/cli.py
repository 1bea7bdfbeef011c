"""The ``dogbot`` command: a thin click layer over the library.

Every command parses its arguments, calls one library function and turns a
``DogbotError`` into a one-line ``click.ClickException`` (exit 1). No logic
lives here.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any, TypeVar

import click

from dogbot import __version__
from dogbot.errors import DogbotError
from dogbot.hardware.protocol import BOOT_BAUDS, LEGS
from dogbot.limits import MAX_EPISODES, MAX_GENERATIONS, MAX_MAZES, MAX_STEPS, MAX_TRIALS, MAX_WORKERS
from dogbot.vocabulary import ACTIONS, BODIES

F = TypeVar("F", bound=Callable[..., Any])

CONTEXT_SETTINGS = {"help_option_names": ["-h", "--help"]}


def domain_errors(func: F) -> F:
    """Turn a DogbotError raised by the library into click's one-line error.

    An ``OSError`` that escaped the library (a file or device it did not wrap)
    becomes the same one line, naming the path and the reason, never a traceback.
    """

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return func(*args, **kwargs)
        except DogbotError as error:
            exception = click.ClickException(str(error))
            exception.exit_code = getattr(error, "exit_code", 1)
            raise exception from None
        except OSError as error:
            where = f"{error.filename}: " if error.filename is not None else ""
            raise click.ClickException(f"{where}{error.strerror or error}") from None

    return wrapper  # type: ignore[return-value]


@click.group(context_settings=CONTEXT_SETTINGS)
@click.version_option(__version__, prog_name="dogbot")
def main() -> None:
    """Evolve maze-walking programs for a behaviour-based four-legged robot."""


@main.group()
def maze() -> None:
    """Inspect maze files."""


@maze.command("show")
@click.argument("maze_files", metavar="MAZE...", nargs=-1, required=True, type=click.Path())
@click.option("--out", "-o", type=click.Path(dir_okay=False), help="Picture to write: .png, .svg, .pdf or .jpg "
              "(default: <maze>.png, or mazes.png for a set, in the current folder).")
@domain_errors
def maze_show(maze_files: tuple[str, ...], out: str | None) -> None:
    """Draw a maze's walls, start pose and goal to a picture; several mazes, or a folder of
    them, as a grid of small pictures.

    MAZE is a maze file, a folder of them, or the name of a shipped one (maze1, maze2, maze3)."""
    from dogbot.viz.maze import show_mazes

    written, warnings = show_mazes(maze_files, out)
    for warning in warnings:
        click.echo(f"Warning: {warning}", err=True)
    click.echo(f"wrote {written}")


@maze.command("generate")
@click.option("--seed", type=click.IntRange(min=0), required=True, help="The maze's seed (the first, with --count).")
@click.option("--cols", type=int, required=True, help="Cells across.")
@click.option("--rows", type=int, required=True, help="Cells up.")
@click.option("--cell", type=float, default=70.0, show_default=True, help="Cell side (cm).")
@click.option("--fillet", type=float, default=10.0, show_default=True, help="Legs of the diagonal in each concave corner (cm).")
@click.option("--goal-radius", type=float, default=25.0, show_default=True, help="The goal circle's radius (cm).")
@click.option("--posts", type=float, default=0.0, show_default=True,
              help="The share of through cells (corridors) given a post: a short wall across, off a side wall.")
@click.option("--post-offset", type=float, default=10.0, show_default=True, help="A post's gap from its wall's face (cm).")
@click.option("--post-length", type=float, default=10.0, show_default=True, help="A post's length across the corridor (cm).")
@click.option("--count", type=int, help="Write this many mazes, seeds SEED, SEED+1, ..., into the folder --out.")
@click.option("--out", "-o", type=click.Path(), help="The maze file (default: print it), or with --count the folder.")
@domain_errors
def maze_generate(seed, cols, rows, cell, fillet, goal_radius, posts, post_offset, post_length, count,  # type: ignore[no-untyped-def]
                  out) -> None:
    """Generate a perfect grid maze (randomised depth-first search): the same seed, the same file."""
    from dogbot.maze.generate import MazeParameters
    from dogbot.maze.generate_command import generate_command

    parameters = MazeParameters(seed, cols, rows, cell, fillet, goal_radius, posts, post_offset, post_length)
    written = generate_command(parameters, count=count, out=out)
    if isinstance(written, str):
        click.echo(written, nl=False)
        return
    for path in written if len(written) <= 3 else [*written[:2], None, written[-1]]:
        click.echo(f"wrote {path}" if path is not None else f"... ({len(written)} mazes)")


@main.command()
@click.argument("config_file", required=False, type=click.Path(dir_okay=False), metavar="[CONFIG_FILE|NAME]")
@click.option("--out", type=click.Path(file_okay=False), help="Run folder (default: runs/<name>-<seed>-<timestamp>/).")
@click.option("--seed", type=click.IntRange(min=0), help="Override the config's seed.")
@click.option("--generations", type=click.IntRange(min=0, max=MAX_GENERATIONS), help="Override evolution.generations.")
@click.option("--workers", type=click.IntRange(min=1, max=MAX_WORKERS), help="Evaluation processes (default: all cores).")
@click.option("--resume", type=click.Path(file_okay=False, exists=True), help="Continue the stopped run in this folder.")
@click.option("--set", "settings", multiple=True, metavar="KEY=VALUE", help="Override a config value, e.g. gp.offspring=1000.")
@click.option("--scheduler", metavar="ADDRESS", help="Evaluate on this Dask scheduler, e.g. tcp://host:8786.")
@click.option("--quiet", "-q", is_flag=True, help="Print only the final summary.")
@domain_errors
def evolve(config_file, out, seed, generations, workers, resume, settings, scheduler, quiet) -> None:  # type: ignore[no-untyped-def]
    """Evolve a program that walks the robot out of the maze.

    CONFIG_FILE is a config file, or the name of a shipped one (maze1, maze2, maze3, ...)."""
    from dogbot.evolve.command import evolve_command

    if (config_file is None) == (resume is None):
        raise click.UsageError("give a CONFIG_FILE, or --resume DIR (not both)")
    if resume and (out or seed is not None or settings):
        raise click.UsageError("--resume continues a run as it was configured: --out, --seed and --set do not apply")
    evolve_command(config_file, out=out, seed=seed, generations=generations, workers=workers,
                   resume=resume, settings=settings, scheduler=scheduler, quiet=quiet, echo=click.echo)


@main.command()
@click.argument("directory", type=click.Path(file_okay=False))
@domain_errors
def init(directory: str) -> None:
    """Copy the example configs, mazes and calibration into DIRECTORY to start from (files there are kept)."""
    from dogbot.resources import init_examples

    written, kept = init_examples(directory)
    for path in written:
        click.echo(f"wrote {path}")
    for path in kept:
        click.echo(f"kept {path} (already there)")
    click.echo(f"next: cd {directory} && dogbot evolve configs/maze1.yaml")


# The remaining commands: each a thin wrapper over its package's library.


def _seeds(ctx: click.Context, param: click.Parameter, value: str) -> list[int]:
    from dogbot.study.seeds import parse_seeds

    try:
        return parse_seeds(value)
    except ValueError as error:
        raise click.BadParameter(str(error)) from None


@main.command()
@click.argument("config_files", metavar="CONFIG...", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option("--seeds", required=True, callback=_seeds, help="Seeds: 0-19, 0,3,7 or 5.")
@click.option("--out", type=click.Path(file_okay=False), help="Sweep folder (default: runs/sweep-<configs>/).")
@click.option("--workers", type=click.IntRange(min=1, max=MAX_WORKERS), help="Runs at a time, each in its own process (default: all cores).")
@click.option("--set", "settings", multiple=True, metavar="KEY=VALUE", help="Override a config value in every run.")
@click.option("--generations", type=click.IntRange(min=0, max=MAX_GENERATIONS),
              help="Override evolution.generations in every run.")
@click.option("--scheduler", metavar="ADDRESS", help="Send whole runs to this Dask scheduler (workers share --out).")
@click.option("--quiet", "-q", is_flag=True, help="No progress view; print only the summary.")
@domain_errors
def sweep(config_files, seeds, out, workers, settings, generations, scheduler, quiet) -> None:  # type: ignore[no-untyped-def]
    """One evolution per CONFIG and seed; run it again to continue a stopped sweep."""
    from dogbot.study.command import sweep_command

    sweep_command(config_files, seeds=seeds, out=out, workers=workers, settings=settings, generations=generations,
                  scheduler=scheduler, quiet=quiet, echo=click.echo)


@main.command()
@click.argument("method", type=click.Choice(["random", "qlearning", "ppo"]))
@click.argument("config_file", required=False, type=click.Path(dir_okay=False), metavar="[CONFIG_FILE|NAME]")
@click.option("--episodes", type=click.IntRange(min=1, max=MAX_EPISODES),
              help="Episode budget (default: what the config's evolution could spend, (population + generations x offspring) x trials x mazes per trial).")
@click.option("--seed", type=click.IntRange(min=0), help="Override the config's seed.")
@click.option("--out", type=click.Path(file_okay=False), help="Run folder (default: runs/<name>-<method>-<seed>-<timestamp>/).")
@click.option("--resume", type=click.Path(file_okay=False, exists=True), help="Continue the stopped run in this folder.")
@click.option("--set", "settings", multiple=True, metavar="KEY=VALUE", help="Override a config value, e.g. evolution.trials=5.")
@click.option("--quiet", "-q", is_flag=True, help="Print only the final summary.")
@domain_errors
def baseline(method, config_file, episodes, seed, out, resume, settings, quiet) -> None:  # type: ignore[no-untyped-def]
    """Learn a program with a baseline method on the same maze and noise as evolution.

    random: random 64-entry tables; qlearning: tabular Q-learning over the 64 readings (the gym extra);
    ppo: Stable-Baselines3 PPO on the CPU (the rl extra). The run folder's best.json is a strict program."""
    from dogbot.baseline.command import baseline_command

    if (config_file is None) == (resume is None):
        raise click.UsageError("give a CONFIG_FILE, or --resume DIR (not both)")
    if resume and (out or seed is not None or episodes is not None or settings):
        raise click.UsageError("--resume continues a run as it was configured: --out, --seed, --episodes and --set do not apply")
    baseline_command(method, config_file, episodes=episodes, seed=seed, out=out, resume=resume, quiet=quiet,
                     echo=click.echo, settings=settings)


@main.command()
@click.argument("directories", metavar="DIR...", nargs=-1, required=True, type=click.Path(file_okay=False, exists=True))
@click.option("--out", "-o", type=click.Path(dir_okay=False),
              help="Markdown report (default: report.md in the first DIR); the CSV and PNGs go beside it.")
@click.option("--budget", type=click.IntRange(min=1), help="Also count the runs solved within this many episodes (equal budgets).")
@domain_errors
def report(directories, out, budget) -> None:  # type: ignore[no-untyped-def]
    """Compare the runs under DIR... by config and method: success, Koza's effort, plots."""
    from dogbot.study.report import build_report

    for path in build_report(directories, out, warn=click.echo, budget=budget):
        click.echo(f"wrote {path}")


def bootstrap_options(board: str, build_only: str, out: str) -> Callable[[F], F]:
    """The options every command that loads a board through bootstrap mode shares."""

    def add(func: F) -> F:
        for option in reversed([
            click.option("--port", help=f"Serial port or pyserial URL of {board} in bootstrap mode (e.g. /dev/ttyUSB0)."),
            click.option("--baud", type=click.Choice([str(b) for b in BOOT_BAUDS]), default=str(BOOT_BAUDS[0]),
                         show_default=True, help="Bootstrap speed: 7812 (8 MHz crystal), or the ROM's 1200 "
                         "fallback (for USB adapters that cannot make 7812)."),
            click.option("--retries", type=click.IntRange(min=0), default=3, show_default=True, help="Retries per block."),
            click.option("--enable-cop", is_flag=True, help="Also clear NOCOP in CONFIG so the COP watchdog runs (once per board)."),
            click.option("--build-only", is_flag=True, help=build_only),
            click.option("--out", type=click.Path(file_okay=False), help=out),
        ]):
            func = option(func)
        return func

    return add


@main.command("flash-legs")
@click.option("--leg", type=click.Choice([*LEGS, "all"]), default="all", show_default=True,
              help="Which board this is; 'all' walks through the four boards one at a time.")
@bootstrap_options("the board", "Assemble the images into --out and exit (no port).",
                   "With --build-only: directory for the S19 files.")
@domain_errors
def flash_legs(port, leg, baud, retries, enable_cop, build_only, out) -> None:  # type: ignore[no-untyped-def]
    """Load the leg firmware into the 68HC11 boards through bootstrap mode."""
    from pathlib import Path

    from dogbot.flash.legs import build_only as build_images
    from dogbot.flash.legs import flash_legs as flash

    if build_only != bool(out):
        raise click.UsageError("--build-only and --out DIR go together")
    if build_only:
        for path in build_images(Path(out)):
            click.echo(f"wrote {path}")
        return
    flash(port, leg, int(baud), retries=retries, cop=enable_cop, ask=wait_for_enter, say=click.echo)


def wait_for_enter(text: str) -> None:
    """Wait for Enter before the next step at a board. Ctrl-C or the end of the input stops the
    command (``Aborted!``, exit 1). Not ``click.pause``: it returns on Ctrl-C, on any key, and at once
    without a terminal, and the next board would be flashed as the wrong leg."""
    click.prompt(text, default="", show_default=False, prompt_suffix=" ")


@main.command("flash-brain")
@click.argument("best", metavar="BEST")
@bootstrap_options("the brain board", "Write the image to --out DIR/brain.s19 and exit (no port).",
                   "With --build-only: directory for brain.s19.")
@click.option("--maze", type=click.Path(dir_okay=False), metavar="FILE|NAME",
              help="The maze the robot will walk, for its step limit (default: the program's own, beside BEST).")
@domain_errors
def flash_brain(best, port, baud, retries, enable_cop, build_only, out, maze) -> None:  # type: ignore[no-untyped-def]
    """Build the brain image for BEST (best.json, hall_of_fame.json#N counted from 0, or a run folder) and flash the brain board."""
    from dogbot.brain.flash import flash_brain as run_flash

    if build_only and not out:
        raise click.UsageError("--build-only needs --out DIR")
    if not build_only and not port:
        raise click.UsageError("--port is required to flash (or use --build-only --out DIR)")
    run_flash(best, port, int(baud), build_only=build_only, out=out, maze=maze, retries=retries, cop=enable_cop,
              ask=wait_for_enter, say=click.echo)


def _sim_speed(value: float) -> float:
    # FloatRange lets NaN through, and a speed near 0 waits past the clock's end (an OverflowError).
    if math.isnan(value) or 0 < value < 1e-3:
        raise click.BadParameter(f"{value:g}: expected 0 (no waiting) or 0.001 to 1e6")
    return value


@main.command()
@click.argument("best", metavar="BEST")
@click.option("--port", help="Run on the robot: /dev/parportN, 'sim' for the virtual robot, "
              "'brain-sim' for the brain board's image in the emulator, 'twin' for the MuJoCo twin.")
@click.option("--seed", type=click.IntRange(min=0), help="Noise seed (default: the seed stored with the program).")
@click.option("--maze", type=click.Path(dir_okay=False), metavar="FILE|NAME",
              help="Replay in this maze, a file or a shipped maze's name (default: the program's own, beside BEST).")
@click.option("--out", "-o", type=click.Path(dir_okay=False), help="Picture of the path: .png, .svg, .pdf, .jpg, or .gif for an animation.")
@click.option("--steps", type=click.IntRange(min=1, max=MAX_STEPS), help="Override the episode's step limit.")
@click.option("--show", is_flag=True, help="Animate the episode in a window (needs a display).")
@click.option("--sim-speed", type=click.FloatRange(min=0, max=1e6), default=1.0, show_default=True,
              callback=lambda ctx, param, value: _sim_speed(value),
              help="With --port sim: times faster than real time, 0.001 to 1e6 (0: no waiting).")
@click.option("--trace", type=click.Path(dir_okay=False), help="With --port sim: append each latched word to this file.")
@domain_errors
def replay(best, port, seed, maze, out, steps, show, sim_speed, trace) -> None:  # type: ignore[no-untyped-def]
    """Replay BEST (best.json, hall_of_fame.json#N counted from 0, or a run folder) in the simulator or on the robot."""
    from dogbot.replay import replay as run_replay

    if trace and port != "sim":
        raise click.UsageError("--trace needs --port sim")
    run_replay(best, port=port, seed=seed, maze=maze, out=out, steps=steps, show=show, sim_speed=sim_speed, trace=trace,
               echo=click.echo)


@main.command()
@click.argument("best", metavar="[BEST|FILE#N]", required=False)
@click.option("--program", metavar="TOKENS", help='A hand-written program instead of BEST, e.g. "IF_OR SR TS1 LEFT FORW".')
@click.option("--config", "config_file", metavar="CONFIG", help="With --program: the config (a file or a shipped name, e.g. maze1).")
@click.option("--trials", type=click.IntRange(min=1, max=MAX_TRIALS), help="Episodes per maze (default: the run's evolution.validation.trials, 100).")
@click.option("--maze", "mazes", multiple=True, type=click.Path(dir_okay=False), metavar="FILE|NAME",
              help="Validate in this maze, a file or a shipped maze's name (repeatable; default: the program's own).")
@click.option("--set", "settings", multiple=True, metavar="KEY=VALUE", help="Change the config, e.g. robot.gait.FORW.turn=-0.16.")
@click.option("--out", "-o", type=click.Path(dir_okay=False),
              help="Draw the fan of all episodes' paths to this picture: .png, .svg, .pdf or .jpg.")
@click.option("--workers", type=click.IntRange(min=1, max=MAX_WORKERS), help="Episode processes (default 1; the numbers do not change).")
@click.option("--family", metavar="CONFIG", help="Validate in this maze family's unseen test mazes (a config file or shipped name).")
@click.option("--mazes", "test_mazes", type=click.IntRange(min=1, max=MAX_MAZES),
              help="With a maze family: how many test mazes (default: its evolution.validation.mazes).")
@click.option("--skip-mazes", type=click.IntRange(min=0, max=MAX_MAZES * 100), default=0,
              help="With a maze family: leave out its first N test mazes, e.g. the run's evolution.validation.mazes, "
                   "where its winner was chosen (default 0).")
@click.option("--body", "body_kind", type=click.Choice(BODIES),
              help="Run the episodes in the pymunk simulator or on the MuJoCo twin (the 'twin' extra); "
                   "default: the config's evolution.validation.body (sim unless it says twin).")
@click.option("--record", is_flag=True,
              help="With a maze family: store the figures in BEST (a run's best.json) as its held_out block, "
                   "which dogbot report compares across runs.")
@domain_errors
def validate(best, program, config_file, trials, mazes, settings, out, workers, family, test_mazes, skip_mazes,
             body_kind, record) -> None:  # type: ignore[no-untyped-def]
    """Re-run a program on fresh noise seeds: its success rate, steps to the goal and ways of failing.

    BEST is a best.json, hall_of_fame.json#N (entries counted from 0), a run folder or a shipped
    reference program's name; --program TOKENS --config CONFIG validates a hand-written program."""
    from dogbot.evolve.validate_command import validate_command

    if (best is None) == (program is None):
        raise click.UsageError("give BEST, or --program TOKENS (not both)")
    if (program is None) != (config_file is None):
        raise click.UsageError("--program and --config CONFIG go together (a program file carries its own config)")
    validate_command(best, program=program, config_file=config_file, trials=trials, mazes=mazes, settings=settings,
                     out=out, workers=workers, family=family, test_mazes=test_mazes, skip_mazes=skip_mazes,
                     body_kind=body_kind, record=record,
                     echo=click.echo)


@main.command()
@click.argument("observations", metavar="OBSERVATIONS.csv", type=click.Path(dir_okay=False))
@click.option("--out", "-o", type=click.Path(dir_okay=False), help="Write the robot: block here (default: print it).")
@click.option("--radians", is_flag=True, help="Headings in the CSV are radians (default: degrees).")
@click.option("--port", help="First run cycles on the robot (/dev/parportN or sim) and record the poses you measure.")
@click.option("--behaviour", "behaviours", multiple=True, type=click.Choice(ACTIONS),
              help="With --port: behaviours to run (default: all four).")
@click.option("--cycles", type=click.IntRange(min=2, max=MAX_STEPS), default=10, show_default=True, help="With --port: cycles per behaviour.")
@domain_errors
def calibrate(observations, out, radians, port, behaviours, cycles) -> None:  # type: ignore[no-untyped-def]
    """Fit each behaviour's step and turn from measured start/end poses."""
    from dogbot.hardware.calibrate_command import calibrate_command

    calibrate_command(observations, out=out, radians=radians, port=port, behaviours=behaviours, cycles=cycles,
                      ask=_ask, say=click.echo)


def _ask(question: str) -> str:
    """click's prompt turns Ctrl-C into Abort; the robot session's stop report wants the Ctrl-C."""
    try:
        return click.prompt(question, type=str)  # type: ignore[no-any-return]
    except click.Abort:
        raise KeyboardInterrupt from None


@main.group()
def twin() -> None:
    """The robot's body in MuJoCo (the twin extra): gait tables and pictures."""


@twin.command("gaits")
@click.argument("config_file", metavar="[CONFIG]", required=False, type=click.Path(dir_okay=False))
@click.option("--cycles", type=click.IntRange(min=2, max=MAX_STEPS), default=100, show_default=True, help="Measured cycles per behaviour and seed.")
@click.option("--seeds", type=click.IntRange(min=1, max=MAX_TRIALS), default=5, show_default=True, help="Noise seeds (servo offsets, foot friction).")
@click.option("--behaviour", "behaviours", multiple=True, type=click.Choice(ACTIONS), help="Behaviours to measure (default: all four).")
@click.option("--set", "settings", multiple=True, metavar="KEY=VALUE", help="Change the config, e.g. twin.servo.deg_per_unit=0.72.")
@click.option("--out", "-o", type=click.Path(dir_okay=False), help="Write the robot.gait block here.")
@click.option("--json", "json_out", type=click.Path(dir_okay=False), help="Write the table as JSON here.")
@domain_errors
def twin_gaits(config_file, cycles, seeds, behaviours, settings, out, json_out) -> None:  # type: ignore[no-untyped-def]
    """Measure each behaviour in the twin: dx, dy, dyaw per cycle, tilt, falls, dragging feet."""
    from dogbot.twinlab.gaits_command import gaits_command

    gaits_command(config_file, cycles=cycles, seeds=seeds, settings=settings, behaviours=tuple(behaviours) or ACTIONS,
                  out=out, json_out=json_out, echo=click.echo)


@twin.command("show")
@click.argument("config_file", metavar="[CONFIG]", required=False, type=click.Path(dir_okay=False))
@click.option("--behaviour", type=click.Choice(ACTIONS), default="FORW", show_default=True)
@click.option("--cycles", type=click.IntRange(min=1, max=MAX_STEPS), default=4, show_default=True)
@click.option("--out", "-o", type=click.Path(dir_okay=False), required=True, help="The picture: path and feet from above, leg angles over a cycle.")
@click.option("--gif", type=click.Path(dir_okay=False), help="Also film the robot walking (MuJoCo's offscreen renderer).")
@click.option("--set", "settings", multiple=True, metavar="KEY=VALUE", help="Change the config, e.g. twin.friction=0.5.")
@domain_errors
def twin_show(config_file, behaviour, cycles, out, gif, settings) -> None:  # type: ignore[no-untyped-def]
    """Draw a few cycles of one behaviour in the twin (and film them with --gif)."""
    from dogbot.twinlab.show_command import show_command

    show_command(config_file, behaviour=behaviour, out=out, cycles=cycles, gif=gif, settings=settings, echo=click.echo)
