"""Programs as prefix token lists, and their safe loading from user files.

``["IF_NOT", "SL", "FORW", "BACK"]`` is ``IF_NOT(SL, FORW, BACK)``. Loading
checks every token against the primitive set (known name, argument type, depth
limit, nothing missing, nothing left over) and builds the tree from the set's
own node objects. Nothing is ever evaluated: DEAP's ``PrimitiveTree.from_string``
calls ``eval`` on unknown tokens, so it is not used.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from deap import gp

from dogbot.errors import ConfigError


def split_program_text(text: str) -> list[str]:
    """``"IF_NOT SL FORW LEFT"``, comma-separated or a token list pasted from a
    best.json, as its tokens. It only splits: ``from_tokens`` checks them."""
    return text.translate(str.maketrans(",[]\"'", "     ")).split()


def to_tokens(tree: gp.PrimitiveTree) -> list[str]:
    """The node names of ``tree`` in prefix order."""
    return [node.name for node in tree]


def _names(pset: gp.PrimitiveSetTyped) -> str:
    return ", ".join(pset.mapping)


def from_tokens(
    tokens: Any,
    pset: gp.PrimitiveSetTyped,
    max_depth: int,
    source: str | Path,
    key: str = "program",
) -> gp.PrimitiveTree:
    """Parse a prefix token list read from ``source`` into a tree of ``pset``.

    ``key`` is the token list's key path in the file; an error names the
    offending token as ``key[i]``. ``max_depth`` counts levels (a lone terminal
    is 1). Raises :class:`ConfigError` on anything but a well-formed program.
    """

    def fail(message: str, at: int | None = None) -> ConfigError:
        return ConfigError(message, source=source, key=key if at is None else f"{key}[{at}]")

    if not isinstance(tokens, list):
        raise fail(f"expected a list of tokens, got {type(tokens).__name__}")
    if not tokens:
        raise fail("empty program")
    nodes = []
    # Argument slots still to fill, innermost last: (type, level, parent index).
    pending: list[tuple[type, int, int | None]] = [(pset.ret, 1, None)]
    for i, token in enumerate(tokens):
        if not isinstance(token, str):
            raise fail(f"expected a token name, got {type(token).__name__} {token!r}", i)
        node = pset.mapping.get(token)
        if node is None:
            raise fail(f"unknown token {token!r}; expected one of {_names(pset)}", i)
        if not pending:
            raise fail(f"extra token {token!r} after the end of the program", i)
        want, level, parent = pending.pop()
        if node.ret is not want:
            where = "the program" if parent is None else f"{tokens[parent]} at {key}[{parent}]"
            raise fail(f"{token} is {_article(node.ret)} where {where} needs {_article(want)}", i)
        if level > max_depth:
            raise fail(f"program is deeper than the limit of {max_depth} levels", i)
        nodes.append(node)
        pending.extend((arg, level + 1, i) for arg in reversed(getattr(node, "args", ())))
    if pending:
        parent = pending[-1][2]
        assert parent is not None  # the root slot is always filled by token 0
        missing = sum(1 for slot in pending if slot[2] == parent)
        arity = nodes[parent].arity
        raise fail(
            f"truncated program: {tokens[parent]} needs {arity} arguments, got {arity - missing}", parent
        )
    return gp.PrimitiveTree(nodes)


def _article(type_: type) -> str:
    label = getattr(type_, "label", type_.__name__)
    return f"an {label}" if label[0] in "aeiou" else f"a {label}"
