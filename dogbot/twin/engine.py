"""MuJoCo is the optional ``twin`` extra: import it here, and only here, with a one-line error."""

from __future__ import annotations

import os
from types import ModuleType

from dogbot.errors import DogbotError

NEEDS_MUJOCO = "the MuJoCo twin needs the 'twin' extra: pip install 'dogbot[twin]' (from a checkout: pip install -e '.[twin]')"


def mujoco() -> ModuleType:
    """The ``mujoco`` module, or a DogbotError saying which extra to install."""
    # Offscreen rendering (the GIF of `dogbot twin show`) needs a headless GL; EGL
    # works without a display. MuJoCo reads this once, at import; a user's choice wins.
    os.environ.setdefault("MUJOCO_GL", "egl")
    try:
        import mujoco as module
    except ImportError as error:
        if (error.name or "").split(".")[0] != "mujoco":
            raise
        raise DogbotError(NEEDS_MUJOCO) from None
    return module
