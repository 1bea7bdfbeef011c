"""The talker's frame protocol, frame by frame, against the emulated board."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from dogbot.flash import images
from dogbot.flash.bootstrap import LinkError, Talker, open_link
from dogbot.flash.build import SHIPPED_DIR
from dogbot.hardware import protocol as p

from .fakeboard import BootBoard
from .protocol_fakehc11 import BOARDS

TALKER = bytes(images.load(SHIPPED_DIR / "talker.s19").as_binary())


@pytest.fixture(params=p.BOOT_BAUDS)
def talker(request: pytest.FixtureRequest) -> Iterator[Talker]:
    BOARDS["bench"] = BootBoard(bytes(range(256)) * 2)
    link = open_link("fakehc11://bench", request.param)
    client = Talker(link, request.param, sleep=lambda _: None)
    client.download(TALKER)
    yield client
    link.close()


def fake() -> BootBoard:
    return BOARDS["bench"]


def test_download_lifts_the_block_protection(talker: Talker) -> None:
    assert fake().bprot == 0 and fake().pc < len(TALKER)


def test_write_programs_and_reads_back_and_read_reads(talker: Talker) -> None:
    data = bytes([0x00, 0x5A, 0xFF, 0x81])
    assert talker.transact(p.CMD_WRITE, 0xB7F0, data) == data
    assert bytes(fake().eeprom[0x1F0:0x1F4]) == data
    assert fake().eeprom[0x1EF] == 0xEF and fake().eeprom[0x1F4] == 0xF4  # neighbours untouched
    assert talker.transact(p.CMD_READ, 0xB600, 3) == bytes([0, 1, 2])
    assert fake().violations == []


def test_a_frame_with_a_bad_sum_is_refused_and_nothing_is_written(talker: Talker) -> None:
    frame = bytearray(p.frame(p.CMD_WRITE, 0xB600, b"\x11\x22"))
    frame[-1] ^= 1
    talker.link.write(bytes(frame))
    assert talker.link.read(10) == bytes([p.REPLY_BAD_FRAME])
    assert fake().eeprom[:2] == bytes([0, 1])


@pytest.mark.parametrize("address", [0x0000, 0xB5FF, 0xB7F9, 0x1030, 0xF800, 0xFFF8])  # $FFF8 + 8 wraps to 0
def test_writes_outside_the_eeprom_or_config_are_refused(talker: Talker, address: int) -> None:
    eeprom, target = bytes(fake().eeprom), fake().read(address, 8)
    with pytest.raises(LinkError, match="refused"):
        talker.transact(p.CMD_WRITE, address, bytes(8))
    assert bytes(fake().eeprom) == eeprom and fake().read(address, 8) == target
    assert fake().violations == []  # it did not even try


def test_config_byte_can_be_programmed(talker: Talker) -> None:
    assert talker.transact(p.CMD_WRITE, p.CONFIG_ADDRESS, bytes([0x0B])) == bytes([0x0B])
    assert fake().config == 0x0B and fake().violations == []


def test_junk_and_resync_zeros_are_skipped(talker: Talker) -> None:
    talker.link.write(bytes([0x00, 0x13, 0xFF]))
    talker.link.write(p.frame(p.CMD_WRITE, 0xB600, b"\x01")[:-2])  # cut short: the talker waits for more
    talker.resync()
    assert talker.transact(p.CMD_READ, 0xB600, 1) == bytes([0])
    assert talker.link.read(10) == b""
