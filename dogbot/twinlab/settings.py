"""The twin settings a twin command runs with: a config's ``twin:`` section, or the defaults, with ``--set``."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from pydantic import ValidationError

from dogbot.config import set_dotted, load_config, parse_settings
from dogbot.errors import ConfigError, UsageError
from dogbot.resources import resolve_config
from dogbot.twin.settings import TwinSettings
from dogbot.validation import config_error_from

PREFIX = "twin."


def twin_settings(config_file: str | Path | None, settings: Sequence[str]) -> tuple[TwinSettings, int, str]:
    """The twin settings, the config's seed and a name for the source (for file headers).
    Without a config only ``twin.*`` keys may be set."""
    overrides = parse_settings(settings)
    if config_file is not None:
        path = resolve_config(config_file)  # a file, or a shipped config's name
        config = load_config(path, overrides)
        return config.twin, config.seed, path.name
    data: dict[str, object] = {}
    for key, value in overrides.items():
        if not key.startswith(PREFIX):
            raise UsageError(f"without a CONFIG only {PREFIX}* keys can be set", source="--set", key=key)
        set_dotted(data, key[len(PREFIX):], value)
    try:
        return TwinSettings.model_validate(data), 0, ""
    except ValidationError as error:
        problem = config_error_from(error, "--set")  # a bad value, as with a config (exit 1)
        raise ConfigError(problem.message, source="--set", key=f"{PREFIX}{problem.key}" if problem.key else None) from None
