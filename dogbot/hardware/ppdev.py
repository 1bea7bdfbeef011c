"""A thin wrapper over Linux ppdev (``/dev/parportN``): the three registers by ioctl.

The request numbers are computed with the kernel's ``_IO``/``_IOR``/``_IOW``
macros (``asm-generic/ioctl.h``: nr bits 0-7, type 8-15, size 16-29, direction
30-31, WRITE = 1, READ = 2), as ``linux/ppdev.h`` defines them with type
``'p'``. That layout holds on x86, ARM and RISC-V, the machines with a PC
parallel port; MIPS, PowerPC and SPARC use another one and are not supported.

pyparallel does the same but has not been maintained since 2016; one small
module of ``fcntl.ioctl`` calls is easier to check than a dependency.

Only a real parallel port (on the mainboard or a PCI/PCIe card) appears as
``/dev/parportN``; USB-to-parallel adapters are printer-class devices
(``/dev/usb/lpN``) without register access, so they cannot drive the robot.
"""

from __future__ import annotations

import errno
import fcntl
import os
import struct
from collections.abc import Callable
from typing import Any

from dogbot.errors import HardwareError

_IOC_NONE, _IOC_WRITE, _IOC_READ = 0, 1, 2
_NRSHIFT, _TYPESHIFT, _SIZESHIFT, _DIRSHIFT = 0, 8, 16, 30


def _ioc(direction: int, kind: str, nr: int, size: int) -> int:
    return direction << _DIRSHIFT | ord(kind) << _TYPESHIFT | nr << _NRSHIFT | size << _SIZESHIFT


def _io(kind: str, nr: int) -> int:
    return _ioc(_IOC_NONE, kind, nr, 0)


def _ior(kind: str, nr: int, size: int) -> int:
    return _ioc(_IOC_READ, kind, nr, size)


def _iow(kind: str, nr: int, size: int) -> int:
    return _ioc(_IOC_WRITE, kind, nr, size)


PP_IOCTL = "p"
UCHAR = 1  # sizeof(unsigned char): every register ioctl passes one byte
PPRSTATUS = _ior(PP_IOCTL, 0x81, UCHAR)
PPRCONTROL = _ior(PP_IOCTL, 0x83, UCHAR)
PPWCONTROL = _iow(PP_IOCTL, 0x84, UCHAR)
PPWDATA = _iow(PP_IOCTL, 0x86, UCHAR)
PPCLAIM = _io(PP_IOCTL, 0x8B)
PPRELEASE = _io(PP_IOCTL, 0x8C)
PPEXCL = _io(PP_IOCTL, 0x8F)

Ioctl = Callable[..., Any]


PARPORT = "/dev/parport"  # ppdev's devices: /dev/parport0, /dev/parport1, ...


def is_parport(path: str) -> bool:
    return path.startswith(PARPORT)


class NoSuchPort(HardwareError):
    """The device named is not there."""


class PpdevPort:
    """One claimed parallel port. ``open`` turns every way it can fail into one HardwareError line."""

    def __init__(self, fd: int, path: str, *, ioctl: Ioctl = fcntl.ioctl, close: Callable[[int], None] = os.close) -> None:
        self.fd = fd
        self.path = path
        self._ioctl = ioctl
        self._close = close
        self._claimed = False

    @classmethod
    def open(
        cls,
        path: str,
        *,
        opener: Callable[[str, int], int] = os.open,
        ioctl: Ioctl = fcntl.ioctl,
        close: Callable[[int], None] = os.close,
    ) -> "PpdevPort":
        try:
            fd = opener(path, os.O_RDWR)
        except FileNotFoundError:
            # The module hint only where ppdev would make the device: another name is a typo, not a driver.
            hint = " (is the ppdev module loaded? try: sudo modprobe ppdev)" if is_parport(path) else ""
            raise NoSuchPort(f"no such port{hint}", source=path) from None
        except PermissionError:
            raise HardwareError("permission denied (add yourself to the lp group, then log in again)", source=path) from None
        except OSError as error:
            raise HardwareError(f"cannot open: {error.strerror or error}", source=path) from None
        port = cls(fd, path, ioctl=ioctl, close=close)
        try:
            # Exclusive first: the lp printer driver must not share our lines.
            port._call(PPEXCL)
            port._call(PPCLAIM)
        except OSError as error:
            close(fd)
            # An exclusive claim fails with ENXIO while any other driver has the port registered,
            # most often the lp printer driver (PPEXCL itself only records the wish; a busy port
            # never gives EBUSY here: a plain claim would block instead).
            if error.errno == errno.ENXIO:
                raise HardwareError("port held by another driver, usually the lp printer driver (sudo modprobe -r lp; "
                                    "blacklist lp to keep it out) or another program", source=path) from None
            if error.errno in (errno.ENOTTY, errno.EINVAL):
                raise HardwareError("not a ppdev parallel port", source=path) from None
            raise HardwareError(f"cannot claim the port: {error.strerror or error}", source=path) from None
        port._claimed = True
        return port

    def _call(self, request: int, arg: Any = 0, mutate: bool = False) -> Any:
        if mutate:
            return self._ioctl(self.fd, request, arg, True)
        return self._ioctl(self.fd, request, arg)

    def _register(self, request: int, arg: Any, mutate: bool = False) -> None:
        """A register access once the port is ours: a failure means the link is gone."""
        try:
            self._call(request, arg, mutate)
        except OSError as error:
            raise HardwareError(f"link lost: {error.strerror or error}", source=self.path) from None

    def write_data(self, value: int) -> None:
        self._register(PPWDATA, struct.pack("B", value & 0xFF))

    def write_control(self, value: int) -> None:
        self._register(PPWCONTROL, struct.pack("B", value & 0xFF))

    def _read(self, request: int) -> int:
        buffer = bytearray(UCHAR)
        self._register(request, buffer, mutate=True)
        return buffer[0]

    def read_status(self) -> int:
        return self._read(PPRSTATUS)

    def read_control(self) -> int:
        return self._read(PPRCONTROL)

    def close(self) -> None:
        """Release and close; idempotent, and never raises (it runs on exit paths)."""
        if self.fd < 0:
            return
        try:
            if self._claimed:
                self._call(PPRELEASE)
        except OSError:
            pass  # closing the descriptor releases the port in the kernel anyway
        finally:
            self._claimed = False
            try:
                self._close(self.fd)
            except OSError:
                pass
            self.fd = -1

    def __enter__(self) -> "PpdevPort":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
