"""flash-legs against a fake board: the bootstrap ROM modelled, the real talker emulated."""

from __future__ import annotations

from pathlib import Path

import bincopy
import pytest
from click.testing import CliRunner

from dogbot.cli import main
from dogbot.errors import ConfigError, HardwareError
from dogbot.flash import images
from dogbot.flash.build import SHIPPED_DIR
from dogbot.flash.legs import TRAP, flash_legs
from dogbot.hardware import protocol as p

from .fakeboard import BootBoard, Faults
from .protocol_fakehc11 import BOARDS, CLOSED

IMAGE = images.load(SHIPPED_DIR / "legs.s19")
TALKER_SIZE = len(images.load(SHIPPED_DIR / "talker.s19").as_binary())
SIZE = len(images.raw(IMAGE))
WORN = next(a for a in range(p.EEPROM_BASE + 0x40, p.EEPROM_BASE + SIZE) if IMAGE[a] and not IMAGE[a] & 0x04)
"""A cell past the first blocks whose image byte has bit 2 clear: a stuck-at-1 bit 2 spoils it.
Not a $00 byte: the blank fake EEPROM already holds that, so the talker leaves it alone."""


def board(name: str, eeprom: bytes | None = None, **faults: object) -> BootBoard:
    fake = BootBoard(eeprom, Faults(**faults))  # type: ignore[arg-type]
    BOARDS[name] = fake
    return fake


def expected(leg: str) -> bytes:
    return images.raw(images.with_leg_id(IMAGE, leg))


def flash(name: str, leg: str = "LF", **kwargs: object) -> None:
    """Flash through the fake; when asked to reset, the user presses the fake's reset."""
    kwargs.setdefault("ask", lambda _: BOARDS[name].reset())
    flash_legs(f"fakehc11://{name}", leg, 7812, sleep=lambda _: None, say=lambda _: None, **kwargs)  # type: ignore[arg-type]


def cli(*args: str, keys: str = "") -> tuple[int, str]:
    result = CliRunner().invoke(main, ["flash-legs", *args], input=keys)
    return result.exit_code, result.output


@pytest.mark.parametrize("baud", ["7812", "1200"])
def test_cli_flashes_a_board_byte_identical_with_its_leg_id(baud: str) -> None:
    fake = board("lh")
    code, out = cli("--port", "fakehc11://lh", "--leg", "LH", "--baud", baud)
    assert code == 0, out
    assert f"LH: {SIZE} bytes programmed and verified" in out
    assert bytes(fake.eeprom[:SIZE]) == expected("LH")
    assert fake.eeprom[p.LEG_ID_ADDRESS - p.EEPROM_BASE] == p.LEGS.index("LH")
    assert fake.eeprom[SIZE:] == bytes(p.EEPROM_SIZE - SIZE)  # nothing outside the image touched
    assert fake.violations == []
    assert fake.config == 0x0F  # CONFIG only with --enable-cop
    assert CLOSED[-1] == "lh"


def test_enable_cop_clears_only_nocop_once() -> None:
    fake = board("cop")
    code, out = cli("--port", "fakehc11://cop", "--leg", "RF", "--enable-cop")
    assert code == 0, out
    assert "RF: CONFIG $0F -> $0B: COP enabled from the next reset" in out
    assert fake.config == 0x0F & ~p.CONFIG_NOCOP and fake.violations == []
    fake.reset()
    code, out = cli("--port", "fakehc11://cop", "--leg", "RF", "--enable-cop")
    assert code == 0 and "CONFIG $0B: COP already enabled" in out


def test_all_walks_through_four_boards_one_at_a_time() -> None:
    fakes: dict[str, BootBoard] = {}
    prompts: list[str] = []

    def connect_next(text: str) -> None:
        prompts.append(text)
        leg = text.split()[2]
        fakes[leg] = board("desk")

    flash("desk", "all", ask=connect_next)
    assert [text.split()[2] for text in prompts] == list(p.LEGS)
    assert all("bootstrap" in text and "reset" in text for text in prompts)
    for leg, fake in fakes.items():
        assert bytes(fake.eeprom[:SIZE]) == expected(leg)
        assert fake.violations == []


def test_reflashing_only_reprograms_the_bytes_that_change() -> None:
    old = expected("LF") + bytes(p.EEPROM_SIZE - SIZE)
    fake = board("again", old)
    flash("again", "RH")
    assert bytes(fake.eeprom[:SIZE]) == expected("RH")
    assert fake.cycles < 2 * p.E_CLOCK_HZ  # serial time plus one byte: a full flash takes 10 s


def test_a_single_lost_byte_mid_image_is_retried_and_the_flash_completes() -> None:
    fake = board("lossy", drop_host_bytes={1 + TALKER_SIZE + 200})
    flash("lossy")
    assert bytes(fake.eeprom[:SIZE]) == expected("LF")


@pytest.mark.parametrize(
    ("faults", "message"),
    [
        ({"silent": True}, r"no echo from the board: is it in bootstrap mode .* \(4 attempts\); EEPROM untouched$"),
        ({"corrupt_echo_at": 17}, r"echo mismatch at talker byte 17: sent \$[0-9A-F]{2}, got \$[0-9A-F]{2} .*EEPROM untouched$"),
        ({"drop_host_bytes": {40}}, rf"dropped bytes: the echo lost byte 39 of {TALKER_SIZE} \(4 attempts\); EEPROM untouched$"),
        ({"drop_host_bytes": {TALKER_SIZE}}, rf"dropped bytes: the echo lost byte {TALKER_SIZE - 1} of {TALKER_SIZE} \(4 attempts\); EEPROM untouched$"),
        ({"drop_host_bytes": set(range(TALKER_SIZE + 120, 100_000, 9))},
         rf"LF: .*3 retries failed; EEPROM left incomplete \(\d+ of {SIZE} bytes verified; .* trap"),
        ({"stuck_bits": {WORN: 0x04}},
         rf"read-back mismatch at \${WORN:04X}: wrote \${IMAGE[WORN]:02X}, reads \${IMAGE[WORN] | 4:02X} after 4 "
         rf"attempts.*\({(WORN - p.EEPROM_BASE) // 16 * 16} of {SIZE} bytes verified; .* trap"),
    ],
    ids=["silent", "corrupt-echo", "drops-in-download", "drops-last-byte", "drops-in-frames", "worn-cell"],
)
def test_line_and_board_faults_are_one_clear_error(faults: dict[str, object], message: str) -> None:
    fake = board("faulty", **faults)
    CLOSED.clear()
    with pytest.raises(HardwareError, match=message) as caught:
        flash("faulty")
    assert "\n" not in str(caught.value)
    assert CLOSED == ["faulty"]  # the line is closed on the failure path too
    assert fake.violations == [] or "drop_host_bytes" in faults


def test_cli_reports_faults_as_one_line_exit_1() -> None:
    board("mute", silent=True)
    code, out = cli("--port", "fakehc11://mute", "--leg", "RF", keys="\n" * 3)  # Enter at each of the 3 retries
    assert code == 1
    *prompts, error = out.splitlines()
    assert error.startswith("Error: fakehc11://mute: no echo from the board") and error.endswith("(4 attempts); EEPROM untouched")
    assert len(prompts) == 3 and all("Press the board's reset" in line for line in prompts)


@pytest.mark.parametrize(
    ("port", "why"),
    [("fakehc11://busy", "port is busy"), ("/dev/ttyDOGBOT-NONE", "no such port")],
)
def test_port_that_cannot_be_opened(port: str, why: str) -> None:
    code, out = cli("--port", port, "--leg", "LF")
    assert code == 1 and why in out and out.count("\n") == 1


def fail_at_frame(fake: BootBoard, frame: int, error: BaseException) -> None:
    """The host's ``frame``-th write to ``fake`` raises ``error`` (Ctrl-C, an unplugged adapter)."""
    frames = 0
    real_write = fake.host_write

    def write(data: bytes, baud: int) -> None:
        nonlocal frames
        frames += 1
        if frames == frame:
            raise error
        real_write(data, baud)

    fake.host_write = write  # type: ignore[method-assign]


def test_ctrl_c_while_programming_says_the_eeprom_is_incomplete() -> None:
    fake = board("impatient")
    fail_at_frame(fake, 6, KeyboardInterrupt())
    with pytest.raises(HardwareError, match=rf"interrupted; EEPROM left incomplete \(48 of {SIZE} bytes verified"):
        flash("impatient")
    assert bytes(fake.eeprom[:2]) == TRAP  # the board sits still at reset
    assert bytes(fake.eeprom[2:48]) == expected("LF")[2:48]


def test_build_only_writes_images_and_per_leg_copies(tmp_path: Path, toolchain: None) -> None:
    code, out = cli("--build-only", "--out", str(tmp_path))
    assert code == 0, out
    assert (tmp_path / "legs.s19").read_bytes() == (SHIPPED_DIR / "legs.s19").read_bytes()
    for index, leg in enumerate(p.LEGS):
        patched = images.load(tmp_path / f"legs-{leg}.s19")
        assert patched[p.LEG_ID_ADDRESS] == index
        assert images.raw(patched) == expected(leg)


def test_build_only_needs_out() -> None:
    code, out = cli("--build-only")
    assert code == 2 and "--out" in out


def test_an_image_outside_the_eeprom_is_refused_before_any_port_is_opened(tmp_path: Path) -> None:
    big = bincopy.BinFile()
    big.add_binary(bytes(600), address=p.EEPROM_BASE)
    (tmp_path / "legs.s19").write_text(big.as_srec())
    (tmp_path / "talker.s19").write_bytes((SHIPPED_DIR / "talker.s19").read_bytes())
    CLOSED.clear()
    with pytest.raises(ConfigError, match=r"legs\.s19: image spans \$B600-\$B857, outside the 512-byte EEPROM"):
        flash("never", images_dir=tmp_path)
    assert CLOSED == []


def test_a_bad_download_asks_for_a_reset_and_retries() -> None:
    fake = board("flaky", corrupt_echo_at=5, faulty_downloads=1)
    asked: list[str] = []

    def press_reset(text: str) -> None:
        asked.append(text)
        fake.reset()

    flash("flaky", ask=press_reset)
    assert len(asked) == 1
    assert asked[0].startswith("echo mismatch at talker byte 5") and "reset" in asked[0] and "2 of 4" in asked[0]
    assert bytes(fake.eeprom[:SIZE]) == expected("LF")


def test_flashing_without_a_port_is_a_usage_error() -> None:
    code, out = cli("--leg", "LF")
    assert code == 2 and "--port is required to flash" in out


@pytest.mark.parametrize("baud, hint", [("7812", True), ("1200", False)])
def test_an_echo_mismatch_at_7812_baud_suggests_1200(baud: str, hint: bool) -> None:
    board("garbled", corrupt_echo_at=3)
    code, out = cli("--port", "fakehc11://garbled", "--leg", "LF", "--baud", baud, "--retries", "0")
    assert code == 1 and "echo mismatch at talker byte 3" in out
    assert ("CP210x among them, cannot make 7812 baud: try --baud 1200" in out) == hint


def test_build_only_into_a_folder_that_cannot_be_made_is_one_line(tmp_path: Path, toolchain: None) -> None:
    (tmp_path / "blocker").write_text("a file, not a folder")
    code, out = cli("--build-only", "--out", str(tmp_path / "blocker" / "fw"))
    assert code == 1 and out.startswith(f"Error: {tmp_path / 'blocker'}") and "Not a directory" in out
    assert out.count("\n") == 1


def test_a_final_read_back_that_differs_leaves_the_entry_trapped(monkeypatch: pytest.MonkeyPatch) -> None:
    """The last pass runs before the real entry goes in: a board that fails it sits still."""
    from dogbot.flash.bootstrap import Talker

    fake = board("disturbed")
    real = Talker.with_retries

    def disturbed_read(self, retries, cmd, address, payload):  # type: ignore[no-untyped-def]
        got = real(self, retries, cmd, address, payload)
        if cmd == p.CMD_READ and address == p.EEPROM_BASE + 64:  # a block changed by a later write
            return bytes([got[0] ^ 0x01]) + got[1:]
        return got

    monkeypatch.setattr(Talker, "with_retries", disturbed_read)
    with pytest.raises(HardwareError, match=r"final read-back of \$B640 differs from the image"):
        flash("disturbed")
    assert bytes(fake.eeprom[:2]) == TRAP


def test_a_serial_adapter_unplugged_mid_flash_is_one_line(monkeypatch: pytest.MonkeyPatch) -> None:
    import serial

    from . import protocol_fakehc11

    fake = board("unplugged")
    fail_at_frame(fake, 6, serial.SerialException("write failed: [Errno 5] Input/output error"))

    def hung_up(self) -> None:  # what termios.tcflush does on a tty that is gone
        import termios

        raise termios.error(5, "Input/output error")

    monkeypatch.setattr(protocol_fakehc11.Serial, "reset_output_buffer", hung_up)
    code, out = cli("--port", "fakehc11://unplugged", "--leg", "LF")
    assert code == 1 and out.count("\n") == 1, out
    assert out.startswith("Error: fakehc11://unplugged: LF: the serial link failed (write failed")
    assert "EEPROM left incomplete" in out
    assert bytes(fake.eeprom[:2]) == TRAP


def test_the_cli_stops_at_a_prompt_without_input_and_flashes_nothing() -> None:
    # click.pause returned at once without a terminal (and on any key, and on Ctrl-C): the board on
    # the port, still in bootstrap mode, was flashed as the next leg.
    fake = board("prompt")
    result = CliRunner().invoke(main, ["flash-legs", "--port", "fakehc11://prompt", "--leg", "all"], input="")
    assert result.exit_code == 1
    assert "Connect the LF board to fakehc11://prompt" in result.output and "Aborted!" in result.output
    assert "bytes programmed" not in result.output and "RF" not in result.output
    assert bytes(fake.eeprom) == bytes(p.EEPROM_SIZE) and fake.violations == []


def test_a_prompt_at_a_board_stops_on_ctrl_c(monkeypatch) -> None:
    import click

    from dogbot.cli import wait_for_enter

    def ctrl_c(prompt: str) -> str:
        raise KeyboardInterrupt

    monkeypatch.setattr(click.termui, "visible_prompt_func", ctrl_c)
    with pytest.raises(click.Abort):
        wait_for_enter("Press the board's reset, then Enter")


def test_an_s19_file_with_a_character_that_is_not_hex_is_one_line(tmp_path: Path) -> None:
    bad = tmp_path / "bad.s19"
    bad.write_text("S1ZZ00B6\n")  # bincopy raises ValueError here, not its own error
    with pytest.raises(ConfigError, match=rf"^{bad}: not a valid S19 image: non-hexadecimal number"):
        images.load(bad)
