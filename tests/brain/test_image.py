"""The brain image: data generated from the gait tables, sizes, refusal, flash-brain and brain-sim on the CLI."""

from __future__ import annotations

import json
import random
import re
from pathlib import Path

import pytest
import serial
from click.testing import CliRunner
from deap import gp

from dogbot.brain.image import Firmware, build_image, image_for_tree
from dogbot.cli import main
from dogbot.episode.runner import EpisodeLimits
from dogbot.errors import ConfigError
from dogbot.flash import images
from dogbot.gp.generate import gen_full
from dogbot.gp.primitives import make_pset
from dogbot.hardware import protocol as p
from dogbot.hardware.gaits import GAITS, RESYNC
from dogbot.hardware.robot_body import BUSY_MARGIN_S
from dogbot.legtables import cycle_strokes
from tests.flash.fakeboard import BootBoard
from tests.flash.protocol_fakehc11 import BOARDS
from tests.replay.programs import evolve_best
from tests.support.srec import assert_s1_records

LIMITS = EpisodeLimits(max_steps=321, dead_repeats=45)
if "tests.flash" not in serial.protocol_handler_packages:  # the fake board's fakehc11:// URLs
    serial.protocol_handler_packages.append("tests.flash")


def test_the_data_holds_the_limits_and_the_gait_tables(firmware: Firmware) -> None:
    image = build_image("strict", ("LEFT",) * 63 + ("BACK",), LIMITS, firmware=firmware)
    data = image.image[firmware.data : firmware.data + p.D_PROGRAM + 16]
    assert int.from_bytes(data[p.D_MAX_STEPS : p.D_MAX_STEPS + 2], "big") == 321
    assert int.from_bytes(data[p.D_DEAD_REPEATS : p.D_DEAD_REPEATS + 2], "big") == 45
    assert data[p.D_KIND] == 0
    for index, name in enumerate(p.BRAIN_ACTIONS):
        record = data[p.D_GAITS + index * p.GAIT_RECORD :][: p.GAIT_RECORD]
        assert tuple(record[::2]) == GAITS[name]  # every behaviour (STOP too) has GAIT_PHASES phases
        for ticks, strokes in zip(record[1::2], cycle_strokes(name)):
            longest = max(sum(k[0] for k in p.KEYFRAMES[stroke]) for stroke in strokes) * p.FRAME_S
            assert (ticks - 1) * p.BRAIN_TICK_S >= longest + BUSY_MARGIN_S - 1e-9
            assert (ticks - 2) * p.BRAIN_TICK_S < longest + BUSY_MARGIN_S
    # the resync the brain strobes before a change of behaviour: STOP's first phase
    assert data[p.D_GAITS + p.ACTION_IDLE * p.GAIT_RECORD] == RESYNC.word == p.ALL_STOP
    # the table: reading 63 (everything touched) is BACK, every other reading LEFT, 2 bits each
    assert data[p.D_PROGRAM : p.D_PROGRAM + 15] == bytes([0xAA]) * 15 and data[p.D_PROGRAM + 15] == 0x6A
    assert image.used == firmware.size + p.D_PROGRAM + 16 <= p.EEPROM_SIZE
    assert_s1_records(image.s19)


@pytest.mark.parametrize("depth", [3, 8])  # 8: the largest programs the default depth limit allows
def test_a_program_too_large_for_the_eeprom_is_refused_in_one_line(firmware: Firmware, depth: int) -> None:
    tree = gp.PrimitiveTree(gen_full(make_pset("loose"), depth, depth, random.Random(1)))
    with pytest.raises(ConfigError) as caught:
        image_for_tree(tree, "loose", LIMITS, source="best.json", firmware=firmware)
    message = str(caught.value)
    assert "\n" not in message
    assert re.fullmatch(
        rf"best\.json: the loose program needs (at least )?\d+ bytes, {p.EEPROM_SIZE - firmware.size - p.D_PROGRAM} "
        rf"are free: firmware {firmware.size} \+ gait tables and limits {p.D_PROGRAM} \+ program \d+ > 512-byte EEPROM",
        message,
    ), message
    if depth == 8:
        assert "at least" in message
        return
    # the emulator may still run it (it has memory past the EEPROM)
    assert image_for_tree(tree, "loose", LIMITS, firmware=firmware, check_size=False).used > p.EEPROM_SIZE


def test_limits_the_brain_cannot_count_are_refused(firmware: Firmware) -> None:
    with pytest.raises(ConfigError, match=r"config\.episode\.max_steps: 70000: the brain counts up to 65535"):
        build_image("strict", ("FORW",) * 64, EpisodeLimits(70000, 50), firmware=firmware)


@pytest.fixture(scope="module")
def best_json(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return evolve_best(tmp_path_factory.mktemp("run"))


def test_flash_brain_builds_flashes_and_verifies(best_json: Path, tmp_path: Path) -> None:
    runner = CliRunner()
    assert runner.invoke(main, ["flash-brain", str(best_json)]).exit_code == 2  # no --port: a usage error
    built = runner.invoke(main, ["flash-brain", str(best_json), "--build-only", "--out", str(tmp_path)])
    assert built.exit_code == 0, built.output
    assert re.search(rf"brain image: \d+ of 512 EEPROM bytes \(firmware \d+, gaits and limits {p.D_PROGRAM}, strict program 16\)",
                     built.output)
    s19 = (tmp_path / "brain.s19").read_text()
    assert_s1_records(s19)
    image = images.load(tmp_path / "brain.s19")
    BOARDS["brain"] = fake = BootBoard()
    flashed = runner.invoke(main, ["flash-brain", str(best_json), "--port", "fakehc11://brain"])
    assert flashed.exit_code == 0, flashed.output
    size = len(images.raw(image))
    assert f"brain: {size} bytes programmed and verified" in flashed.output and "press the start button" in flashed.output
    assert bytes(fake.eeprom[:size]) == images.raw(image) and fake.violations == []


def test_replay_on_brain_sim_reproduces_the_stored_fitness(best_json: Path) -> None:
    result = CliRunner().invoke(main, ["replay", str(best_json), "--port", "brain-sim"])
    assert result.exit_code == 0, result.output
    assert "brain image:" in result.output and "reproduces the stored episode fitness" in result.output
    sim = CliRunner().invoke(main, ["replay", str(best_json)])
    steps = [line for line in result.output.splitlines() if re.match(r"\s+\d+  ", line)]
    assert steps == [line for line in sim.output.splitlines() if re.match(r"\s+\d+  ", line)] and steps


def test_brain_sim_without_the_emulator_is_one_line(monkeypatch: pytest.MonkeyPatch) -> None:
    import importlib
    import sys

    for name in ("m68hc11", "dogbot.hardware.hc11board", "dogbot.brain.emulator"):
        monkeypatch.delitem(sys.modules, name, raising=False)
    monkeypatch.setitem(sys.modules, "m68hc11", None)  # as if not installed
    with pytest.raises(ConfigError, match=r"^--port brain-sim needs the emulator .*pip install 'dogbot\[emulator\]'$"):
        importlib.import_module("dogbot.brain.emulator")


def test_a_stale_symbol_file_is_refused_not_built_with_a_gap(tmp_path: Path) -> None:
    # The program goes at the symbol ``data``: a .sym from another build moved it and left a gap
    # (or would have written over the firmware's end), and the image was built without a word.
    import shutil

    from dogbot.flash import build

    for name in ("brain.s19", "brain.sym"):
        shutil.copy(build.SHIPPED_DIR / name, tmp_path / name)
    assert Firmware.load(tmp_path).data == Firmware.load().data
    sym = tmp_path / "brain.sym"
    data = Firmware.load().data
    sym.write_text(sym.read_text().replace(f"{data:08x} ", f"{data + 6:08x} "))
    with pytest.raises(ConfigError, match=rf"^{sym}: data is \$[0-9A-F]{{4}} but brain.s19 ends at \$[0-9A-F]{{4}}: "):
        Firmware.load(tmp_path)
    sym.write_text("\n".join(line for line in (build.SHIPPED_DIR / "brain.sym").read_text().splitlines()
                             if not line.endswith(" TURNS")))
    with pytest.raises(ConfigError, match="no symbol TURNS"):
        Firmware.load(tmp_path)


def test_the_flashed_image_is_the_one_brain_sim_checks(best_json: Path, tmp_path: Path) -> None:
    """With a step limit from the maze (episode.steps_per_metre), flash-brain built the config's
    max_steps while brain-sim ran the maze's limit: the image checked was not the image flashed."""
    import json
    import shutil

    from dogbot.brain.emulator import open_brain_sim
    from dogbot.experiment import Experiment
    from dogbot.programfile import load_program

    record = json.loads(best_json.read_text())
    record["config"]["episode"]["steps_per_metre"] = 20
    folder = tmp_path / "run"
    folder.mkdir()
    (folder / "best.json").write_text(json.dumps(record))
    shutil.copy(best_json.parent / "maze.yaml", folder)
    built = CliRunner().invoke(main, ["flash-brain", str(folder), "--build-only", "--out", str(tmp_path)])
    assert built.exit_code == 0, built.output
    loaded = load_program(str(folder))
    experiment = Experiment.from_config(loaded.maze_config())
    limit = experiment.limits(0).max_steps
    assert limit < loaded.config.episode.max_steps  # the case that differed
    assert f"step limit {limit} (maze maze1)" in built.output
    _, _, checked = open_brain_sim(loaded.tree, loaded.record["typing"], experiment, loaded.source)
    assert (tmp_path / "brain.s19").read_text() == checked.s19


def test_a_best_json_copied_alone_still_builds_when_its_limit_needs_no_maze(best_json: Path, tmp_path: Path) -> None:
    import shutil

    lone = tmp_path / "lone"
    lone.mkdir()
    shutil.copy(best_json, lone / "best.json")  # no maze.yaml beside it
    built = CliRunner().invoke(main, ["flash-brain", str(lone), "--build-only", "--out", str(tmp_path)])
    assert built.exit_code == 0, built.output
    limit = json.loads(best_json.read_text())["config"]["episode"]["max_steps"]
    assert limit == 150  # maze 1's config
    assert f"step limit {limit} (episode.max_steps)" in built.output


def test_brain_sim_takes_a_large_steps_when_the_maze_brings_the_limit_under_the_counter(best_json: Path,
                                                                                        tmp_path: Path) -> None:
    import json
    import shutil

    record = json.loads(best_json.read_text())
    record["config"]["episode"]["steps_per_metre"] = 20  # the limit: 20 per metre of shortest path
    (tmp_path / "best.json").write_text(json.dumps(record))
    shutil.copy(best_json.parent / "maze.yaml", tmp_path)
    result = CliRunner().invoke(main, ["replay", str(tmp_path), "--port", "brain-sim", "--steps", "70000"])
    assert result.exit_code == 0, result.output
