"""Reading and validating input files (mazes, configs, program records, checkpoints, images).

Every problem becomes one ``ConfigError`` line: ``<file>: <key path>: <what>``.
``read_bytes``, ``read_text`` and ``read_json`` say the same things in the same
words for a missing or unreadable file everywhere; ``read_yaml`` adds YAML
syntax errors and duplicate keys, and ``config_error_from`` does the same for a
pydantic ``ValidationError``.
"""

from __future__ import annotations

import difflib
import json
from pathlib import Path
from typing import Any

import pydantic
import yaml
from pydantic_core import PydanticCustomError

from dogbot.errors import ConfigError

MISSING = "no such file"


def read_bytes(path: str | Path, *, missing: str = MISSING) -> bytes:
    """A file's bytes; ``missing`` is the message for a file that is not there."""
    try:
        return Path(path).read_bytes()
    except FileNotFoundError:
        raise ConfigError(missing, source=path) from None
    except OSError as error:
        raise ConfigError(f"cannot read: {error.strerror or error}", source=path) from None


def read_text(path: str | Path, *, encoding: str = "utf-8", missing: str = MISSING) -> str:
    try:
        return read_bytes(path, missing=missing).decode(encoding)
    except UnicodeDecodeError:
        raise ConfigError(f"not {encoding} text", source=path) from None


def read_json(path: str | Path, *, missing: str = MISSING) -> Any:
    try:
        return json.loads(read_text(path, missing=missing))
    except json.JSONDecodeError as error:
        raise ConfigError(f"not valid JSON (truncated?): {error}", source=path) from None
    except (RecursionError, ValueError) as error:
        raise ConfigError(f"not a dogbot file: {unreadable_value(error)}", source=path) from None


def unreadable_value(error: RecursionError | ValueError) -> str:
    """Why a parser gave up on well-formed text: nesting too deep, or an integer too long
    for Python to convert (its 4300-digit limit); no dogbot file holds either."""
    if isinstance(error, RecursionError):
        return "nested too deeply"
    return str(error).split(";")[0]


UNKNOWN_KEY = "unknown_key"  # the error type of a key no schema field has


class Schema(pydantic.BaseModel):
    """The base of every file schema (configs, mazes, checkpoints): unknown keys are
    errors, values are not coerced (YAML's "3" stays a string), and a validated
    record cannot change afterwards.

    Two rules hold for every schema, so for files and ``--set`` alike:

    - a section given in part is merged over its default, so that
      ``robot: {gait: {FORW: {turn: -0.16}}}`` keeps the default FORW step;
    - an unknown key is reported before anything else it may have caused (a
      misspelt required key is "unknown", not "missing"), with the closest known
      key when there is one: ``goal.raduis: unknown key; did you mean radius?``.
    """

    # Not a number or an infinity is never a setting: it would pass a bound such as ge=0 and
    # surface as a traceback deep in the simulator, or as NaN fitness.
    model_config = pydantic.ConfigDict(extra="forbid", strict=True, frozen=True, allow_inf_nan=False)

    @pydantic.model_validator(mode="before")
    @classmethod
    def _known_keys_over_defaults(cls, data: Any) -> Any:
        if not isinstance(data, dict):
            return data  # a model instance, or a wrong type pydantic reports itself
        fields = cls.model_fields
        if not data.keys() <= fields.keys():
            key = next(k for k in data if k not in fields)  # the first, in the file's order
            close = difflib.get_close_matches(str(key), list(fields), n=1)
            hint = f"; did you mean {close[0]}?" if close else ""
            raise PydanticCustomError(UNKNOWN_KEY, "unknown key{hint}", {"key": str(key), "hint": hint})
        parts = [name for name, value in data.items() if isinstance(value, dict) and isinstance(fields[name].default, Schema)]
        if not parts:
            return data  # the common case (every record evolution writes): nothing to merge
        # Deeper levels merge by their own section's rule.
        return {**data, **{name: {**fields[name].default.model_dump(), **data[name]} for name in parts}}

# What a pydantic type error expected, in a YAML user's words.
_EXPECTED = {
    "float_type": "a number",
    "float_parsing": "a number",
    "int_type": "an integer",
    "int_parsing": "an integer",
    "int_from_float": "an integer",
    "string_type": "a string",
    "bool_type": "true or false",
    "list_type": "a list",
    "tuple_type": "a list",
    "dict_type": "a mapping",
    "model_type": "a mapping",
    "model_attributes_type": "a mapping",
}


def describe(value: Any) -> str:
    """A short, YAML-flavoured description of a parsed value, for error messages."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return f"a boolean ({str(value).lower()})"
    if isinstance(value, int):
        return f"an integer ({value})"
    if isinstance(value, float):  # 10.0 stays 10.0: next to "expected an integer" it must not read as 10
        return f"a number ({value:.1f})" if value.is_integer() and abs(value) < 1e16 else f"a number ({value:g})"
    if isinstance(value, str):
        shown = value if len(value) <= 30 else value[:27] + "..."
        return f"a string ({shown!r})"
    if isinstance(value, (list, tuple)):
        return f"a list of {len(value)}"
    if isinstance(value, dict):
        return "a mapping"
    return type(value).__name__


def key_path(loc: tuple[int | str, ...]) -> str:
    """``("walls", 2, 1)`` -> ``walls[2][1]``; ``("start", "x")`` -> ``start.x``.
    A tagged union's tag, written ``<name>``, is no key the user wrote: it is left out."""
    path = ""
    for part in loc:
        if isinstance(part, str) and part.startswith("<") and part.endswith(">"):
            continue
        if isinstance(part, int):
            path += f"[{part}]"
        else:
            path += f".{part}" if path else str(part)
    return path


def _yaml_number_hint(value: Any) -> str:
    """YAML (1.1, as PyYAML reads it) takes ``1e9`` for text: a number needs ``1.0e+9`` or its digits.
    Only exponent forms get the hint; a quoted ``'40'`` is text on purpose."""
    if isinstance(value, str) and "e" in value.lower():
        try:
            number = float(value)
        except ValueError:
            return ""
        if number.is_integer() and abs(number) < 1e15:
            return f": YAML reads {value} as text; write {int(number)}"
        return f": YAML reads {value} as text; write a dot and a signed exponent, e.g. 1.0e+9"
    return ""


SHA256_PATTERN = r"^[0-9a-f]{64}$"
_PATTERNS = {SHA256_PATTERN: "a SHA-256 digest (64 lowercase hex digits)"}
"""What each ``Field(pattern=...)`` of the schemas asks for, in words."""


def _message(error: Any) -> str:
    kind = error["type"]
    if kind == "extra_forbidden":
        return "unknown key"
    if kind == "missing":
        return "missing (required)"
    if kind in _EXPECTED:
        return f"expected {_EXPECTED[kind]}, got {describe(error['input'])}{_yaml_number_hint(error['input'])}"
    if kind == "string_pattern_mismatch":  # pydantic prints the regular expression
        return f"expected {_PATTERNS.get(error['ctx']['pattern'], 'text of another form')}, got {describe(error['input'])}"
    message = str(error["msg"])
    # pydantic words bounds as "Input should be greater than 0"; say what the user wrote.
    if message.startswith("Input should be "):
        return f"must be {message[len('Input should be '):]}, got {describe(error['input'])}"
    # A ValueError raised in a validator arrives as "Value error, <our text>".
    for prefix in ("Value error, ", "Assertion failed, "):
        if message.startswith(prefix):
            return message[len(prefix):]
    return message


def config_error_from(error: pydantic.ValidationError, source: str | Path, prefix: str = "") -> ConfigError:
    """The first problem in ``error`` as a one-line ConfigError with its key path (under
    ``prefix``, the key of the validated value inside its file, e.g. ``learner``).

    Only the first error is reported: one line per run, the user fixes it and
    reruns. Use as ``raise config_error_from(e, path) from None``.
    """
    first = error.errors(include_url=False)[0]
    loc = tuple(first["loc"])
    if first["type"] == UNKNOWN_KEY:  # raised by the section that holds the key: name the key itself
        loc += (first["ctx"]["key"],)
    key = key_path(loc)
    if prefix:
        key = prefix + (f".{key}" if key else "")
    return ConfigError(_message(first), source=source, key=key or None)


class _UniqueKeyLoader(yaml.SafeLoader):
    """SafeLoader that rejects a key given twice in one mapping (PyYAML keeps the last silently)."""


def _construct_mapping(loader: _UniqueKeyLoader, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
    seen: set[Any] = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)  # type: ignore[no-untyped-call]
        try:
            hash(key)
        except TypeError:  # "? [a]": a list or mapping as a key, which no dogbot file has
            raise yaml.constructor.ConstructorError(
                None, None, f"a {type(key).__name__} as a key", key_node.start_mark
            ) from None
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark
            )
        seen.add(key)
    return loader.construct_mapping(node, deep=deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def read_yaml(path: str | Path) -> tuple[Any, bytes]:
    """Parse a YAML file; return the data and the raw bytes (for hashing).

    A missing file, a syntax error or a duplicate key is a one-line ConfigError
    naming the line.
    """
    raw = read_bytes(path)
    try:
        text = raw.decode("utf-8")  # as every dogbot file (PyYAML would guess UTF-16 from two bytes)
    except UnicodeDecodeError:
        raise ConfigError("not utf-8 text", source=path) from None
    try:
        data = yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 - a SafeLoader subclass
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        what = error.problem or error.context or "invalid YAML"
        raise ConfigError(f"YAML syntax error{where}: {what}", source=path) from None
    except yaml.YAMLError as error:
        raise ConfigError(f"YAML syntax error: {str(error).splitlines()[0]}", source=path) from None
    except (RecursionError, ValueError) as error:
        raise ConfigError(f"not a dogbot file: {unreadable_value(error)}", source=path) from None
    return data, raw
