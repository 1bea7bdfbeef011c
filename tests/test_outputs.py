"""Every command's output path: only regular files are replaced, and a folder that cannot be
written is one line naming the path and the reason (the atomic writer is the one place for both)."""

from __future__ import annotations

import errno
import os
from pathlib import Path

import pytest
from click.testing import CliRunner

from dogbot import atomic
from dogbot.cli import main
from dogbot.errors import OutputError
from tests.replay.programs import evolve_best

REPO = Path(__file__).resolve().parents[1]
MAZE1 = REPO / "mazes" / "maze1.yaml"
SMALL = ["--set", "gp.population=8", "--set", "gp.parents=6", "--set", "gp.offspring=8", "--set", "gp.elite=2"]


def test_a_fifo_or_device_is_never_replaced(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(OutputError, match="exists and is not a regular file; not replacing it"):
        atomic.write_text(fifo, "x")
    assert Path(fifo).is_fifo() and os.listdir(tmp_path) == ["pipe"]


def test_a_symlink_is_refused_not_replaced_by_a_plain_file(tmp_path: Path) -> None:
    target = tmp_path / "target.txt"
    target.write_text("kept")
    link = tmp_path / "link.txt"
    link.symlink_to(target)
    with pytest.raises(OutputError, match="is a symlink"):
        atomic.write_text(link, "new")
    assert link.is_symlink() and target.read_text() == "kept"


def test_the_directory_is_fsynced_after_the_rename(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    synced: list[tuple[str, bool]] = []
    real_fsync = os.fsync

    def fsync(fd: int) -> None:
        synced.append((os.readlink(f"/proc/self/fd/{fd}"), (tmp_path / "f.txt").exists()))
        real_fsync(fd)

    monkeypatch.setattr(os, "fsync", fsync)
    atomic.write_text(tmp_path / "f.txt", "x")
    assert synced[-1] == (str(tmp_path), True)  # the folder, once the file has its name


def test_disk_full_is_one_line_and_the_old_file_stays(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "checkpoint.json"
    atomic.write_text(path, "old")

    def full(fd: int) -> None:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(os, "fsync", full)
    with pytest.raises(OutputError) as caught:
        atomic.write_text(path, "new")
    assert str(caught.value) == f"{path}: cannot write: No space left on device"
    assert path.read_text() == "old" and os.listdir(tmp_path) == ["checkpoint.json"]


def test_a_folder_that_takes_no_new_file_names_the_file_and_the_folder(tmp_path: Path,
                                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    # /proc exists but refuses a new file; mkstemp fails there, not in mkdir.
    def refuse(*args: object, **kwargs: object) -> None:
        raise OSError(errno.ENOENT, os.strerror(errno.ENOENT))

    monkeypatch.setattr(atomic.tempfile, "mkstemp", refuse)
    path = tmp_path / "x.png"
    with pytest.raises(OutputError) as caught:
        atomic.write_text(path, "x")
    assert str(caught.value) == f"{path}: cannot create a file in {tmp_path}: No such file or directory"


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux's /proc")
def test_maze_show_into_proc_names_the_picture(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["maze", "show", str(MAZE1), "-o", "/proc/x.png"])
    assert result.exit_code == 1
    assert result.output.startswith("Error: /proc/x.png: cannot create a file in /proc: ")
    assert result.output.count("\n") == 1


@pytest.fixture(scope="module")
def best_json(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return evolve_best(tmp_path_factory.mktemp("run"))


def _blocked(tmp_path: Path) -> Path:
    """A folder that cannot be made: its parent is a file (root ignores permission bits)."""
    blocker = tmp_path / "blocker"
    blocker.write_text("a file, not a folder")
    return blocker / "out"


def _commands(tmp_path: Path, best_json: Path) -> dict[str, list[str]]:
    out = _blocked(tmp_path)
    obs = tmp_path / "obs.csv"
    obs.write_text("behaviour,x0,y0,heading0,x1,y1,heading1\n"
                   + "".join(f"FORW,0,0,90,{0.1 * i:g},12,{88 + i}\n" for i in range(4)))
    return {
        "maze show": ["maze", "show", str(MAZE1), "-o", str(out / "m.png")],
        "replay": ["replay", str(best_json), "-o", str(out / "p.png")],
        "calibrate": ["calibrate", str(obs), "-o", str(out / "gait.yaml")],
        "evolve": ["evolve", str(REPO / "configs" / "maze1.yaml"), "--out", str(out), "--generations", "0", *SMALL, "-q"],
        "sweep": ["sweep", str(REPO / "configs" / "maze1.yaml"), "--seeds", "0", "--out", str(out), "--generations", "0",
                  *SMALL, "-q"],
        "report": ["report", str(best_json.parent), "-o", str(out / "r.md")],
        "baseline": ["baseline", "random", str(REPO / "configs" / "maze1.yaml"), "--out", str(out), "--episodes", "3", "-q"],
    }


@pytest.mark.parametrize("command", ["maze show", "replay", "calibrate", "evolve", "sweep", "report", "baseline"])
def test_an_unwritable_output_folder_is_one_line(tmp_path: Path, best_json: Path, command: str) -> None:
    args = _commands(tmp_path, best_json)[command]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 1, result.output
    last = result.output.strip().splitlines()[-1]
    assert last.startswith(f"Error: {tmp_path / 'blocker'}") and "Not a directory" in last, result.output
    assert "Traceback" not in result.output


def test_a_default_runs_folder_that_cannot_be_made_is_one_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    Path("runs").write_text("a file where runs/ would go")
    result = CliRunner().invoke(main, ["evolve", str(REPO / "configs" / "maze1.yaml"), "--generations", "0", *SMALL, "-q"])
    assert result.exit_code == 1
    assert result.output.startswith("Error: runs/maze1-1-") and "Not a directory" in result.output
    assert result.output.count("\n") == 1


def test_maze_show_to_a_fifo_is_refused(tmp_path: Path) -> None:
    fifo = tmp_path / "full.png"  # a stand-in for /dev/full, which as root would really be replaced
    os.mkfifo(fifo)
    result = CliRunner().invoke(main, ["maze", "show", str(MAZE1), "-o", str(fifo)])
    assert result.exit_code == 1
    assert result.output == f"Error: {fifo}: exists and is not a regular file; not replacing it\n"
