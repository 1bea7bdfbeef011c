"""dogbot.lifeline: a process started by another exits when that one dies, by the kernel's
signal on Linux or, where that is missing, by the watchdog thread."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from .support.stopping import alive, survivors

REPO = Path(__file__).resolve().parents[1]
# The grandchild: dies with the parent whose pid it is given, then would sleep a minute.
GRANDCHILD = textwrap.dedent("""
    import sys, time
    from dogbot import lifeline
    if sys.argv[2] == "watchdog":
        lifeline._kill_at_parent_death = lambda: False  # as on a system without prctl
    lifeline.die_with_parent(int(sys.argv[1]))
    open(sys.argv[3], "w").close()  # ready
    time.sleep(60)
""")
# The child: starts the grandchild, waits until it is ready, dies without a word.
CHILD = textwrap.dedent("""
    import os, subprocess, sys, time
    ready = sys.argv[3]
    grandchild = subprocess.Popen([sys.executable, "-c", sys.argv[1], str(os.getpid()), sys.argv[2], ready])
    print(grandchild.pid, flush=True)
    while not os.path.exists(ready):
        time.sleep(0.01)
    os._exit(0)
""")


@pytest.mark.parametrize("how", ["prctl", "watchdog"])
def test_a_process_exits_when_its_parent_dies(tmp_path: Path, how: str) -> None:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in (str(REPO), os.environ.get("PYTHONPATH", "")) if p)}
    if how == "prctl" and not sys.platform.startswith("linux"):
        pytest.skip("PR_SET_PDEATHSIG is Linux's")
    child = subprocess.run([sys.executable, "-c", CHILD, GRANDCHILD, how, str(tmp_path / "ready")],
                           capture_output=True, text=True, env=env, timeout=60)
    assert child.returncode == 0, child.stderr
    grandchild = int(child.stdout.split()[0])
    (tmp_path / "pids").mkdir()
    (tmp_path / "pids" / str(grandchild)).touch()
    assert survivors(tmp_path / "pids", 10) == []
    assert not alive(grandchild)


def test_a_parent_already_gone_is_noticed_at_once() -> None:
    # The race PR_SET_PDEATHSIG leaves: the parent died before the child asked.
    code = "from dogbot import lifeline; lifeline.die_with_parent(1); print('still here')"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                          env={**os.environ, "PYTHONPATH": str(REPO)})
    assert done.returncode == 1 and "still here" not in done.stdout
