"""validate --record: a program's figures in family mazes it has not met, kept in its best.json
and compared by dogbot report, only between blocks made the same way."""

from __future__ import annotations

import json
import re
import shutil

import pytest
from click.testing import CliRunner

from dogbot.cli import main
from dogbot.evolve.validate_command import validate_command

from ..support.runs import run
from .test_family import family_config


def record(best, *extra):
    return CliRunner().invoke(main, ["validate", str(best), "--mazes", "2", "--skip-mazes", "3", "--record", *extra])


def test_record_stores_the_held_out_figures_and_report_compares_like_blocks(tmp_path):
    path = family_config(tmp_path)
    runs = tmp_path / "runs"
    run(path, runs / "a", workers=1)
    for copy, seed in (("b", 7), ("c", 8)):  # more runs of the group: a copy counts only under another seed
        shutil.copytree(runs / "a", runs / copy)
        config = runs / copy / "config.yaml"
        config.write_text(re.sub(r"(?m)^seed: \d+$", f"seed: {seed}", config.read_text(), count=1))
    best = runs / "a" / "best.json"
    before = json.loads(best.read_text())

    result = record(best, "--trials", "2")
    assert result.exit_code == 0, result.output
    assert result.output.splitlines()[-1] == f"recorded in {best} (held_out)"
    after = json.loads(best.read_text())
    block = after.pop("held_out")
    assert after == before  # the rest of the record is left as it was
    expected = validate_command(str(best), test_mazes=2, skip_mazes=3, trials=2, echo=lambda _: None)
    assert [m["name"] for m in block["mazes"]] == [m.name for m in expected.mazes]
    assert block["family"]["passed"] == expected.passed_mazes(block["min_rate"])
    assert block["test"]["skip_mazes"] == 3 and block["test"]["trials_per_maze"] == 2
    written = best.read_bytes()
    assert record(best, "--trials", "2").exit_code == 0 and best.read_bytes() == written  # the same figures again

    assert record(runs / "b" / "best.json", "--trials", "1").exit_code == 0  # made another way
    # So is a block of fewer mazes, though its test entry is the same.
    shorter = CliRunner().invoke(main, ["validate", str(runs / "c" / "best.json"), "--mazes", "1", "--skip-mazes", "3",
                                        "--record", "--trials", "2"])
    assert shorter.exit_code == 0, shorter.output
    assert json.loads((runs / "c" / "best.json").read_text())["held_out"]["test"] == block["test"]
    report = CliRunner().invoke(main, ["report", str(runs), "--out", str(tmp_path / "report.md")])
    assert report.exit_code == 0, report.output
    text = (tmp_path / "report.md").read_text()
    row = next(line for line in text.splitlines() if line.startswith("| family | GP | 1 of 3 |"))
    passed = block["family"]["passed"]
    assert f"| {passed} ({passed}–{passed}) | 2 test mazes after the first 3, 2 episodes in each;" in row
    assert "2 blocks made another way, left out" in text
    held_csv = (tmp_path / "report-held-out.csv").read_text().splitlines()
    assert held_csv[1].startswith(f"family,GP,1,{int(block['passed'])},{passed},")

    broken = json.loads((runs / "b" / "best.json").read_text())
    broken["held_out"] = 5
    (runs / "b" / "best.json").write_text(json.dumps(broken))
    report = CliRunner().invoke(main, ["report", str(runs), "--out", str(tmp_path / "report.md")])
    assert f"skipped an unreadable run: {runs / 'b' / 'best.json'}: held_out: not a held-out block" in report.output


def test_record_refuses_a_best_json_rewritten_with_another_program_while_it_ran(tmp_path, monkeypatch):
    # A run going on in the folder (a sweep's resume) may write another best while the episodes
    # run: its program must not be given the figures of the program validated.
    from dogbot.evolve import validate_command as command

    run(family_config(tmp_path), tmp_path / "a", workers=1)
    best = tmp_path / "a" / "best.json"
    real_validate = command.validate

    def validate_then_rewrite(*args, **kwargs):
        result = real_validate(*args, **kwargs)
        data = json.loads(best.read_text())
        data["program"] = ["FORW"]
        best.write_text(json.dumps(data))
        return result

    monkeypatch.setattr(command, "validate", validate_then_rewrite)
    result = record(best, "--trials", "1")
    assert result.exit_code == 1, result.output
    assert result.output.splitlines()[-1] == (
        f"Error: {best}: program: was rewritten with another program while this one was validated (a run going on "
        "in its folder?); nothing recorded: validate it again when the run is done")
    assert "held_out" not in json.loads(best.read_text())


def test_record_refuses_what_it_cannot_write_before_running_an_episode(tmp_path, small_config):
    run(small_config, tmp_path / "maze1", workers=1)
    family = str(family_config(tmp_path))
    cases = {
        (str(tmp_path / "maze1" / "hall_of_fame.json#0"), "--family", family):
            "Error: --record: writes into a run's best.json, not hall_of_fame.json#N",
        ("maze1-wall-follower", "--family", family):
            "Error: --record: writes into a run's best.json, not maze1-wall-follower.json",
        (str(tmp_path / "maze1" / "best.json"),): "Error: --record: records a maze family's figures: give --family CONFIG",
    }
    for args, message in cases.items():
        result = CliRunner().invoke(main, ["validate", *args, "--record"])
        assert (result.exit_code, result.output.strip()) == (2, message)
    written = CliRunner().invoke(main, ["validate", "--program", "FORW", "--config", "maze1", "--record"])
    assert written.exit_code == 2 and "give BEST, not --program" in written.output


@pytest.mark.parametrize("damage, key, says", [
    (lambda b: b["family"].pop("passed"), "held_out.family.passed", "missing (required)"),
    (lambda b: b["family"].update(passed="98"), "held_out.family.passed", "expected an integer, got a string ('98')"),
    (lambda b: b["family"].update(passed=3), "held_out.family", "passed: 3 of 2 mazes"),
    (lambda b: b.update(test="x"), "held_out.test", "expected a mapping"),
    (lambda b: b["test"].pop("skip_mazes"), "held_out.test.skip_mazes", "missing (required)"),
    (lambda b: b["test"]["validation"].update(min_rate=2), "held_out.test.validation.min_rate", "must be less than or equal to 1"),
])
def test_a_damaged_held_out_block_is_one_line_and_the_run_is_left_out(tmp_path, damage, key, says):
    from ..study.test_report import validation_block, write_run

    for seed in (0, 1):
        write_run(tmp_path / "r" / f"s{seed}", seed=seed)
        block = {**validation_block(19, 20), "family": {"mazes": 2, "passed": 2},
                 "test": {"family": {}, "validation": {"min_rate": 0.9, "min_mazes": 0.9}, "trials_per_maze": 10,
                          "skip_mazes": 40, "settings": {}, "body": "sim"}}
        if seed == 1:
            damage(block)
        (tmp_path / "r" / f"s{seed}" / "best.json").write_text(json.dumps({"held_out": block}))
    out = tmp_path / "x.md"
    result = CliRunner().invoke(main, ["report", str(tmp_path / "r"), "--out", str(out)])
    assert result.exit_code == 0, result.output
    line = next(line for line in result.output.splitlines() if line.startswith("skipped an unreadable run: "))
    assert line.startswith(f"skipped an unreadable run: {tmp_path / 'r' / 's1' / 'best.json'}: {key}: {says}"), line
    assert "| A | GP | 1 of 1 | 1 (21%–100%) | 2 (2–2) |" in out.read_text()
