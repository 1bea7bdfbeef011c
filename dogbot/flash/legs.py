"""``dogbot flash-legs``: build the images, or program one or all four leg boards.

Per board: download the talker through the bootstrap ROM, program the leg
image (with the board's leg-id byte patched in) block by block, each block read
back by the talker and compared here, then read the whole image back once more.
Every failure, a serial adapter unplugged mid-flash included, is one
HardwareError line that says whether the EEPROM was left untouched or
incomplete; the serial port is closed on every path. The entry's first bytes
are a ``bra *`` trap until everything else is written and read back.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import bincopy

from dogbot.errors import ConfigError, HardwareError, UsageError
from dogbot.flash import build, images
from dogbot.flash.bootstrap import LinkError, Talker, open_link
from dogbot.hardware import protocol as p

DEFAULT_RETRIES = 3


def build_only(out_dir: Path) -> list[Path]:
    """Assemble both programs into ``out_dir`` plus one patched leg image per leg."""
    written = build.build_all(out_dir)
    legs = images.load(out_dir / "legs.s19")
    images.check_legs_image(legs, out_dir / "legs.s19")
    return written + images.write_leg_images(legs, out_dir)


def load_images(images_dir: Path) -> tuple[bincopy.BinFile, bytes]:
    """The leg image and the talker's bytes (which must start at $0000)."""
    legs = images.load(images_dir / "legs.s19")
    images.check_legs_image(legs, images_dir / "legs.s19")
    return legs, load_talker(images_dir)


def load_talker(images_dir: Path) -> bytes:
    """The talker's bytes (it must start at $0000)."""
    talker = images.load(images_dir / "talker.s19")
    if talker.minimum_address != 0:
        raise ConfigError("the talker must be linked at $0000", source=images_dir / "talker.s19")
    return bytes(talker.as_binary())


TRAP = bytes([0x20, 0xFE])
"""``bra *`` at the entry while the rest is written: a board whose flash was cut
short sits still at reset (no servo pulses) instead of running half an image.
With the COP enabled (``--enable-cop``, for good) it does not: the COP resets the
spinning trap after 16 ms into a RAM vector the firmware never got to fill
(firmware/README.md says so)."""

TTY_ERRORS: tuple[type[BaseException], ...] = (OSError,)  # pyserial's SerialException is one
try:
    import termios

    TTY_ERRORS += (termios.error,)  # a hung-up tty's flush (not an OSError)
except ImportError:  # not on Windows
    pass


def _incomplete(done: int, total: int) -> str:
    return (
        f"EEPROM left incomplete ({done} of {total} bytes verified; its entry is a 'bra *' trap, "
        "so the board sits still at reset): flash this board again"
    )


def _write_block(talker: Talker, address: int, data: bytes, retries: int, done: int, total: int) -> None:
    """Write one block, rewriting it while the read-back differs (``retries`` times)."""
    for attempt in range(retries + 1):
        got = talker.with_retries(retries, p.CMD_WRITE, address, data)
        if got == data:
            return
        if attempt == retries:
            bad = next(i for i, (want, have) in enumerate(zip(data, got)) if want != have)
            raise HardwareError(
                f"read-back mismatch at ${address + bad:04X}: wrote ${data[bad]:02X}, reads ${got[bad]:02X} "
                f"after {retries + 1} attempts (EEPROM protected or worn?); {_incomplete(done, total)}"
            )


def program(talker: Talker, image: bincopy.BinFile, retries: int) -> int:
    """Program and verify every block of ``image``, entry last; return the byte count."""
    todo = images.blocks(image)
    total = sum(len(data) for _, data in todo)
    entry_at, first = todo[0]
    if entry_at != p.EEPROM_BASE or len(first) < len(TRAP):
        raise ConfigError(f"the leg image must start at ${p.EEPROM_BASE:04X}")
    trapped = [(address, TRAP + data[len(TRAP):] if index == 0 else data) for index, (address, data) in enumerate(todo)]
    done = 0
    try:
        _write_block(talker, entry_at, TRAP, retries, done, total)
        for address, data in trapped:
            _write_block(talker, address, data, retries, done, total)
            done += len(data)
        # A last pass while the entry is still the trap: later writes must not have disturbed
        # earlier ones, and a board that fails it must not run what it holds.
        for address, data in trapped:
            if talker.with_retries(retries, p.CMD_READ, address, len(data)) != data:
                raise HardwareError(f"final read-back of ${address:04X} differs from the image; {_incomplete(0, total)}")
        _write_block(talker, entry_at, first[: len(TRAP)], retries, done - len(TRAP), total)  # the entry last
    except LinkError as error:
        raise HardwareError(f"{error}, {retries} retries failed; {_incomplete(done, total)}") from None
    except TTY_ERRORS as error:  # the adapter unplugged, say
        raise HardwareError(f"the serial link failed ({error}); {_incomplete(done, total)}") from None
    except KeyboardInterrupt:
        raise HardwareError(f"interrupted; {_incomplete(done, total)}") from None
    return total


def enable_cop(talker: Talker, retries: int) -> str:
    """Clear NOCOP in CONFIG, touching no other bit; say what was done.

    The E9 copies CONFIG into its working register at reset, so the read-back
    may still show the old value: either value is accepted, and the change
    counts from the next reset.
    """
    try:
        old = talker.with_retries(retries, p.CMD_READ, p.CONFIG_ADDRESS, 1)[0]
        if not old & p.CONFIG_NOCOP:
            return f"CONFIG ${old:02X}: COP already enabled"
        new = old & ~p.CONFIG_NOCOP & 0xFF
        got = talker.with_retries(retries, p.CMD_WRITE, p.CONFIG_ADDRESS, bytes([new]))[0]
    except (LinkError, *TTY_ERRORS) as error:
        raise HardwareError(f"{error} while programming CONFIG; the leg image is complete, CONFIG may not be") from None
    if got not in (old, new):
        raise HardwareError(f"CONFIG reads ${got:02X} after programming ${new:02X} (was ${old:02X}): check it before reset")
    return f"CONFIG ${old:02X} -> ${new:02X}: COP enabled from the next reset"


def download(talker: Talker, code: bytes, retries: int, ask: Callable[[str], None]) -> None:
    """Download the talker. The ROM has run whatever arrived, so a retry needs a reset: ask for one."""
    for attempt in range(retries + 1):
        try:
            talker.download(code)
            return
        except KeyboardInterrupt:
            raise HardwareError("interrupted during the talker download; EEPROM untouched") from None
        except TTY_ERRORS as error:
            raise HardwareError(f"the serial link failed ({error}) during the talker download; EEPROM untouched") from None
        except HardwareError as error:
            if attempt == retries:
                raise HardwareError(f"{error.message} ({retries + 1} attempts); EEPROM untouched") from None
            ask(f"{error.message}. Press the board's reset (still in bootstrap mode), then Enter "
                f"(attempt {attempt + 2} of {retries + 1})")


def flash_board(port: str, leg: str, baud: int, image: bincopy.BinFile, talker_code: bytes, *,
                retries: int = DEFAULT_RETRIES, sleep: Callable[[float], None] = time.sleep,
                cop: bool = False, ask: Callable[[str], None] = input, say: Callable[[str], None] = print) -> int:
    """Flash one board on ``port`` as ``leg`` (and enable its COP); return the bytes programmed."""
    return flash_image(port, leg, baud, images.with_leg_id(image, leg), talker_code,
                       retries=retries, sleep=sleep, cop=cop, ask=ask, say=say)


def flash_image(port: str, label: str, baud: int, image: bincopy.BinFile, talker_code: bytes, *,
                retries: int = DEFAULT_RETRIES, sleep: Callable[[float], None] = time.sleep,
                cop: bool = False, ask: Callable[[str], None] = input, say: Callable[[str], None] = print) -> int:
    """Flash ``image`` into the board on ``port`` (errors name ``label``); return the bytes programmed."""
    link = open_link(port, baud)
    try:
        talker = Talker(link, baud, sleep)
        try:
            download(talker, talker_code, retries, ask)
        except HardwareError as error:
            raise HardwareError(error.message, source=port) from None
        try:
            count = program(talker, image, retries)
            if cop:
                say(f"{label}: {enable_cop(talker, retries)}")
            return count
        except HardwareError as error:
            raise HardwareError(error.message, source=f"{port}: {label}") from None
    finally:
        try:
            link.reset_output_buffer()
            link.close()
        except TTY_ERRORS:  # a port that is gone: the error already on its way out says so
            pass


def check_bootstrap(port: str | None, baud: int) -> str:
    """The port to flash through, at a speed the bootstrap ROM talks."""
    if port is None:
        raise UsageError("--port is required to flash (or use --build-only --out DIR)")
    if baud not in p.BOOT_BAUDS:
        raise ConfigError(f"baud {baud}: the bootstrap ROM talks at {' or '.join(map(str, p.BOOT_BAUDS))}")
    return port


def flash_legs(port: str | None, leg: str, baud: int, *, retries: int = DEFAULT_RETRIES, cop: bool = False,
               images_dir: Path = build.SHIPPED_DIR, ask: Callable[[str], None] = input,
               say: Callable[[str], None] = print, sleep: Callable[[float], None] = time.sleep) -> None:
    """Flash ``leg`` (or ``"all"``, one board at a time, asking the user in between)."""
    port = check_bootstrap(port, baud)
    if leg != "all" and leg not in p.LEGS:
        raise ConfigError(f"unknown leg {leg!r}; expected one of {', '.join(p.LEGS)} or all")
    image, talker_code = load_images(images_dir)
    for name in p.LEGS if leg == "all" else (leg,):
        if leg == "all":
            ask(
                f"Connect the {name} board to {port}, set MODA=MODB=0 (bootstrap), press its reset, "
                "then press Enter"
            )
        count = flash_board(port, name, baud, image, talker_code, retries=retries, sleep=sleep, cop=cop, ask=ask, say=say)
        say(f"{name}: {count} bytes programmed and verified; set the board back to normal mode (PE0 high) and reset")
