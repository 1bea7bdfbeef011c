"""Assemble and link the leg firmware and the talker with GNU binutils for the 68HC11.

The build is this module: ``python -m dogbot.flash.build [OUT_DIR]`` or
``dogbot flash-legs --build-only``. The maintainer's command
(``python -m dogbot.flash.build``, no argument) first regenerates
``firmware/keyframes.inc`` from ``dogbot.legtables`` (``dogbot.flash.keyframes``),
so a change of keyframe numbers is that one command and a commit. It runs ``m68hc11-as``, ``m68hc11-ld`` with
the linker scripts in ``firmware/`` and ``m68hc11-objcopy`` in a scratch
directory, then writes ``<name>.s19`` and ``<name>.sym`` (``nm`` output, read by
the tests) atomically. The output is deterministic, so ``firmware/build/`` holds
the shipped images and a test rebuilds them byte for byte.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from dogbot.atomic import write_bytes
from dogbot.errors import ConfigError
from dogbot.flash.keyframes import write_include
from dogbot.resources import shipped

FIRMWARE_DIR = shipped("firmware")  # the checkout's firmware/, or the wheel's copy
SHIPPED_DIR = FIRMWARE_DIR / "build"
PROGRAMS = ("legs", "talker", "brain")
"""Each program is ``firmware/<name>.s`` linked with ``firmware/<name>.ld``."""

TOOLS = ("m68hc11-as", "m68hc11-ld", "m68hc11-objcopy", "m68hc11-nm", "m68hc11-objdump")
APT_PACKAGE = "binutils-m68hc1x"


@dataclass(frozen=True)
class Built:
    """One program's outputs."""

    name: str
    s19: bytes
    sym: bytes


def missing_tools() -> list[str]:
    """The binutils the build needs that are not on PATH."""
    return [tool for tool in TOOLS if shutil.which(tool) is None]


def _run(args: list[str], cwd: Path, what: str) -> str:
    done = subprocess.run(args, cwd=cwd, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        lines = [line for line in (done.stderr or done.stdout).splitlines() if line.strip()]
        # The tools start their own lines with "Error: "; ours adds one already.
        message = lines[-1].removeprefix("Error: ") if lines else "toolchain failed without a message"
        raise ConfigError(message, source=what)
    return done.stdout


def _section_size(obj: Path) -> int:
    """Size of the .text section of an object file, from ``objdump -h``."""
    listing = _run(["m68hc11-objdump", "-h", obj.name], obj.parent, obj.name)
    match = re.search(r"^\s*\d+\s+\.text\s+([0-9a-fA-F]+)", listing, re.MULTILINE)
    return int(match.group(1), 16) if match else -1


def _region_length(script: Path, region: str) -> int:
    """LENGTH of a MEMORY region in a linker script (decimal or 0x hex)."""
    match = re.search(rf"\b{region}\s*\([^)]*\)\s*:.*LENGTH\s*=\s*(0x[0-9a-fA-F]+|\d+)", script.read_text())
    return int(match.group(1), 0) if match else -1


def _link(name: str, script: Path, work: Path) -> None:
    """Link, turning ld's "will not fit in region" into the sizes that matter."""
    try:
        _run(["m68hc11-ld", "-T", str(script), "-o", f"{name}.elf", f"{name}.o"], work, f"{name}.s")
    except ConfigError as error:
        full = re.search(r"will not fit in region `(\w+)'", error.message)
        if not full:
            raise
        region = full.group(1)
        size, room = _section_size(work / f"{name}.o"), _region_length(script, region)
        raise ConfigError(
            f"image does not fit: {size} bytes, the {region} region holds {room} (see {script.name})",
            source=f"{name}.s",
        ) from None


def build_program(name: str, source_dir: Path = FIRMWARE_DIR) -> Built:
    """Assemble, link and convert one program; raise ConfigError on any failure."""
    missing = missing_tools()
    if missing:
        raise ConfigError(
            f"{', '.join(missing)} not found: install the {APT_PACKAGE} package "
            f"or use the shipped images in {SHIPPED_DIR}"
        )
    source, script = source_dir / f"{name}.s", source_dir / f"{name}.ld"
    with tempfile.TemporaryDirectory(prefix="dogbot-fw-") as scratch:
        work = Path(scratch)
        # Relative names keep the S0 header free of the scratch path (reproducible).
        # strict direct mode: "*var" on an instruction without direct mode is an error, not extended.
        # -I: the sources share routines through .include, found beside them.
        _run(["m68hc11-as", "--strict-direct-mode", "-I", str(source_dir), "-o", f"{name}.o", str(source)],
             work, f"{name}.s")
        _link(name, script, work)
        _run(["m68hc11-objcopy", "-O", "srec", f"{name}.elf", f"{name}.s19"], work, f"{name}.s")
        sym = _run(["m68hc11-nm", "-n", f"{name}.elf"], work, f"{name}.s")
        s19 = (work / f"{name}.s19").read_bytes()
    return Built(name, s19, sym.encode())


def build_all(out_dir: Path, source_dir: Path = FIRMWARE_DIR) -> list[Path]:
    """Build every program into ``out_dir``; return the files written."""
    written = []
    for name in PROGRAMS:
        built = build_program(name, source_dir)
        for suffix, data in ((".s19", built.s19), (".sym", built.sym)):
            path = out_dir / f"{name}{suffix}"
            write_bytes(path, data)
            written.append(path)
    return written


def read_symbols(sym_text: str) -> dict[str, int]:
    """Parse ``nm -n`` output (``addr type name`` lines) into name -> address."""
    symbols = {}
    for line in sym_text.splitlines():
        parts = line.split()
        if len(parts) == 3:
            symbols[parts[2]] = int(parts[0], 16)
    return symbols


def main(argv: list[str]) -> int:
    """Command-line entry for maintainers: regenerate the stroke tables and rebuild ``firmware/build``
    (or build into a given dir from the sources as they are)."""
    if argv:
        out = Path(argv[0])
    else:
        out = SHIPPED_DIR
        print(f"wrote {write_include(FIRMWARE_DIR)}")
    for path in build_all(out):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
