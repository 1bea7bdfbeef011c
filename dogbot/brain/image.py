"""The brain's EEPROM image: the shipped firmware plus the data dogbot generates for a program.

The firmware (``firmware/build/brain.s19``) ends at its ``data`` label; the
data placed there is, at the offsets ``protocol.D_*``: the episode limits, the
gait records generated from ``dogbot.hardware.gaits.CYCLES`` (every phase's
word and its BUSY-fall timeout, the host's timeout in ticks), and the program:
a strict program's 64-entry table (2 bits an entry, 16 bytes) or a loose
program compiled to HC11 code (``dogbot.brain.compile``). Nothing is copied by
hand, and no toolchain is needed to build an image.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import bincopy
from deap import gp

from dogbot.brain import BRAIN_MAX_COUNT
from dogbot.brain.compile import TooLarge, code_size, compile_loose
from dogbot.episode.runner import EpisodeLimits
from dogbot.errors import ConfigError
from dogbot.flash import build, images
from dogbot.gp.loose import LooseController
from dogbot.gp.table import READINGS, Table, truth_table
from dogbot.gp.tokens import to_tokens
from dogbot.hardware import protocol as p
from dogbot.hardware.gaits import CYCLES, Phase
from dogbot.hardware.robot_body import BUSY_MARGIN_S
from dogbot.vocabulary import ACTIONS



def firmware_paths(images_dir: Path | None = None) -> tuple[Path, Path]:
    """The shipped brain firmware and its symbols, found where the leg firmware is."""
    folder = images_dir if images_dir is not None else build.SHIPPED_DIR
    return folder / "brain.s19", folder / "brain.sym"


FIRMWARE_SYMBOLS = ("data", "reading", "TURNS")
"""What the image builder reads from brain.sym."""


@dataclass(frozen=True)
class Firmware:
    image: bincopy.BinFile
    symbols: dict[str, int]

    @classmethod
    def load(cls, images_dir: Path | None = None) -> Firmware:
        s19, sym = firmware_paths(images_dir)
        try:
            symbols = build.read_symbols(sym.read_text())
        except OSError as error:
            raise ConfigError(f"cannot read the symbols: {error.strerror}", source=sym) from None
        image = images.load(s19)
        missing = [name for name in FIRMWARE_SYMBOLS if name not in symbols]
        if missing:
            raise ConfigError(f"no symbol {', '.join(missing)}: not brain.s19's symbols", source=sym)
        # The program is placed at ``data``, right after the firmware: a stale .sym would leave a gap
        # or write over the firmware's end, with no error.
        if image.maximum_address != symbols["data"]:
            raise ConfigError(f"data is ${symbols['data']:04X} but {s19.name} ends at ${image.maximum_address or 0:04X}: "
                              "the symbols are not this image's (python -m dogbot.flash.build rebuilds both)", source=sym)
        return cls(image, symbols)

    @property
    def data(self) -> int:
        return self.symbols["data"]

    @property
    def size(self) -> int:
        return self.data - p.EEPROM_BASE


def fall_ticks(phase: Phase) -> int:
    """The BUSY-fall timeout of a phase in ticks: the host's (phase time + margin), +1 for the first tick."""
    return math.ceil((phase.seconds + BUSY_MARGIN_S) / p.BRAIN_TICK_S - 1e-9) + 1


def gait_records() -> bytes:
    """One record per ``protocol.BRAIN_ACTIONS`` entry, generated from ``gaits.CYCLES``.

    The brain strobes the resync before a change of behaviour from the STOP
    record's first phase (all-STOP and its timeout): ``gaits.RESYNC``."""
    out = bytearray()
    for name in p.BRAIN_ACTIONS:
        phases = CYCLES[name]
        if len(phases) != p.GAIT_PHASES:
            raise ValueError(f"{name} has {len(phases)} phases; the brain plays {p.GAIT_PHASES}")
        record = bytearray()
        for phase in phases:
            ticks = fall_ticks(phase)
            assert ticks <= 0xFF, "a phase timeout must fit one byte"
            record += bytes([phase.word, ticks])
        out += record
    return bytes(out)


def strict_table(table: Table) -> bytes:
    """64 entries of 2 bits (the action's index in ACTIONS), 4 readings a byte, lowest reading in bits 1:0."""
    if len(table) != READINGS:
        raise ValueError(f"a table has {READINGS} entries")
    out = bytearray(READINGS // 4)
    for reading, action in enumerate(table):
        out[reading // 4] |= ACTIONS.index(action) << 2 * (reading % 4)
    return bytes(out)


@dataclass(frozen=True)
class BrainImage:
    """A complete brain image and its sizes."""

    image: bincopy.BinFile
    firmware_bytes: int
    data_bytes: int
    program_bytes: int
    kind: str
    symbols: dict[str, int]

    @property
    def used(self) -> int:
        return self.firmware_bytes + self.data_bytes + self.program_bytes

    @property
    def s19(self) -> str:
        return images.s19_text(self.image)


def program_code(kind: str, program: Table | list[str], firmware: Firmware) -> bytes:
    """The program's bytes: a strict table, or a loose token list compiled."""
    if kind == "strict":
        return strict_table(program)  # type: ignore[arg-type]
    LooseController(program)  # one well-formed program, or ValueError
    return compile_loose(program, reading=firmware.symbols["reading"], turns=firmware.symbols["TURNS"])  # type: ignore[arg-type]


def build_image(kind: str, program: Table | list[str], limits: EpisodeLimits, *,
                firmware: Firmware | None = None, source: str | Path | None = None,
                check_size: bool = True) -> BrainImage:
    """The image for ``program`` (``kind`` "strict": a truth table; "loose": tokens).

    A program that does not fit the EEPROM next to the firmware is a one-line
    ConfigError giving the sizes (``check_size=False`` builds it anyway, for the
    emulator, which has memory past the EEPROM).
    """
    firmware = firmware or Firmware.load()
    for key, value in (("max_steps", limits.max_steps), ("dead_repeats", limits.dead_repeats)):
        if not 0 < value <= BRAIN_MAX_COUNT:
            raise ConfigError(f"{value}: the brain counts up to {BRAIN_MAX_COUNT}", source=source,
                              key=f"config.episode.{key}")
    header = limits.max_steps.to_bytes(2, "big") + limits.dead_repeats.to_bytes(2, "big")
    header += bytes([0 if kind == "strict" else 1]) + gait_records()
    assert len(header) == p.D_PROGRAM
    try:
        code = program_code(kind, program, firmware)
    except TooLarge:
        size, code = code_size(program, reading=firmware.symbols["reading"], turns=firmware.symbols["TURNS"]), None  # type: ignore[arg-type]
    else:
        size = len(code)
    room = p.EEPROM_SIZE - firmware.size - len(header)
    if code is None or (check_size and size > room):
        at_least = "at least " if code is None else ""
        raise ConfigError(
            f"the {kind} program needs {at_least}{size} bytes, {room} are free: firmware {firmware.size} + "
            f"gait tables and limits {len(header)} + program {size} > {p.EEPROM_SIZE}-byte EEPROM",
            source=source,
        )
    image = bincopy.BinFile()
    image.add_srec(firmware.image.as_srec())
    image.add_binary(header + code, address=firmware.data)
    return BrainImage(image, firmware.size, len(header), size, kind, firmware.symbols)


def image_for_tree(tree: gp.PrimitiveTree, typing: str, limits: EpisodeLimits, *,
                   source: str | Path | None = None, check_size: bool = True,
                   firmware: Firmware | None = None) -> BrainImage:
    """The image of a loaded program: a strict tree as its table, a loose one as its tokens."""
    program: Table | list[str] = truth_table(tree) if typing == "strict" else to_tokens(tree)
    return build_image(typing, program, limits, firmware=firmware, source=source, check_size=check_size)
