"""``dogbot report``: the comparison table (Markdown and CSV) and its plots for run folders.

Koza's effort needs M, the individuals processed per generation. Here the
first generation evaluates ``gp.population`` programs and every later one
``gp.offspring``, so instead of M·(i+1) the report uses the exact count
N(i) = population + i·offspring (which is M·(i+1) when the two are equal).
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Callable, Sequence
from pathlib import Path

from dogbot.atomic import write_text
from dogbot.baseline.state import RESUMABLE
from dogbot.binomial import wilson_interval
from dogbot.errors import ConfigError, OutputError
from dogbot.sim.simulator import MODEL_VERSION
from dogbot.study.collect import RunRecord, find_run_folders, read_run
from dogbot.study.manifest import MANIFEST
from dogbot.study.table import (
    Group,
    HeldOutRow,
    Row,
    best_by_generation,
    group_runs,
    held_out_summary,
    repeated_runs,
    success_curve,
    summarise,
)
from dogbot.viz.study import fitness_figure, slug, success_figure
from dogbot.words import count

HEADER = ("config", "runs", "solved", "success rate (95 % CI)", "median generations to success",
          "median episodes to success", "E (z = 99 %)", "median best fitness", "passes validation",
          "median validation rate", "search", "median validation mazes passed", "E in episodes (z = 99 %)", "episode budget")


def build_report(directories: Sequence[str], out: str | Path | None = None,
                 warn: Callable[[str], object] = print, budget: int | None = None) -> list[Path]:
    """Write the Markdown report ``out`` (default: ``report.md`` in the first directory, beside
    the runs, not in the current folder), its CSV and PNGs beside it; returns the files written.
    A run folder that cannot be read is reported (``warn`` and in the report) and left out."""
    out = Path(directories[0]) / "report.md" if out is None else Path(out)
    if out.suffix.lower() != ".md":  # refused before any run is read: the CSV and PNGs take its stem
        raise OutputError(f"the report is Markdown: give a .md file, not {out.suffix or 'no extension'}", source=out)
    folders = find_run_folders(directories)
    if not folders:
        raise ConfigError("no run folders here (a run folder holds checkpoint.json and config.yaml)",
                          source=", ".join(map(str, directories)))
    records, errors = [], []
    for folder in folders:
        try:
            records.append(read_run(folder))
        except ConfigError as error:
            errors.append(error)
    if not records:  # nothing to report: the (first) reason is the error
        more = f" (and {count(len(errors) - 1, 'other unreadable run')})" if len(errors) > 1 else ""
        raise ConfigError(errors[0].message + more, source=errors[0].source, key=errors[0].key)
    unreadable = [str(error) for error in errors]
    for problem in unreadable:
        warn(f"skipped an unreadable run: {problem}")
    records, repeated = repeated_runs(records)
    for problem in repeated:
        warn(f"skipped a repeated run: {problem}")
    groups = group_runs(records)
    rows = [summarise(group, budget=budget) for group in groups]
    curves = {f"{g.label} ({count(len(g.runs), 'run')})": success_curve(g) for g in groups}
    written = [success_figure(curves, out.parent / f"{out.stem}-success.png")]
    pictures = {
        g.label: fitness_figure(f"{g.label}: best fitness over {count(len(g.runs), 'finished run')}", best_by_generation(g),
                                out.parent / f"{out.stem}-fitness-{slug(g.label)}.png")
        for g in groups
    }
    written += list(pictures.values())
    csv_file = out.with_suffix(".csv")
    write_text(csv_file, to_csv(rows))
    held = [h for h in map(held_out_summary, groups) if h is not None]
    if held:
        held_csv = out.parent / f"{out.stem}-held-out.csv"
        write_text(held_csv, held_out_csv(held))
        written.append(held_csv)
    write_text(out, to_markdown(groups, rows, directories, written[0], pictures, unreadable, budget, held, repeated))
    return [out, csv_file, *written]


def to_csv(rows: Sequence[Row]) -> str:
    buffer = io.StringIO()
    records = [row.to_csv() for row in rows]
    writer = csv.DictWriter(buffer, fieldnames=list(records[0]), lineterminator="\n")
    writer.writeheader()
    for record in records:
        writer.writerow({k: ("" if v is None else repr(v) if isinstance(v, float) else v) for k, v in record.items()})
    return buffer.getvalue()


def held_out_csv(rows: Sequence[HeldOutRow]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["config", "search", "runs_tested", "passing", "median_mazes_passed", "min_mazes_passed",
                     "max_mazes_passed", "mazes", "skip_mazes", "trials_per_maze", "min_rate", "min_mazes",
                     "untested", "other_tests"])
    for h in rows:
        validation = h.test["validation"]
        writer.writerow([h.config, h.search, h.tested, h.passing, f"{h.median_passed:g}", min(h.passed), max(h.passed),
                         h.mazes, h.test["skip_mazes"], h.test["trials_per_maze"], validation["min_rate"],
                         validation["min_mazes"], h.untested, h.other_tests])
    return buffer.getvalue()


def held_out_lines(rows: Sequence[HeldOutRow]) -> list[str]:
    """The held-out table: each group's programs in family mazes they have not met."""
    lines = ["## Mazes not met (held-out blocks)", "",
             "| config | search | runs with a block | programs passing (95 % CI) | mazes passed: median (range) | the test |",
             "|---|---|---|---|---|---|"]
    notes = []
    for h in rows:
        low, high = wilson_interval(h.passing, h.tested)
        validation, test = h.test["validation"], h.test
        how = (f"{h.mazes} test mazes after the first {test['skip_mazes']}, {test['trials_per_maze']} episodes in "
               f"each; a maze passes at {validation['min_rate']:.0%}, a program in {validation['min_mazes']:.0%} "
               "of the mazes")
        if test["body"] != "sim":
            how += f", on the {test['body']}"
        changes = {k: v for k, v in test["settings"].items() if not k.startswith("evolution.validation.")}  # shown above
        if changes:
            how += ", with " + ", ".join(f"{k}={v}" for k, v in changes.items())
        lines.append(f"| {h.config} | {h.search} | {h.tested} of {h.tested + h.untested + h.other_tests} | "
                     f"{h.passing} ({low:.0%}–{high:.0%}) | {h.median_passed:g} ({min(h.passed)}–{max(h.passed)}) | {how} |")
        if h.untested or h.other_tests:
            notes.append(f"{h.config}: {count(h.untested, 'run')} without a block"
                         + (f", {count(h.other_tests, 'block')} made another way, left out" if h.other_tests else ""))
    lines += ["", "A held-out block is written by `dogbot validate BEST --family CONFIG --skip-mazes N --record`: the "
              "program's figures in test mazes after the N where a run's winner was chosen. Blocks are compared only "
              "when they were made the same way (the group's most common way)."
              + (" " + "; ".join(notes) + "." if notes else ""), ""]
    return lines


def table_cells(row: Row, budget: int | None = None) -> list[str]:
    """The row's Markdown cells; with ``budget`` also the runs solved within that many episodes
    (— for a group whose runs could not spend that many)."""
    dash = "—"
    rate = dash
    if row.success_rate is not None:
        rate = f"{row.success_rate:.0%} ({row.ci_low:.0%}–{row.ci_high:.0%})"
    effort = dash if math.isinf(row.effort.individuals) else (
        f"{int(row.effort.individuals):,} (i* = {row.effort.generation}, R = {row.effort.runs_needed})")
    runs = f"{row.runs}" + (f" (+{row.unfinished} unfinished)" if row.unfinished else "")
    robust = f"{row.robust}/{row.validated}" if row.validated else dash
    median_rate = dash if row.median_validation_rate is None else f"{row.median_validation_rate:.0%}"
    share = dash if row.median_maze_share is None else f"{row.median_maze_share:.0%}"
    episodes = row.episode_effort
    episode_effort = dash if math.isinf(episodes.episodes) else (
        f"{int(episodes.episodes):,} (e* = {episodes.at:,}, R = {episodes.runs_needed})")
    cells = [row.config, runs, str(row.solved), rate, _number(row.median_generations), _number(row.median_episodes),
             effort, _number(row.median_best), robust, median_rate, row.search, share, episode_effort, f"{row.budget:,}"]
    if budget is not None:
        within = dash
        if row.within is not None and row.runs:
            low, high = wilson_interval(row.within, row.runs)
            within = f"{row.within}/{row.runs} ({low:.0%}–{high:.0%})"
            if row.ended_sooner:
                within += f"; {row.ended_sooner} unsolved ended with fewer episodes"
        cells.append(within)
    return cells


def _resume_command(record: RunRecord) -> str:
    """How the run in ``record`` is finished: by the command that wrote it (a PPO learner
    keeps no state on disk, so its run starts again)."""
    if record.method == "gp":
        return f"`dogbot evolve --resume {record.folder}`"
    if record.method not in RESUMABLE:  # PPO
        return f"`{record.folder}` (a {record.method.upper()} run cannot resume: remove it and start it again)"
    return f"`dogbot baseline {record.method} --resume {record.folder}`"


def _finish_hint(unfinished: Sequence[RunRecord]) -> str:
    """A sweep's runs are finished by running the sweep again; a lone run by resuming it."""
    lone = [r for r in unfinished if not (r.folder.parent.parent / MANIFEST).is_file()]
    if not lone:
        return "Run the sweep again to finish them."
    resume = "; ".join(_resume_command(r) for r in lone)
    return ("Run the sweep again, or resume: " if len(lone) < len(unfinished) else "Resume with: ") + resume + "."


def _number(value: float | None) -> str:
    """A figure for people: whole above 100, but a median between two runs keeps its half."""
    if value is None:
        return "—"
    if abs(value) < 100:
        return f"{value:g}"
    return f"{value:,.1f}" if value * 2 == round(value * 2) and value != round(value) else f"{value:,.0f}"


def to_markdown(groups: Sequence[Group], rows: Sequence[Row], directories: Sequence[str], success_png: Path,
                pictures: dict[str, Path], unreadable: Sequence[str] = (), budget: int | None = None,
                held: Sequence[HeldOutRow] = (), repeated: Sequence[str] = ()) -> str:
    folders = count(sum(r.runs + r.unfinished for r in rows), "run folder")
    lines = ["# dogbot report", "", f"{folders} under {', '.join(map(str, directories))}.", ""]
    if unreadable:
        lines += [f"**{count(len(unreadable), 'unreadable run folder')}, left out:**", ""]
        lines += [f"- {problem}" for problem in unreadable] + [""]
    if repeated:
        lines += [f"**{count(len(repeated), 'repeated run')}, left out (each run counts once):**", ""]
        lines += [f"- {problem}" for problem in repeated] + [""]
    header = HEADER if budget is None else (*HEADER, f"solved within {budget:,} episodes (95 % CI)")
    lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(table_cells(row, budget)) + " |" for row in rows]
    lines += ["", "Only finished runs are in the numbers. Success rate: solved / finished runs, with the Wilson "
              "score interval. Episodes: log.csv's `evaluations` (cache hits cost none) up to the solving generation. "
              "E: Koza's computational effort, min over i of N(i)·R(z), N(i) = population + i·offspring individuals "
              "processed by generation i, R(z) = ceil(ln(1−z)/ln(1−P(i))); — when no run was solved. "
              "Best fitness: the best the run found. Solved: the run stopped on a candidate (a program that "
              "reached the goal in all its trials) that also passed validation on fresh seeds "
              "(evolution.stop_on_success and evolution.validation), so runs without it never count as solved. "
              "Passes validation: runs whose best program reaches the goal in at least evolution.validation.min_rate "
              "of its validation episodes, out of the runs whose best program was validated; median validation rate: "
              "over those best programs. Runs from before validation are flagged below and counted in neither. "
              "Search: GP, or random search (selection.method: random: fresh random programs every generation, the "
              "same evaluation budget), the yardstick a GP config is read against, or the baseline's method. Median validation mazes passed: for a "
              "maze family, the share of the test mazes validation runs in (the first evolution.validation.mazes "
              "of its test seeds, never trained on) in which the best program passes (min_rate), median over the "
              "runs. A solved run's winner was chosen there, so for mazes it has not met run "
              "`dogbot validate BEST --family CONFIG --skip-mazes N`. "
              "Baselines (`dogbot baseline`; the method follows the config's name): random 64-entry tables, "
              "tabular Q-learning, PPO; their generations are rounds, and they have no E in individuals. "
              "E in episodes: Koza's measure with time counted in episodes, min over e of e·R(z), P(e) the share "
              "of runs solved within e episodes: the same for every method. Episode budget: what a run could "
              "spend (evolution: (population + generations·offspring)·trials·mazes per trial, without its stop, "
              "cache or goal trials)" + (f"; solved within {budget:,} episodes: only for groups allowed that many; an unsolved run is a "
                                  "failure there, also one that reached its generation limit with fewer episodes (cache "
                                  "hits cost none), and how many did is said." if budget else "."), ""]
    if held:
        lines += held_out_lines(held)
    for group, row in zip(groups, rows):
        settings = (f"population {row.population}, offspring {row.offspring}, {row.generations} generations"
                    if group.first.method == "gp" else f"{group.first.method}, {row.budget:,} episodes")
        lines += [f"## {group.label}", "", f"{settings}; seeds {', '.join(str(r.seed) for r in group.runs) or '—'}."]
        if group.not_validated:
            lines.append(f"**{len(group.not_validated)} run(s) without a validation of their best program** "
                         "(written before validation existed, or stopped before validating), not counted as solved: "
                         + ", ".join(f"seed {r.seed}" for r in group.not_validated)
                         + ". Resume them, or measure them with `dogbot validate <run>/best.json`.")
        lines += model_lines(group)
        if group.unfinished:
            lines.append(f"**{count(len(group.unfinished), 'unfinished run')}, left out of the numbers:** "
                         + ", ".join(f"seed {r.seed} ({count(len(r.log), 'generation')} done)" for r in group.unfinished)
                         + ". " + _finish_hint(group.unfinished))
        lines += ["", f"![best fitness]({pictures[group.label].name})", ""]
    lines += ["## Success by generation", "", f"![cumulative success]({success_png.name})", ""]
    return "\n".join(lines)


def model_lines(group: Group) -> list[str]:
    """Say when a group's runs were made with an older simulator, or with several: a run folder keeps the
    physics it was made with, and a table over two models compares two robots."""
    models = group.simulator_models
    if set(models) == {MODEL_VERSION}:
        return []
    named = {m: f"simulator model {m}" if m is not None else "an unrecorded simulator model" for m in models}
    if len(models) == 1:
        (model,) = models
        return [f"Made with {named[model]}; today's is model {MODEL_VERSION}."]
    parts = [f"{named[m]}: " + ", ".join(f"seed {r.seed}" for r in runs) for m, runs in models.items()]
    return [f"**Runs of several simulator models, in one group** ({'; '.join(parts)}): their numbers mix the physics of each."]
