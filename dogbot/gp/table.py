"""Strict programs as 64-entry truth tables, and the controller that runs one.

In strict typing a program is a pure function of the six sensor bits, so it is
compiled once to a table, ``table[sensor_index(sensors)]`` being the action for
that reading. Tables are tuples of strings: hashable, so a caller can evaluate
each distinct table once, and cheap to pickle to worker processes.

The table is built with bit masks rather than 64 tree walks: every node is given
the set of readings (a 64-bit int) that reach it, so each node is visited once.

The way back, ``table_tokens``, writes any table as a strict program: the
smallest decision tree of ``IF_NOT`` nodes, so a policy learned as a table (the
baselines of ``dogbot.baseline``) is a program like any evolved one.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Final

from deap import gp

from dogbot.vocabulary import (
    ACTIONS,
    SENSORS,
    SensorTuple,
    sensor_index,
    sensors_from_index,
)

READINGS: Final = 1 << len(SENSORS)
ALL: Final = (1 << READINGS) - 1
_SENSOR_MASK: Final = {
    name: sum(1 << i for i in range(READINGS) if sensors_from_index(i)[bit]) for bit, name in enumerate(SENSORS)
}

Table = tuple[str, ...]

_READINGS: Final = tuple(sensors_from_index(i) for i in range(READINGS))


def truth_table(tree: gp.PrimitiveTree) -> Table:
    """The action of a strict program for each of the 64 readings.

    Raises ValueError if ``tree`` is not strictly typed (an action where a
    condition belongs or the reverse).
    """
    table: list[str] = [""] * READINGS
    end = _fill(tree, 0, ALL, table)
    if end != len(tree):
        raise ValueError(f"tree has {len(tree) - end} nodes after its end")
    return tuple(table)


def _fill(tree: gp.PrimitiveTree, i: int, reach: int, table: list[str]) -> int:
    """Write the action of the subtree at ``i`` for the readings in ``reach``;
    return the index after the subtree."""
    node = tree[i]
    name = node.name
    if node.arity == 0:
        if name not in ACTIONS:
            raise ValueError(f"{name} at node {i} is not an action")
        while reach:
            low = reach & -reach
            table[low.bit_length() - 1] = name
            reach ^= low
        return i + 1
    conditions = node.arity - 2
    masks = []
    for k in range(conditions):
        sensor = tree[i + 1 + k].name
        if sensor not in _SENSOR_MASK:
            raise ValueError(f"{sensor} at node {i + 1 + k} is not a sensor")
        masks.append(_SENSOR_MASK[sensor])
    if name == "IF_NOT":
        then = ALL ^ masks[0]
    elif name == "IF_AND":
        then = masks[0] & masks[1]
    else:
        then = masks[0] | masks[1]
    after = _fill(tree, i + 1 + conditions, reach & then, table)
    return _fill(tree, after, reach & ~then, table)


def table_tokens(table: Table) -> list[str]:
    """The smallest strict program of ``IF_NOT`` nodes whose truth table is ``table``, as tokens.

    Exact: every sub-cube of readings (some sensors fixed) gets its smallest tree,
    the sensor to test first chosen by trying each (3**6 sub-cubes, so cheap). Ties
    go to the sensor first in SENSORS order, so the result is the same every time.
    At most 7 levels deep (six tests and an action).
    """
    if len(table) != READINGS or any(action not in ACTIONS for action in table):
        raise ValueError(f"a table has {READINGS} entries, each one of {', '.join(ACTIONS)}")

    @lru_cache(maxsize=None)
    def smallest(fixed: int, values: int) -> tuple[str, ...]:
        """The smallest tree for the readings whose bits in ``fixed`` equal ``values``."""
        actions = {table[i] for i in range(READINGS) if i & fixed == values}
        if len(actions) == 1:
            return (actions.pop(),)
        best: tuple[str, ...] | None = None
        for bit, sensor in enumerate(SENSORS):
            mask = 1 << bit
            if fixed & mask:
                continue
            # IF_NOT(sensor, then, else): ``then`` where the sensor reads False.
            tree = ("IF_NOT", sensor, *smallest(fixed | mask, values), *smallest(fixed | mask, values | mask))
            if best is None or len(tree) < len(best):
                best = tree
        assert best is not None  # a sub-cube with two actions has a free sensor
        return best

    return list(smallest(0, 0))


class TableController:
    """Runs a strict program from its truth table; stateless, so ``reset`` does nothing."""

    __slots__ = ("table", "_by_reading")

    def __init__(self, table: Table):
        if len(table) != READINGS:
            raise ValueError(f"a table has {READINGS} entries, got {len(table)}")
        self.table: Table = tuple(table)
        # A dict keyed by the reading itself skips computing the 6-bit index,
        # which is most of the cost of a call (bool tuples hash fast).
        self._by_reading = dict(zip(_READINGS, self.table))

    def reset(self) -> None:
        """Nothing to forget: the action depends on the current reading alone."""

    def __call__(self, sensors: SensorTuple) -> str:
        try:
            return self._by_reading[sensors]
        except (KeyError, TypeError):  # not a 6-tuple of bools, e.g. a list or 0/1 ints
            if len(sensors) != len(SENSORS):
                raise ValueError(f"expected {len(SENSORS)} sensor values, got {len(sensors)}") from None
            return self.table[sensor_index(tuple(sensors))]  # type: ignore[arg-type]

    def __reduce__(self) -> tuple:
        return (TableController, (self.table,))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, TableController) and other.table == self.table

    def __hash__(self) -> int:
        return hash(self.table)

    def __repr__(self) -> str:
        return f"TableController({self.table!r})"
