"""The virtual robot: a parallel board and four leg boards, seen only through registers.

``VirtualBoard`` has the same three-register interface as the real port
(``write_data``, ``write_control``, ``read_status``), so ``--port sim`` runs
the real host code. It models what the protocol specifies:

* the boards latch the data word on the nSTROBE falling edge (control bit
  STROBE going 0 -> 1, the PC inverts it);
* every leg keeps its phase bit: a latched code runs the stroke
  ``stroke_of(code, bit)`` for ``stroke_frames`` frames and moves the bit on
  (``phase_after``); BUSY (status, inverted by the PC) is up while any leg runs;
* SELECTIN picks the sensor bank shown on nERROR/SELECT/PAPEROUT/nACK;
* a board that sees no strobe for ``WATCHDOG_S`` while walking runs STOP,
  which puts its bit back at its start phase.

The body is a ``MazeSim``. The board recognises gait cycles from the strokes
the legs run (``gaits.CYCLES``), not from the words: the same word is a
different phase of a different behaviour depending on the phase bits, and a
leg put out of step by a lost strobe walks what its bits make it walk. When the
last phase of a cycle finishes, the robot moves by one
``MazeSim.step(behaviour)``, exactly one simulator step per program step, so
the gait noise is drawn from the same seeded generator in the same order as in
a plain simulator replay. A cycle that is interrupted (different strokes, or the
watchdog) does not move the robot, and neither does a lone all-STOP phase (the
resync before a change of behaviour; an IDLE cycle is two).

Time is a ``SimClock``: virtual seconds advanced by the host's sleeps, so an
episode is deterministic and may run faster than real time.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

from dogbot.hardware.gaits import CYCLES, Phase, behaviour_starting_with
from dogbot.hardware.protocol import (
    CONTROL_SELECTIN,
    CONTROL_STROBE,
    FRAME_S,
    LEGS,
    START_PHASES,
    STOP,
    WATCHDOG_S,
    control_byte,
    decode_word,
    run_phase,
    status_for,
)
from dogbot.sim.simulator import MazeSim
from dogbot.vocabulary import SENSORS


class SimClock:
    """Virtual time. ``speed`` is how many times faster than real time sleeps pass
    (``math.inf``: they do not wait at all)."""

    def __init__(self, speed: float = math.inf) -> None:
        self.t = 0.0
        self.speed = speed
        self._wall_start: float | None = None

    def now(self) -> float:
        return self.t

    def sleep(self, seconds: float) -> None:
        self.t += seconds
        if not 0 < self.speed < math.inf:
            return
        # Pace against the wall clock rather than sleeping every small step:
        # the host polls BUSY every 2 ms, and the OS overhead of that many
        # tiny sleeps would run the robot slower than ``speed``.
        wall = time.monotonic()
        if self._wall_start is None:
            self._wall_start = wall - self.t / self.speed
        ahead = self._wall_start + self.t / self.speed - wall
        if ahead > 0.005:
            time.sleep(ahead)


class VirtualBoard:
    """The robot behind a parallel port, driven only through register writes and reads."""

    def __init__(self, sim: MazeSim, clock: SimClock | None = None, trace: Callable[[float, int], None] | None = None) -> None:
        self.sim = sim
        self.clock = clock or SimClock()
        self.trace = trace
        self.data = 0
        self.control = control_byte(bank=0, strobe=False)
        self.latched: list[int] = []
        """Every word the leg boards latched, in order: what the legs were told."""
        self.strokes: list[tuple[int, ...]] = []
        """What the legs ran for each latched word (per leg, ``LEGS`` order): what they did."""
        self.phases = START_PHASES
        """Each leg's phase bit (``LEGS`` order), as it stands now."""
        self._codes = (STOP,) * len(LEGS)
        self.cycles: list[str] = []
        """Every completed gait cycle (behaviour or IDLE): what moved the robot."""
        self.watchdog_trips = 0
        self.closed = False
        self._running_until = 0.0
        self._busy_from = 0.0
        self._last_strobe = 0.0
        self._forget_cycle()

    def _forget_cycle(self) -> None:
        self._cycle: tuple[str, int] | None = None  # behaviour, index of the next expected phase
        self._pending: str | None = None  # a cycle whose last phase is running

    # -- the register interface ------------------------------------------
    def write_data(self, value: int) -> None:
        self.data = value & 0xFF

    def write_control(self, value: int) -> None:
        self._advance()
        falling_edge = bool(value & CONTROL_STROBE) and not self.control & CONTROL_STROBE
        self.control = value & 0x0F
        if falling_edge:
            self._latch(self.data)

    def read_status(self) -> int:
        self._advance()
        bank = 1 if self.control & CONTROL_SELECTIN else 0
        touched = dict(zip(SENSORS, self.sim.observe().sensors))
        return status_for(bank, touched, self.busy)

    def close(self) -> None:
        self.closed = True

    # -- the boards --------------------------------------------------------
    @property
    def busy(self) -> bool:
        return self._busy_from <= self.clock.now() < self._running_until

    def busy_edges(self) -> tuple[float, float]:
        """When BUSY rises and falls for the word latched last (both 0 before any)."""
        return self._busy_from, self._running_until

    def advance(self) -> None:
        """Catch up with the clock now (a cycle that has finished moves the robot)."""
        self._advance()

    @property
    def codes(self) -> tuple[int, ...]:
        """The code each leg runs now (LF, RF, LH, RH order of ``LEGS``)."""
        return self._codes

    @property
    def last_word(self) -> int | None:
        return self.latched[-1] if self.latched else None

    def _latch(self, word: int) -> None:
        now = self.clock.now()
        if self._pending is not None:
            # A new word while the cycle's last phase still runs: the legs
            # switch at once, so that cycle never completes.
            self._pending = None
        self.latched.append(word)
        self._last_strobe = now
        # Like the firmware, the legs start at their next 20 ms frame, not at the
        # strobe: BUSY rises then, so the host must wait for it to rise first.
        self._busy_from = (math.floor(now / FRAME_S) + 1) * FRAME_S
        decoded = decode_word(word)
        self._codes = tuple(decoded[leg] for leg in LEGS)
        strokes, self.phases = run_phase(self._codes, self.phases)
        self.strokes.append(strokes)
        self._running_until = self._busy_from + Phase(word, strokes).seconds
        self._parse(strokes)
        # Last: the legs have taken the word whatever the trace does.
        if self.trace is not None:
            self.trace(now, word)

    def _parse(self, strokes: tuple[int, ...]) -> None:
        if self._cycle is not None:
            name, index = self._cycle
            if CYCLES[name][index].strokes == strokes:
                self._cycle = (name, index + 1) if index + 1 < len(CYCLES[name]) else None
                if self._cycle is None:
                    self._pending = name
                return
        self._cycle = None  # any other strokes break the cycle in progress
        name = behaviour_starting_with(strokes)
        if name is None:
            return  # legs move, but not in any gait this robot knows: no step
        self._cycle = (name, 1)  # every cycle has two phases or more (gaits._check_tables)

    def _advance(self) -> None:
        """Catch up with the clock: finish a completed cycle, or trip the watchdog."""
        now = self.clock.now()
        if self._pending is not None and now >= self._running_until:
            name, self._pending = self._pending, None
            self.sim.step(name)
            self.cycles.append(name)
        if now - self._last_strobe >= WATCHDOG_S and any(code != STOP for code in self._codes):
            # The boards left walking run STOP on their own: back to their start phase.
            self.watchdog_trips += 1
            self.phases = START_PHASES  # (a leg whose last code was STOP is there already)
            self._codes = (STOP,) * len(LEGS)
            self._cycle = None

    # -- tracker and referee: the virtual robot knows where it is -----------
    def reset(self, seed: int | None = None) -> None:
        """Put the robot at the maze's start with a fresh noise generator."""
        self.sim.reset(seed)
        self._forget_cycle()

    def pose(self) -> tuple[float, float, float]:
        observation = self.sim.observe()
        return observation.x, observation.y, observation.heading

    def distance_to_goal(self) -> float:
        return self.sim.distance_to_goal()

    def goal_reached(self) -> bool:
        return self.sim.goal_reached()

    def obstacle_to_goal(self) -> bool:
        return self.sim.obstacle_to_goal()
