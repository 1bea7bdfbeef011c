"""dogbot report on run folders written by hand: the numbers, the grouping, unfinished runs, errors."""

from __future__ import annotations

import csv
import json
import random
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from dogbot.cli import main
from dogbot.config import parse_config
from dogbot.evolve import checkpoint
from dogbot.evolve.checkpoint import RunState
from dogbot.evolve.runfolder import RunFolder
from dogbot.study.collect import read_run
from dogbot.study.table import best_by_generation, group_runs, success_curve, summarise


def validation_block(successes: int, trials: int = 100, min_rate: float = 0.9) -> dict:
    """The shape of a record's validation block, as far as the report and the checkpoint's schema read it."""
    from dogbot.binomial import wilson_interval

    return {"trials": trials, "successes": successes, "rate": successes / trials,
            "interval": list(wilson_interval(successes, trials)), "min_rate": min_rate,
            "passed": successes / trials >= min_rate,
            "mazes": [{"name": "maze", "trials": trials, "successes": successes, "rate": successes / trials}]}


def write_run(folder: Path, *, name="A", seed=0, offspring=30, generations=5, solved_at=None, stopped_at=None,
              best=None, validated: int | None = 40, legacy: bool = False) -> None:
    """A run folder as dogbot evolve leaves it: ``solved_at`` ends it early, ``stopped_at`` leaves it unfinished
    after logging generation ``stopped_at``.
    The best program reaches the goal in ``validated`` of 100 validation episodes (95 when solved);
    ``legacy``: as runs from before validation, which have no validation blocks."""
    last = solved_at if solved_at is not None else stopped_at if stopped_at is not None else generations
    config = {"name": name, "seed": seed, "maze": "maze.yaml", "maze_sha256": "ab" * 32,
              "gp": {"population": 20, "offspring": offspring}, "evolution": {"generations": generations},
              "evaluation": {"workers": seed + 1}}  # differs per run, and must not split the group
    folder.mkdir(parents=True)
    # As dogbot evolve writes it: resolved, every default filled in.
    (folder / "config.yaml").write_text(yaml.safe_dump(parse_config(config, "config.yaml").to_dict()))
    best = best if best is not None else [100.0 * (seed + 1) + g for g in range(last + 1)]
    log = [{"generation": g, "evaluations": 10 * (g + 1), "cache_hits": 1, "best": best[g], "mean": 1.0, "median": 1.0,
            "reached_goal": int(g == solved_at), "mean_size": 5.0, "max_size": 9, "elapsed_s": 0.1 * g}
           for g in range(last + 1)]
    finished = "solved" if solved_at is not None else "" if stopped_at is not None else "generations"
    entry = {"program": ["FORW"], "text": "FORW", "size": 1, "generation": solved_at or 0,
             "evaluation": {"fitness": 1.0, "trials": [{"seed": 1, "fitness": 1.0, "terms": {"isGoal": True},
                                                         "final": [0.0, 0.0, 0.0]}]}}
    if not legacy and stopped_at is None:
        entry["validation"] = validation_block(95 if solved_at is not None else validated)
    # A stopped run has logged generations 0..last and bred the next.
    state = RunState(generation=last + (stopped_at is not None), population=[["FORW"]], rng_state=RunState.rng_to_json(random.Random(seed)),
                     log=log, solved=entry if solved_at is not None else None, finished=finished, best=entry)
    checkpoint.save(folder / "checkpoint.json", state)
    RunFolder(folder).write_log(log)


@pytest.fixture
def runs(tmp_path) -> Path:
    root = tmp_path / "runs"
    write_run(root / "sweep" / "A" / "seed-0", seed=0, solved_at=1)
    write_run(root / "sweep" / "A" / "seed-1", seed=1, solved_at=3)
    write_run(root / "sweep" / "A" / "seed-2", seed=2, best=[5, 9, 7, 8, 6, 4])
    write_run(root / "sweep" / "A" / "seed-3", seed=3)
    write_run(root / "sweep" / "A" / "seed-4", seed=4, stopped_at=2)  # no result yet: flagged, not counted
    write_run(root / "other" / "B-run", name="A", seed=0, offspring=50, solved_at=0)  # same name, other setting
    (root / "sweep" / "A" / "stray").mkdir()  # not a run folder: ignored
    return root


def report_rows(out: Path) -> dict[str, dict[str, str]]:
    with open(out.with_suffix(".csv")) as handle:
        return {row["config"]: row for row in csv.DictReader(handle)}


def test_report_numbers(runs, tmp_path):
    out = tmp_path / "report" / "report.md"
    result = CliRunner().invoke(main, ["report", str(runs), "--out", str(out)])
    assert result.exit_code == 0, result.output
    rows = report_rows(out)
    assert set(rows) == {"A [gp.offspring=30]", "A [gp.offspring=50]"}
    a = rows["A [gp.offspring=30]"]
    assert (a["runs"], a["unfinished"], a["solved"]) == ("4", "1", "2")
    assert float(a["success_rate"]) == 0.5
    # Wilson, 2 of 4: z²/n = 0.96036, centre 0.5, half 1.95996·sqrt(0.0625 + 0.06002) / 1.96036 = 0.34996.
    assert (float(a["ci95_low"]), float(a["ci95_high"])) == pytest.approx((0.15004, 0.84996), abs=5e-5)
    assert float(a["median_generations_to_success"]) == 2  # solved in 1 and 3
    assert float(a["median_episodes_to_success"]) == 65  # (10+20) and (10+20+30+40)
    # P(1) = 1/4: R = 17, N(1) = 20 + 30 = 50 -> 850; P(3) = 2/4: R = 7, N(3) = 110 -> 770.
    assert (a["effort_z99"], a["effort_generation"], a["effort_runs"]) == ("770", "3", "7")
    # Best found per run: 101, 203, 9 (a peak mid-run, not the last row), 405.
    assert float(a["median_best_fitness"]) == pytest.approx((101 + 203) / 2)
    b = rows["A [gp.offspring=50]"]
    assert (b["runs"], b["solved"], b["effort_z99"], b["effort_generation"]) == ("1", "1", "20", "0")
    markdown = out.read_text()
    assert "| A [gp.offspring=30] | 4 (+1 unfinished) | 2 | 50% (15%–85%) | 2 | 65 | 770 (i* = 3, R = 7) |" in markdown
    assert "1 unfinished run, left out of the numbers:** seed 4 (3 generations done). Resume with: `dogbot evolve --resume " in markdown
    for png in ("report-success.png", "report-fitness-A_gp.offspring_30.png", "report-fitness-A_gp.offspring_50.png"):
        assert (out.parent / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"]({png})" in markdown


def test_the_report_goes_beside_the_runs_not_into_the_current_folder(runs, tmp_path, monkeypatch):
    here = tmp_path / "elsewhere"
    here.mkdir()
    monkeypatch.chdir(here)
    result = CliRunner().invoke(main, ["report", str(runs / "sweep"), str(runs / "other")])
    assert result.exit_code == 0, result.output
    names = ["report.md", "report.csv", "report-success.png", "report-fitness-A_gp.offspring_30.png",
             "report-fitness-A_gp.offspring_50.png"]
    assert result.output == "".join(f"wrote {runs / 'sweep' / name}\n" for name in names)
    assert list(here.iterdir()) == []


def test_a_report_that_is_not_markdown_is_refused_before_reading_the_runs(tmp_path):
    out = tmp_path / "report.png"
    result = CliRunner().invoke(main, ["report", str(tmp_path), "--out", str(out)])  # no runs there either
    assert result.exit_code == 1
    assert result.output == f"Error: {out}: the report is Markdown: give a .md file, not .png\n"


def test_report_shows_robustness(runs, tmp_path):
    out = tmp_path / "report.md"
    assert CliRunner().invoke(main, ["report", str(runs), "--out", str(out)]).exit_code == 0
    a = report_rows(out)["A [gp.offspring=30]"]
    # Best programs: 95 and 95 of 100 (the solved runs), 40 and 40 (the others).
    assert (a["passes_validation"], a["validated"]) == ("2", "4")
    assert float(a["median_validation_rate"]) == pytest.approx((0.40 + 0.95) / 2)
    assert "| 2/4 | 68% |" in out.read_text()


def test_runs_from_before_validation_are_flagged_and_not_solved(tmp_path):
    write_run(tmp_path / "r" / "s0", seed=0, solved_at=2, legacy=True)  # stopped on one lucky episode
    write_run(tmp_path / "r" / "s1", seed=1, solved_at=1)
    write_run(tmp_path / "r" / "s2", seed=2, validated=92)  # not stopped, yet its best is robust
    out = tmp_path / "rep.md"
    assert CliRunner().invoke(main, ["report", str(tmp_path / "r"), "--out", str(out)]).exit_code == 0
    row = report_rows(out)["A"]
    assert (row["runs"], row["solved"], row["passes_validation"], row["validated"]) == ("3", "1", "2", "2")
    assert "**1 run(s) without a validation of their best program**" in out.read_text()
    assert "not counted as solved: seed 0." in out.read_text()


def test_nothing_solved_is_infinite_effort(tmp_path):
    write_run(tmp_path / "r" / "s0", seed=0)
    write_run(tmp_path / "r" / "s1", seed=1)
    out = tmp_path / "rep.md"
    assert CliRunner().invoke(main, ["report", str(tmp_path / "r"), "--out", str(out)]).exit_code == 0
    row = report_rows(out)["A"]
    assert (row["solved"], row["effort_z99"], row["median_generations_to_success"]) == ("0", "", "")
    assert "| A | 2 | 0 | 0% (0%–66%) | — | — | — |" in out.read_text()


def test_the_report_of_a_real_sweep(reference, tmp_path):
    out = tmp_path / "report.md"
    assert CliRunner().invoke(main, ["report", str(reference), "--out", str(out)]).exit_code == 0
    rows = report_rows(out)
    assert set(rows) == {"maze1", "open"}
    assert (rows["maze1"]["runs"], rows["maze1"]["solved"], rows["maze1"]["effort_z99"]) == ("2", "0", "")
    row = rows["open"]
    assert (row["runs"], row["solved"], row["unfinished"]) == ("2", "2", "0")
    episodes = []
    for seed in (0, 1):
        folder = reference / "open" / f"seed-{seed}"
        solved = json.loads((folder / "checkpoint.json").read_text())["solved"]["generation"]
        log = list(csv.DictReader(open(folder / "log.csv")))
        episodes.append(sum(int(r["evaluations"]) for r in log[: solved + 1]))
    assert float(row["median_episodes_to_success"]) == sum(episodes) / 2


@pytest.mark.parametrize("damage, says", [
    (lambda f: (f / "checkpoint.json").write_text("{"), "not valid JSON (truncated?)"),
    (lambda f: (f / "config.yaml").write_text("name: A\nmaze: maze.yaml\ngp: {population: -3}\n"), "gp.population: "),
    (lambda f: (f / "config.yaml").write_text("name: A\ngp: {}\n"), "maze: "),
])
def test_damaged_run_folders_are_one_line_errors(tmp_path, damage, says):
    folder = tmp_path / "r" / "s0"
    write_run(folder)
    damage(folder)
    result = CliRunner().invoke(main, ["report", str(tmp_path / "r"), "--out", str(tmp_path / "x.md")])
    assert result.exit_code == 1
    assert result.output.startswith(f"Error: {folder}") and result.output.count("\n") == 1 and says in result.output
    assert not (tmp_path / "x.md").exists()


def test_no_run_folders(tmp_path):
    result = CliRunner().invoke(main, ["report", str(tmp_path), "--out", str(tmp_path / "x.md")])
    assert result.exit_code == 1 and "no run folders here" in result.output


def test_one_corrupt_checkpoint_is_reported_and_the_others_still_counted(tmp_path):
    for seed in (0, 1):
        write_run(tmp_path / "r" / f"s{seed}")
    (tmp_path / "r" / "s1" / "checkpoint.json").write_text("[1, 2]")
    out = tmp_path / "x.md"
    result = CliRunner().invoke(main, ["report", str(tmp_path / "r"), "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert f"skipped an unreadable run: {tmp_path / 'r' / 's1' / 'checkpoint.json'}" in result.output
    markdown = out.read_text()
    assert "**1 unreadable run folder, left out:**" in markdown and "1 run folder under" in markdown
    assert "expected a JSON object (a dogbot checkpoint), got a list of 2" in markdown


def test_report_figures_cost_the_generations_that_ran_not_the_stored_budget(tmp_path):
    # A solved run resumed with a huge --generations stores the huge budget; nothing more ran.
    write_run(tmp_path / "r" / "s0", generations=5, solved_at=2)
    write_run(tmp_path / "r" / "s1", seed=1, generations=5)
    for seed in (0, 1):
        path = tmp_path / "r" / f"s{seed}" / "config.yaml"
        path.write_text(path.read_text().replace("generations: 5", "generations: 100000"))  # the largest allowed
    group, = group_runs([read_run(tmp_path / "r" / f"s{seed}") for seed in (0, 1)])
    assert len(success_curve(group)) == 6 and len(best_by_generation(group)) == 6
    assert summarise(group).effort.generation == 2


def test_a_baselines_curves_run_to_its_last_round_not_to_the_configs_generations(tmp_path):
    """A baseline runs rounds until its episode budget is spent, many more than the config's
    generations: its success curve must reach the round that solved it."""
    import dataclasses

    write_run(tmp_path / "r" / "s0", generations=5, solved_at=2)
    write_run(tmp_path / "r" / "s1", seed=1, generations=5)
    records = [read_run(tmp_path / "r" / f"s{seed}") for seed in (0, 1)]
    rounds = [dict(records[0].log[0], generation=g) for g in range(13)]
    baseline = [dataclasses.replace(r, method="qlearning", log=rounds, budget=3000,
                                    solved_generation=12 if i == 0 else None) for i, r in enumerate(records)]
    group, = group_runs(baseline)
    curve = success_curve(group)
    assert len(curve) == 13 and curve[11] == 0.0 and curve[12] == 0.5
    assert len(best_by_generation(group)) == 13


def test_a_run_is_counted_once_however_it_is_reached(tmp_path):
    for seed in (0, 1):
        write_run(tmp_path / "r" / f"s{seed}", seed=seed, solved_at=1 if seed == 0 else None)
    (tmp_path / "link").symlink_to(tmp_path / "r")
    out = tmp_path / "x.md"
    given = [tmp_path / "r", tmp_path / "link", tmp_path / "r" / "s0", tmp_path / "r" / ".." / "r"]
    result = CliRunner().invoke(main, ["report", *map(str, given), "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert (report_rows(out)["A"]["runs"], report_rows(out)["A"]["solved"]) == ("2", "1")
    # A copy of a run folder is the same run: counted once, and said so.
    import shutil
    shutil.copytree(tmp_path / "r" / "s1", tmp_path / "r" / "s1-old")
    result = CliRunner().invoke(main, ["report", str(tmp_path / "r"), "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert report_rows(out)["A"]["runs"] == "2"
    line = f"{tmp_path / 'r' / 's1-old'}: the same config and seed (1) as {tmp_path / 'r' / 's1'}"
    assert f"skipped a repeated run: {line}" in result.output
    assert "**1 repeated run, left out (each run counts once):**" in out.read_text() and f"- {line}" in out.read_text()


def test_a_run_folder_without_its_config_is_named_not_dropped(tmp_path):
    for seed in (0, 1):
        write_run(tmp_path / "r" / f"s{seed}", seed=seed)
    (tmp_path / "r" / "s1" / "config.yaml").unlink()
    out = tmp_path / "x.md"
    result = CliRunner().invoke(main, ["report", str(tmp_path / "r"), "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert f"skipped an unreadable run: {tmp_path / 'r' / 's1' / 'config.yaml'}: no such file" in result.output
    assert report_rows(out)["A"]["runs"] == "1" and "**1 unreadable run folder, left out:**" in out.read_text()


def test_a_budget_counts_every_unsolved_run_as_a_failure_and_says_which_ended_sooner(tmp_path):
    """--budget B: a run that reached its generation limit unsolved with fewer than B episodes (cache
    hits cost none) is still a failure at B (leaving it out would count only the successes), and the
    cell says how many ended so; a group allowed fewer than B episodes has no figure at all."""
    import dataclasses

    from dogbot.study.report import table_cells

    for seed in range(4):
        write_run(tmp_path / "r" / f"s{seed}", seed=seed, solved_at=1 if seed < 2 else None)
    records = [read_run(tmp_path / "r" / f"s{seed}") for seed in range(4)]
    spent = [[60, 57], [60, 60], [20] * 6, [1] * 6]  # solved after 117 and 120; 120 and 6 in all
    records = [dataclasses.replace(r, log=[dict(row, evaluations=e) for row, e in zip(r.log, episodes)])
               for r, episodes in zip(records, spent)]
    group, = group_runs(records)
    assert records[0].episode_budget == 170  # every budget below is allowed
    row = summarise(group, budget=117)
    assert (row.within, row.ended_sooner) == (1, 1)  # s0 within; s3 ended unsolved after 6
    row = summarise(group, budget=121)
    assert (row.within, row.ended_sooner) == (2, 2)  # s2 (120) and s3 (6) ended unsolved before 121
    assert table_cells(row, 121)[-1] == "2/4 (15%–85%); 2 unsolved ended with fewer episodes"
    assert table_cells(summarise(group), None)[5] == "118.5"  # the median of 117 and 120 keeps its half
    too_many = summarise(group, budget=10 * records[0].episode_budget)
    assert (too_many.within, too_many.ended_sooner) == (None, None) and too_many.to_csv()["solved_within_budget"] is None
    assert table_cells(too_many, 10 * records[0].episode_budget)[-1] == "—"