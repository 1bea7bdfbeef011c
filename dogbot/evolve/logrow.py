"""One row of a run's log: a generation as evaluated. The one schema behind the
checkpoint's ``log``, ``log.csv`` and what ``dogbot report`` reads back."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import pydantic

from dogbot.validation import Schema


class LogRow(Schema):
    # No NaN or infinity (the Schema base refuses them): a NaN fitness cannot be ranked.
    generation: int = pydantic.Field(ge=0)
    evaluations: int = pydantic.Field(ge=0)  # episodes run (cache hits cost none)
    cache_hits: int = pydantic.Field(ge=0)
    best: float
    mean: float
    median: float
    reached_goal: int = pydantic.Field(ge=0)  # programs that reached the goal in every trial
    mean_size: float
    max_size: int
    elapsed_s: float
    # Novelty search only.
    mean_novelty: float | None = None
    archive: int | None = None

    def to_json(self) -> dict[str, Any]:
        return self.model_dump(exclude_none=True)

    @classmethod
    def from_csv(cls, row: Mapping[str, str]) -> LogRow:
        """A log.csv row (strings; an empty cell is a column this run does not have)."""
        return cls.model_validate({k: v for k, v in row.items() if v not in ("", None)}, strict=False)


REQUIRED_COLUMNS = tuple(name for name, field in LogRow.model_fields.items() if field.is_required())
OPTIONAL_COLUMNS = tuple(name for name, field in LogRow.model_fields.items() if not field.is_required())


def csv_columns(log: Sequence[Mapping[str, Any]]) -> tuple[str, ...]:
    """log.csv's header: every required column, and the optional ones this run logs."""
    return REQUIRED_COLUMNS + tuple(k for k in OPTIONAL_COLUMNS if log and k in log[0])
