"""The build: shipped images are current, fit the EEPROM, and failures read as one clear line."""

from __future__ import annotations

import shutil
from pathlib import Path

import bincopy
import pytest

from dogbot.errors import ConfigError
from dogbot.flash import build
from dogbot.hardware import protocol as p
from tests.support.srec import assert_s1_records


@pytest.mark.usefixtures("toolchain")
def test_shipped_images_are_what_the_sources_build(tmp_path: Path) -> None:
    written = build.build_all(tmp_path)
    expected = sorted(f"{name}{suffix}" for name in build.PROGRAMS for suffix in (".s19", ".sym"))
    assert sorted(path.name for path in written) == expected
    for path in written:
        assert path.read_bytes() == (build.SHIPPED_DIR / path.name).read_bytes(), f"rebuild {path.name}: python -m dogbot.flash.build"


def test_legs_image_fits_the_eeprom() -> None:
    image = bincopy.BinFile(str(build.SHIPPED_DIR / "legs.s19"))
    assert image.minimum_address == p.EEPROM_BASE
    assert image.maximum_address <= p.EEPROM_BASE + p.EEPROM_SIZE
    talker = bincopy.BinFile(str(build.SHIPPED_DIR / "talker.s19"))
    assert talker.minimum_address == 0 and talker.maximum_address <= 0x180


@pytest.mark.usefixtures("toolchain")
def test_an_image_too_large_fails_the_build_with_a_clear_message(tmp_path: Path) -> None:
    for name in ("legs.s", "legs.ld", "cop.inc", "keyframes.inc"):
        shutil.copy(build.FIRMWARE_DIR / name, tmp_path / name)
    with open(tmp_path / "legs.s", "a") as source:
        source.write("        .space 64\n")
    with pytest.raises(ConfigError, match=r"^legs\.s: image does not fit: 5\d\d bytes, the eeprom region holds 512 \(see legs\.ld\)$"):
        build.build_program("legs", tmp_path)


def test_missing_toolchain_is_one_line_naming_the_package(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("PATH", "")
    with pytest.raises(ConfigError, match="binutils-m68hc1x") as caught:
        build.build_program("legs")
    assert "\n" not in str(caught.value)


def test_symbol_listing_parses_addresses() -> None:
    text = "0000b600 T _start\n0000b602 t leg_id\n         U undefined\n"
    assert build.read_symbols(text) == {"_start": 0xB600, "leg_id": 0xB602}


@pytest.mark.usefixtures("toolchain")
def test_a_tool_error_is_not_prefixed_twice(tmp_path: Path) -> None:
    shutil.copy(build.FIRMWARE_DIR / "legs.ld", tmp_path / "legs.ld")  # legs.s itself is missing
    with pytest.raises(ConfigError) as caught:
        build.build_program("legs", tmp_path)
    assert str(caught.value).startswith("legs.s: can't open ") and "Error" not in str(caught.value)


@pytest.mark.parametrize("name", build.PROGRAMS)
def test_every_shipped_image_is_s1_records(name: str) -> None:
    assert_s1_records((build.SHIPPED_DIR / f"{name}.s19").read_text())


@pytest.mark.usefixtures("toolchain")
def test_every_image_flash_legs_writes_is_s1_records(tmp_path: Path) -> None:
    from dogbot.flash.legs import build_only

    written = [path for path in build_only(tmp_path) if path.suffix == ".s19"]
    assert len(written) == len(build.PROGRAMS) + 4
    for path in written:
        assert_s1_records(path.read_text())
