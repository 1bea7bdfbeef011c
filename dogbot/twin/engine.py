"""MuJoCo is the optional ``twin`` extra: import it here, and only here, with a one-line error."""

from __future__ import annotations

from types import ModuleType

from dogbot.errors import DogbotError

NEEDS_MUJOCO = "the MuJoCo twin needs the 'twin' extra: pip install 'dogbot[twin]' (from a checkout: pip install -e '.[twin]')"


def mujoco() -> ModuleType:
    """The ``mujoco`` module, or a DogbotError saying which extra to install."""
    try:
        import mujoco as module
    except ImportError as error:
        if (error.name or "").split(".")[0] != "mujoco":
            raise
        raise DogbotError(NEEDS_MUJOCO) from None
    return module
