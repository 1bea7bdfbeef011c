"""A program's figures in maze-family mazes it has not met, kept in its best.json.

A family run's ``validation`` block is measured in the first
``evolution.validation.mazes`` test mazes, and a solved run's winner was
chosen there. ``dogbot validate BEST --family CONFIG --skip-mazes N
--record`` measures it in test mazes after those and stores the result as
best.json's ``held_out`` block: the validation block's figures plus a
``test`` entry saying how they were made (the family config, the mazes
skipped, the ``--set`` changes, the body). ``dogbot report`` puts the blocks of
a group's runs side by side; only blocks made the same way are compared.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Annotated, Any

import pydantic

from dogbot.atomic import write_json
from dogbot.config import ExperimentConfig
from dogbot.errors import ConfigError, UsageError
from dogbot.programfile import ReadBack, ValidationBlock
from dogbot.validation import config_error_from, read_json

KEY = "held_out"
RECORD_FILE = "best.json"


def check_recordable(file: str, index_given: bool) -> Path:
    """The best.json ``--record`` will write into, refused before any episode runs."""
    path = Path(file)
    if path.name != RECORD_FILE or index_given:
        raise UsageError(f"writes into a run's {RECORD_FILE}, not {path.name}" + ("#N" if index_given else ""),
                         source="--record")
    if not isinstance(read_json(path), dict):
        raise ConfigError("not a program record (a JSON object)", source=path)
    return path


def test_entry(config: ExperimentConfig, trials: int, skip_mazes: int, settings: Mapping[str, Any],
               body: str) -> dict[str, Any]:
    """How a held-out block was made (what two blocks must share to be compared): the
    family's mazes and episodes, validation's settings, the mazes skipped, ``--set``, the body."""
    assert config.family is not None
    return {"family": config.family.model_dump(mode="json", exclude={"drawn"}),
            "episode": config.episode.model_dump(mode="json"),
            "validation": config.evolution.validation.model_dump(mode="json"), "trials_per_maze": trials,
            "skip_mazes": skip_mazes, "settings": {k: settings[k] for k in sorted(settings)}, "body": body}


def record(path: Path, block: dict[str, Any], test: dict[str, Any], program: list[str]) -> None:
    """Store ``block`` (a validation block of ``program``) with ``test`` as the record's held-out
    block, atomically; the rest of the record is left as it was. Refused when the record no
    longer holds ``program``: a run resumed meanwhile (a sweep, say) may have written another best,
    which must not be given these figures."""
    data = read_json(path)
    if not isinstance(data, dict) or data.get("program") != program:
        raise ConfigError("was rewritten with another program while this one was validated (a run going on "
                          "in its folder?); nothing recorded: validate it again when the run is done",
                          source=path, key="program")
    data[KEY] = {**block, "test": test}
    write_json(path, data)


def read(folder: Path) -> dict[str, Any] | None:
    """The held-out block of the run in ``folder``, if its best.json has one."""
    path = folder / RECORD_FILE
    if not path.is_file():
        return None
    data = read_json(path)
    block = data.get(KEY) if isinstance(data, dict) else None
    if block is None:
        return None
    if not isinstance(block, dict):
        raise ConfigError("not a held-out block of dogbot validate --record", source=path, key=KEY)
    try:
        HeldOutBlock.model_validate(block)
    except pydantic.ValidationError as error:
        raise config_error_from(error, path, KEY) from None
    return block


class _Figures(ReadBack):
    """The block's ``family`` figures the report reads."""

    mazes: int = pydantic.Field(ge=1)
    passed: int = pydantic.Field(ge=0)

    @pydantic.model_validator(mode="after")
    def _at_most_all(self) -> "_Figures":
        if self.passed > self.mazes:
            raise ValueError(f"passed: {self.passed} of {self.mazes} mazes")
        return self


class _Validation(ReadBack):
    min_rate: Annotated[float, pydantic.Strict(False)] = pydantic.Field(ge=0, le=1)
    min_mazes: Annotated[float, pydantic.Strict(False)] = pydantic.Field(ge=0, le=1)


class _Test(ReadBack):
    """How the block was made (``test_entry``), as far as the report reads and compares it."""

    family: dict[str, Any]
    validation: _Validation
    trials_per_maze: int = pydantic.Field(ge=1)
    skip_mazes: int = pydantic.Field(ge=0)
    settings: dict[str, Any]
    body: str


class HeldOutBlock(ValidationBlock):
    family: _Figures
    passed: bool
    test: _Test
