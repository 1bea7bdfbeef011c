"""``sweep.json``: what a sweep folder holds (configs, seeds, overrides), written atomically.

A sweep folder is one comparison: every run in it shares the same overrides.
Calling the sweep again with more seeds or configs extends it; a different
override set would mix unlike runs in one folder, so it is refused.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from dogbot.atomic import write_json
from dogbot.errors import ConfigError
from dogbot.validation import read_json

MANIFEST = "sweep.json"
FORMAT = "dogbot-sweep"
VERSION = 1
GENERATIONS_KEY = "evolution.generations"


@dataclass
class Manifest:
    configs: dict[str, str] = field(default_factory=dict)  # config name -> config file (absolute)
    seeds: list[int] = field(default_factory=list)
    overrides: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {"format": FORMAT, "version": VERSION, "configs": self.configs, "seeds": self.seeds,
                "overrides": self.overrides}


def read_manifest(directory: Path) -> Manifest | None:
    path = directory / MANIFEST
    if not path.exists():
        return None
    data = read_json(path)
    if not isinstance(data, dict) or data.get("format") != FORMAT or data.get("version") != VERSION:
        raise ConfigError(f"not a {FORMAT} version {VERSION} manifest", source=path)
    configs, seeds, overrides = data.get("configs"), data.get("seeds"), data.get("overrides")
    if not (isinstance(configs, dict) and isinstance(seeds, list) and isinstance(overrides, dict)):
        raise ConfigError("malformed manifest: needs configs, seeds and overrides", source=path)
    for i, seed in enumerate(seeds):
        if type(seed) is not int or seed < 0:
            raise ConfigError(f"expected a whole number >= 0, got {seed!r}", source=path, key=f"seeds[{i}]")
    return Manifest(dict(configs), list(seeds), dict(overrides))


def merge_manifest(directory: Path, wanted: Manifest) -> Manifest:
    """The manifest after this invocation: the old one extended, or an error if they disagree."""
    path = directory / MANIFEST
    old = read_manifest(directory)
    # Compare as JSON would store them, so 1000 == 1000 and (1, 2) == [1, 2].
    overrides = json.loads(json.dumps(wanted.overrides))
    if old is None:
        return Manifest(dict(wanted.configs), list(wanted.seeds), overrides)
    if old.overrides != overrides:
        raise ConfigError(
            f"this sweep was started with {_settings(old.overrides)}; this call gives {_settings(overrides)}. "
            "Repeat the original options, or use another --out for a different setting", source=path, key="overrides")
    configs = dict(old.configs)
    for name, file in wanted.configs.items():
        if configs.setdefault(name, file) != file:
            raise ConfigError(f"config name {name!r} is {configs[name]} in this sweep, not {file}",
                              source=path, key="configs")
    return Manifest(configs, old.seeds + [s for s in wanted.seeds if s not in old.seeds], overrides)


def write_manifest(directory: Path, manifest: Manifest) -> None:
    write_json(directory / MANIFEST, manifest.to_json())


def _settings(overrides: dict[str, Any]) -> str:
    """The options that give ``overrides``, as the user would type them."""
    if not overrides:
        return "no --set or --generations"
    words = [f"--set {k}={json.dumps(v)}" for k, v in sorted(overrides.items()) if k != GENERATIONS_KEY]
    if GENERATIONS_KEY in overrides:
        words.append(f"--generations {overrides[GENERATIONS_KEY]}")  # what --generations N stores
    return " ".join(words)
