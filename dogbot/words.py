"""Words for messages: counting ("1 run", "2 runs") and listing ("a, b or c")."""

from __future__ import annotations


def count(number: int, noun: str, plural: str | None = None) -> str:
    """``count(1, "run")`` -> "1 run"; ``count(3, "run folder")`` -> "3 run folders"."""
    return f"{number} {noun if number == 1 else plural or noun + 's'}"


def either(choices: list[str]) -> str:
    """``either(["a", "b", "c"])`` -> "a, b or c"."""
    return choices[0] if len(choices) == 1 else f"{', '.join(choices[:-1])} or {choices[-1]}"
