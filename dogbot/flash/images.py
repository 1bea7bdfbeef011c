"""S-record images with bincopy: load, patch the leg id, split into talker blocks, write per-leg files."""

from __future__ import annotations

from pathlib import Path

import bincopy

from dogbot.atomic import write_text
from dogbot.errors import ConfigError
from dogbot.hardware import protocol as p
from dogbot.validation import read_text


def load(path: Path) -> bincopy.BinFile:
    """Read an S19 file; a missing or malformed file is a one-line ConfigError."""
    text = read_text(path, encoding="ascii")
    image = bincopy.BinFile()
    try:
        image.add_srec(text)
    except (bincopy.Error, ValueError) as error:  # bincopy lets a non-hex digit through as ValueError
        raise ConfigError(f"not a valid S19 image: {error}", source=path) from None
    return image


def check_legs_image(image: bincopy.BinFile, source: Path | str) -> None:
    """The leg image must lie inside the EEPROM and hold the leg-id byte."""
    end = p.EEPROM_BASE + p.EEPROM_SIZE
    if image.minimum_address is None or image.minimum_address < p.EEPROM_BASE or image.maximum_address > end:
        low, high = image.minimum_address or 0, (image.maximum_address or 1) - 1
        raise ConfigError(
            f"image spans ${low:04X}-${high:04X}, outside the {p.EEPROM_SIZE}-byte EEPROM at ${p.EEPROM_BASE:04X}",
            source=source,
        )
    if image[p.LEG_ID_ADDRESS : p.LEG_ID_ADDRESS + 1] == b"":
        raise ConfigError(f"image has no leg-id byte at ${p.LEG_ID_ADDRESS:04X}", source=source)


def with_leg_id(image: bincopy.BinFile, leg: str) -> bincopy.BinFile:
    """A copy of ``image`` with the leg-id byte set for ``leg``."""
    patched = bincopy.BinFile()
    patched.add_srec(image.as_srec())
    patched.add_binary(bytes([p.LEGS.index(leg)]), address=p.LEG_ID_ADDRESS, overwrite=True)
    return patched


def s19_text(image: bincopy.BinFile) -> str:
    """The image as an .s19 file: S1 records (16-bit addresses, which is all a 68HC11 has and all
    BUFFALO's LOAD T reads) of 16 data bytes, and an S9 end record; bincopy defaults to S3 and
    adds an S5 record count, which BUFFALO skips and some loaders refuse, so it is left out."""
    text = image.as_srec(number_of_data_bytes=16, address_length_bits=16)
    return "".join(line for line in text.splitlines(keepends=True) if not line.startswith("S5"))


def blocks(image: bincopy.BinFile, size: int = p.MAX_BLOCK) -> list[tuple[int, bytes]]:
    """(address, data) runs of at most ``size`` bytes covering every byte of the image."""
    result = []
    for segment in image.segments:
        data = bytes(segment.data)
        for offset in range(0, len(data), size):
            result.append((segment.minimum_address + offset, data[offset : offset + size]))
    return result


def raw(image: bincopy.BinFile) -> bytes:
    """The image as one contiguous byte string from its lowest address (for the talker)."""
    return bytes(image.as_binary())


def write_leg_images(image: bincopy.BinFile, out_dir: Path) -> list[Path]:
    """``legs-<LEG>.s19`` for every leg, for users with another loader."""
    written = []
    for leg in p.LEGS:
        path = out_dir / f"legs-{leg}.s19"
        write_text(path, s19_text(with_leg_id(image, leg)))
        written.append(path)
    return written
