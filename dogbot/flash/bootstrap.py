"""Talk to an MC68HC11E9 in bootstrap mode over pyserial: download the talker, then program the EEPROM.

Bootstrap (Motorola AN1060, E9 data sheet): after reset with MODA = MODB = 0
the ROM waits for a sync byte $FF, then stores every following byte in RAM
from $0000, echoing each one, and jumps to $0000 after 512 bytes or as soon as
RxD has been idle for about four character times. So the talker goes out in a
single write (no gap inside it) and the echoes are checked afterwards. A bad
echo cannot be retried: the ROM has already run whatever arrived, and only a
reset starts it again.

The talker (``firmware/talker.s``) then answers checksummed frames; a frame
that fails is retried after a resynchronisation (zeros, which the talker skips
where it expects a command).
"""

from __future__ import annotations

import errno
import time
from collections.abc import Callable
from dataclasses import dataclass

import serial

from dogbot.errors import ConfigError, HardwareError
from dogbot.hardware import protocol as p

BITS_PER_CHAR = 10  # start, 8 data, stop


def open_link(port: str, baud: int) -> serial.SerialBase:
    """Open ``port`` (a device or any pyserial URL) exclusively; errors are one line."""
    try:
        return serial.serial_for_url(port, baudrate=baud, timeout=0.2, exclusive=True)
    except ValueError as error:
        raise ConfigError(f"not a serial port or pyserial URL: {error}", source=port) from None
    except serial.SerialException as error:
        code = getattr(error, "errno", None)
        text = str(error)
        if code == errno.ENOENT or "No such file" in text:
            why = "no such port (is the USB-serial adapter plugged in?)"
        elif code in (errno.EACCES, errno.EPERM) or "Permission denied" in text:
            why = "permission denied (add yourself to the dialout group)"
        elif code in (errno.EBUSY, errno.EAGAIN) or "lock" in text:
            why = "port is busy: another program has it open"
        else:
            why = text
        raise HardwareError(f"cannot open the serial port: {why}", source=port) from None


class LinkError(Exception):
    """A frame went wrong on the wire; the caller may resynchronise and retry."""


@dataclass
class Talker:
    """The host side of the talker's frame protocol on an open link."""

    link: serial.SerialBase
    baud: int
    sleep: Callable[[float], None] = time.sleep

    def char_time(self, count: int) -> float:
        return count * BITS_PER_CHAR / self.baud

    def _read_exact(self, count: int, timeout: float) -> bytes:
        self.link.timeout = timeout
        return bytes(self.link.read(count))

    def download(self, talker: bytes) -> None:
        """Sync, send the talker in one write, check every echo and the hello."""
        if len(talker) >= p.BOOT_RAM_SIZE:
            raise ConfigError(f"talker is {len(talker)} bytes; bootstrap RAM holds {p.BOOT_RAM_SIZE - 1} plus its stack")
        self.link.reset_input_buffer()
        self.link.write(bytes([p.BOOT_SYNC]) + talker)
        self.link.flush()
        echo = self._read_exact(len(talker), self.char_time(2 * len(talker) + 8) + 1.0)
        if not echo:
            raise HardwareError(
                "no echo from the board: is it in bootstrap mode (MODA=MODB=0), powered, reset, and at this baud rate?"
            )
        first_bad = next((i for i, (sent, got) in enumerate(zip(talker, echo)) if sent != got), None)
        # A lost byte shortens the echo, or shifts it (whatever the damaged talker then sends fills the end).
        shifted = first_bad is not None and echo[first_bad : len(talker) - 1] == talker[first_bad + 1 :]
        if len(echo) < len(talker) or shifted:
            where = f"byte {first_bad}" if first_bad is not None else f"the last {len(talker) - len(echo)} bytes"
            raise HardwareError(
                f"the board dropped bytes: the echo lost {where} of {len(talker)}"
            )
        if first_bad is not None:
            raise HardwareError(
                f"echo mismatch at talker byte {first_bad}: sent ${talker[first_bad]:02X}, got ${echo[first_bad]:02X} "
                + ("(noisy line or wrong baud rate? Many USB serial chips, CP210x among them, cannot make 7812 baud: "
                   "try --baud 1200)" if self.baud != 1200 else "(noisy line or wrong baud rate?)")
            )
        hello = self._read_exact(len(p.TALKER_HELLO), self.char_time(8 + p.BOOT_IDLE_CHARS) + 1.0)
        if hello != p.TALKER_HELLO:
            raise HardwareError(f"the talker did not start (got {hello!r} instead of {p.TALKER_HELLO!r})")

    def transact(self, cmd: int, address: int, payload: bytes | int) -> bytes:
        """One frame and its reply; returns the bytes the board read back."""
        length = payload if isinstance(payload, int) else len(payload)
        self.link.write(p.frame(cmd, address, payload))
        busy = length * 2 * p.PROGRAM_CYCLES / p.E_CLOCK_HZ if cmd == p.CMD_WRITE else 0.0
        timeout = self.char_time(2 * (length + 6)) + busy + 0.5
        head = self._read_exact(1, timeout)
        if not head:
            raise LinkError(f"no reply to the frame for ${address:04X}")
        if head[0] == p.REPLY_BAD_FRAME:
            raise LinkError(f"the talker refused the frame for ${address:04X} (a bad checksum, or an address "
                            "outside the EEPROM and CONFIG)")
        reply = head + self._read_exact(length + 4, self.char_time(length + 8) + 0.5)
        expect = bytes([cmd | 0x20, address >> 8, address & 0xFF, length])
        if len(reply) != length + 5 or reply[:4] != expect or sum(reply) & 0xFF:
            raise LinkError(f"garbled reply for ${address:04X}: {reply.hex()}")
        return reply[4:-1]

    def resync(self) -> None:
        """Complete whatever frame the talker is stuck in, then drop its answers."""
        self.link.write(bytes(p.MAX_BLOCK + 5))
        self.sleep(self.char_time(4 * (p.MAX_BLOCK + 6)) + p.MAX_BLOCK * 2 * p.PROGRAM_CYCLES / p.E_CLOCK_HZ)
        self.link.reset_input_buffer()

    def with_retries(self, retries: int, cmd: int, address: int, payload: bytes | int) -> bytes:
        """``transact`` with resynchronisation; LinkError after ``retries`` more attempts."""
        for attempt in range(retries + 1):
            try:
                return self.transact(cmd, address, payload)
            except LinkError:
                if attempt == retries:
                    raise
                self.resync()
        raise AssertionError("unreachable")
