"""Start a dogbot command in a subprocess that a hook stops at a chosen generation."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Literal

HOOK = Path(__file__).resolve().parent / "signal_hook"
REPO = Path(__file__).resolve().parents[2]


def start_stopped_at(args: list[str], at: int | Literal["validation"], signal_name: str, target: str = "self",
                     pids: Path | None = None) -> subprocess.Popen:
    """``python -m dogbot ARGS`` whose process (``self``) or whose worker's parent
    (``parent``) gets ``signal_name`` right after a checkpoint of generation ``at``,
    or (``validation``) as a validation worker starts on its episodes. With ``pids``,
    each of its processes leaves a file named by its pid in that folder."""
    env = {**os.environ, "DOGBOT_TEST_SIGNAL": f"{at}:{signal_name}:{target}"}
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(HOOK), str(REPO), os.environ.get("PYTHONPATH", "")) if p)
    if pids is not None:
        pids.mkdir(parents=True, exist_ok=True)
        env["DOGBOT_TEST_PIDS"] = str(pids)
    return subprocess.Popen([sys.executable, "-m", "dogbot", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=env, start_new_session=True)


def alive(pid: int) -> bool:
    """True while ``pid`` runs (a zombie has stopped)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):
        return False
    return state not in ("Z", "X")


def survivors(pids: Path, within_s: float) -> list[int]:
    """The processes recorded in ``pids`` still running after up to ``within_s`` seconds.
    Each of them is then killed, so that a failing test leaves none behind."""
    deadline = time.monotonic() + within_s
    while True:
        running = [pid for pid in map(int, os.listdir(pids)) if alive(pid)]
        if not running or time.monotonic() > deadline:
            break
        time.sleep(0.02)
    for pid in running:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    return running
