"""``--port brain-sim``: the real brain image in the ``m68hc11`` emulator, the simulator closing the loop.

The rig is three parts, wired as on the robot:

* the brain: ``BrainBoard``, the E9 model of ``dogbot.hardware.hc11board``
  running the image; its PORTB writes (each pulsing STRB in simple strobed
  mode) go to the legs, PA0 reads the legs' BUSY, PA1 is the start button,
  PC5..PC0 the sensors (touched = low);
* the legs: the virtual robot's ``VirtualBoard`` (four leg boards timed by the
  protocol), which moves the simulated robot by one ``MazeSim.step`` when a gait
  cycle it recognises completes, exactly as for ``--port sim``;
* the simulator, whose contacts are put back on PC5..PC0 after every cycle.

The episode runs through the same ``run_episode`` as evaluation and replay:
``BrainSimBody`` is the body and ``BrainChooser`` the controller. The chooser
does not evaluate the program: it presents the runner's reading on PC5..PC0
and lets the emulated brain run until it strobes the first word of its next
step (the resync all-STOP before a change of behaviour, else the cycle's first
phase), checks that word, and reports the behaviour the brain chose. The body then lets the brain play the
cycle to its end. The brain also applies the dead rule and the step limit
itself; at the end the body checks that it ended for the runner's reason
(there is no goal sensor: a goal ends the brain's episode by its button).

Time is emulated E cycles (the virtual legs' clock follows them); idle waits
are skipped, so an episode takes seconds, not the robot's minutes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from dogbot.brain import BRAIN_SIM_PORT
from dogbot.brain.image import BrainImage
from dogbot.errors import ConfigError, HardwareError
from dogbot.hardware import protocol as p
from dogbot.hardware.gaits import CYCLES, RESYNC, cycle_seconds, needs_resync

try:
    from dogbot.hardware.hc11board import PIOC, PORTA, PORTB, REGS, Board, boot
except ModuleNotFoundError as missing:  # the m68hc11 package is the "emulator" extra
    raise ConfigError(
        f"--port {BRAIN_SIM_PORT} needs the emulator ({missing.name} is not installed): pip install 'dogbot[emulator]'"
    ) from None
from dogbot.hardware.virtual_board import SimClock, VirtualBoard
from dogbot.robot import Observation
from dogbot.sim.simulator import MazeSim
from dogbot.vocabulary import SENSORS, SensorTuple

if TYPE_CHECKING:
    from deap import gp

    from dogbot.experiment import Experiment

HNDS, INVB = 0x10, 0x01
BOOT_S = 0.5
"""Power-up: the brain strobes all-STOP, the legs run it (200 ms); then the button."""
PRESS_S = 0.05
EPSILON_S = 1e-9
"""Clock slack so that an edge computed in seconds is reached at its cycle."""


def cycles_at(seconds: float) -> int:
    return math.ceil(seconds * p.E_CLOCK_HZ - 1e-6)


class BrainBoard(Board):
    """The brain's E9: port hooks into the rig, and fast-forward of its BUSY and button waits."""

    def __init__(self, rig: BrainRig) -> None:
        super().__init__(driven_portc=p.BRAIN_SENSOR_MASK)
        self.rig = rig

    def _timer_read(self, addr: int) -> int:
        if addr == REGS + PORTA:
            self.porta_inputs = self.rig.porta_inputs(self.cycles)
        return super()._timer_read(addr)

    def _timer_write(self, addr: int, val: int) -> None:
        old_pioc = self.pioc
        super()._timer_write(addr, val)
        if addr == REGS + PORTB and not self.pioc & HNDS:
            self.rig.strobe(self.cycles, val)  # STRB pulses on every write in simple strobed mode
        elif addr == REGS + PIOC and self.pioc & INVB and not old_pioc & INVB:
            self.rig.strobe(self.cycles, self.portb_writes[-1][1] if self.portb_writes else 0)  # STRB falls

    def on_spin(self, step, deadline: int) -> bool:  # type: ignore[no-untyped-def]
        if step.ea != REGS + PORTA:
            return super().on_spin(step, deadline)
        until = min(self._next_compare(), self.rig.next_input_change(self.cycles) - self.cycles,
                    max(deadline - self.cycles, 1))
        self._skip(max(1, -(-until // step.cycles)) * step.cycles)
        return True


@dataclass
class BrainRig:
    """The emulated brain wired to the virtual legs and the simulator."""

    image: BrainImage
    sim: MazeSim
    clock: SimClock = field(default_factory=SimClock)
    button_down: tuple[int, int] | None = None  # pressed from, until (cycles)
    strobes: list[tuple[int, int]] = field(default_factory=list)
    stop_on_strobe: bool = False
    stop_on_cycle: bool = False

    def __post_init__(self) -> None:
        self.legs = VirtualBoard(self.sim, self.clock)
        self.board = boot(BrainBoard(self), self.image.s19.encode("ascii"))
        self.symbols = self.image.symbols

    def _now(self, cycle: int) -> None:
        self.clock.t = cycle / p.E_CLOCK_HZ + EPSILON_S

    def strobe(self, cycle: int, word: int) -> None:
        self._now(cycle)
        self.legs.write_data(word)
        self.legs.write_control(p.control_byte(bank=0, strobe=True))
        self.legs.write_control(p.control_byte(bank=0, strobe=False))
        self.strobes.append((cycle, word))
        if self.stop_on_strobe:
            self.board.stop_requested = True

    def porta_inputs(self, cycle: int) -> int:
        self._now(cycle)
        cycles_done = len(self.legs.cycles)
        self.legs.advance()
        if len(self.legs.cycles) != cycles_done:
            self.board.stop_requested = self.stop_on_cycle
        busy = p.BRAIN_PIN_BUSY if self.legs.busy else 0
        down = self.button_down is not None and self.button_down[0] <= cycle < self.button_down[1]
        return busy | (0 if down else p.BRAIN_PIN_BUTTON)

    def next_input_change(self, cycle: int) -> int:
        times = [cycles_at(t) for t in self.legs.busy_edges()]
        if self.button_down is not None:
            times += list(self.button_down)
        return min((t for t in times if t > cycle), default=cycle + 0x10000)

    def set_sensors(self, sensors: SensorTuple) -> None:
        """The contacts on PC5..PC0: a touched sensor pulls its line low."""
        self.board.portc_pins = p.BRAIN_SENSOR_MASK & ~sum(1 << i for i, on in enumerate(sensors) if on)

    def press(self, seconds: float) -> None:
        start = self.board.cycles
        self.button_down = (start, start + cycles_at(seconds))

    def run_for(self, seconds: float) -> str:
        return self.board.run_until(self.board.cycles + cycles_at(seconds))

    def ram(self, name: str) -> int:
        return self.board.read(self.symbols[name])[0]

    @property
    def running(self) -> bool:
        return bool(self.ram("mode"))

    @property
    def reason(self) -> str | None:
        return p.BRAIN_REASONS.get(self.ram("reason"))


class BrainSimBody:
    """The runner's body: a fresh brain board per episode, driven through its pins."""

    def __init__(self, image: BrainImage, sim: MazeSim) -> None:
        self.image = image
        self.sim = sim
        self.rig: BrainRig | None = None
        self.halt_error: Exception | None = None
        self.end_reason: str | None = None
        self.latencies: list[int] = []
        self._cycle_end: int | None = None
        """E cycles from the end of a cycle (new contacts on PC5..PC0) to the next behaviour's first strobe."""
        self._previous: str | None = None
        """The behaviour of the last cycle (None: none since the reset)."""

    @property
    def simulator(self) -> MazeSim:
        """The simulated robot the emulated boards drive."""
        return self.sim

    def _rig(self) -> BrainRig:
        if self.rig is None:
            raise HardwareError("the brain has not been reset", source=BRAIN_SIM_PORT)
        return self.rig

    def _observe(self) -> Observation:
        observation = self.sim.observe()
        self._rig().set_sensors(observation.sensors)
        return observation

    def reset(self, seed: int | None = None) -> Observation:
        """Power up the brain, let its all-STOP run out, start the maze, press the button."""
        self.rig = rig = BrainRig(self.image, self.sim)
        self.end_reason = self._cycle_end = self._previous = None
        rig.run_for(BOOT_S)
        rig.legs.reset(seed)
        observation = self._observe()
        rig.press(PRESS_S)
        return observation

    def choose(self, sensors: SensorTuple) -> str:
        """Let the brain read ``sensors`` and run until it strobes its next step's first word."""
        rig = self._rig()
        rig.set_sensors(sensors)
        before = len(rig.strobes)
        fell, self._cycle_end = self._cycle_end, None
        rig.stop_on_strobe = True
        try:
            rig.run_for(1.0)
        finally:
            rig.stop_on_strobe = False
        if len(rig.strobes) == before or not rig.running:
            raise HardwareError(f"the brain chose no behaviour (it ended: {rig.reason or 'no reason'})",
                                source=BRAIN_SIM_PORT)
        cycle, word = rig.strobes[before]
        if fell is not None and fell <= cycle:
            self.latencies.append(cycle - fell)
        behaviour = p.BRAIN_ACTIONS[rig.ram("prev")]  # the brain keeps its choice there while it plays it
        first = RESYNC if needs_resync(self._previous, behaviour) else CYCLES[behaviour][0]
        if word != first.word:
            raise HardwareError(f"the brain chose {behaviour} after {self._previous or 'the reset'} but strobed "
                                f"0x{word:02X} first, not 0x{first.word:02X}", source=BRAIN_SIM_PORT)
        return behaviour

    def step(self, action: str) -> Observation:
        """Let the brain play its cycle to the end; the legs move the simulated robot."""
        rig = self._rig()
        done = len(rig.legs.cycles)
        rig.stop_on_cycle = True
        try:
            rig.run_for(RESYNC.seconds + cycle_seconds(action) + 2.0)
        finally:
            rig.stop_on_cycle = False
        if len(rig.legs.cycles) == done or rig.legs.cycles[-1] != action:
            played = rig.legs.cycles[done:] or ["nothing"]
            raise HardwareError(f"the brain chose {action} but the legs ran {played[0]} "
                                f"(it ended: {rig.reason or 'no'})", source=BRAIN_SIM_PORT)
        self._cycle_end = cycles_at(rig.legs.busy_edges()[1])
        self._previous = action
        return self._observe()

    def halt(self) -> None:
        """Let the brain end its episode (it ends a dead or timed-out one itself; else the button)."""
        self.halt_error = None
        rig = self.rig
        if rig is None:
            return
        try:
            # The brain ends a dead or timed-out run itself at its next step; anything else
            # (a goal, an error) by the button, which it reads only after those checks.
            rig.press(4.0)
            for _ in range(8):
                rig.stop_on_strobe = True
                rig.run_for(1.0)
                rig.stop_on_strobe = False
                rig.run_for(0.0005)  # the rest of `restart`, if that was its all-STOP
                if not rig.running:
                    break
            self.end_reason = rig.reason
            if rig.running or not rig.strobes or rig.strobes[-1][1] != p.ALL_STOP:
                raise HardwareError("the brain did not end with all-STOP", source=BRAIN_SIM_PORT)
        except (HardwareError, AssertionError) as error:
            self.halt_error = error

    def check_end(self, stop_reason: str) -> None:
        """The brain must have ended for the host's reason (a goal: by the button)."""
        expected = "button" if stop_reason == "goal" else stop_reason
        if self.halt_error is not None:
            raise HardwareError(str(self.halt_error), source=BRAIN_SIM_PORT)
        if self.end_reason != expected:
            raise HardwareError(f"the brain ended by {self.end_reason or 'nothing'}, the host by {stop_reason}",
                                source=BRAIN_SIM_PORT)


class BrainChooser:
    """The runner's controller: the choice the emulated brain makes (see the module text)."""

    def __init__(self, body: BrainSimBody) -> None:
        self.body = body

    def reset(self) -> None:
        """The brain forgets its deviate turns itself at every episode start."""

    def __call__(self, sensors: SensorTuple) -> str:
        return self.body.choose(tuple(bool(s) for s in sensors[: len(SENSORS)]))  # type: ignore[arg-type]


def open_brain_sim(
    tree: gp.PrimitiveTree, typing: str, experiment: Experiment, source: str
) -> tuple[BrainChooser, BrainSimBody, BrainImage]:
    """The chooser and body of a brain-sim episode for a loaded program, and its image.

    An image too large for the EEPROM still runs here (the emulator has memory
    past it), so a user can see what it would do; ``flash-brain`` refuses it.
    """
    from dogbot.brain.image import image_for_tree

    # The maze's own step limit (episode.steps_per_metre), the one the host's runner applies.
    image = image_for_tree(tree, typing, experiment.limits(0), source=source, check_size=False)
    body = BrainSimBody(image, experiment.make_body())
    return BrainChooser(body), body, image
