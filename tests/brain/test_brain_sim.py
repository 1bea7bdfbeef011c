"""The real brain image in the emulator: the host's choices step for step, the gait on the wire, the faults."""

from __future__ import annotations

import pytest
from deap import gp

from dogbot.brain.emulator import BrainChooser, BrainRig, BrainSimBody, cycles_at
from dogbot.brain.image import BrainImage, build_image, image_for_tree
from dogbot.episode.runner import EpisodeResult, run_episode
from dogbot.experiment import Experiment
from dogbot.gp.controller import behaviour_key, controller_for
from dogbot.hardware import protocol as p
from dogbot.hardware.gaits import GAITS
from dogbot.hardware.hc11board import PinConflict
from dogbot.hardware.virtual_board import VirtualBoard
from dogbot.vocabulary import ACTIONS, SENSORS

from .conftest import random_programs

SEEDS = (0, 1)
BLINK_PERIOD_S = p.BRAIN_BLINK_PHASES * (1 << p.BRAIN_BLINK_SHIFT) * p.BRAIN_TICK_S


def brain_episode(image: BrainImage, experiment: Experiment, seed: int) -> tuple[EpisodeResult, BrainSimBody]:
    body = BrainSimBody(image, experiment.make_body())
    return run_episode(BrainChooser(body), body, experiment.config.episode.limits(), referee=body.sim, seed=seed), body


def host_episode(tree: gp.PrimitiveTree, typing: str, experiment: Experiment, seed: int) -> EpisodeResult:
    """What ``dogbot replay`` does on the simulator."""
    sim = experiment.make_body()
    return experiment.run(controller_for(behaviour_key(tree, typing)), seed, body=sim, referee=sim)


@pytest.mark.parametrize("typing", ["strict", "loose"])
def test_the_brain_chooses_the_hosts_actions_step_for_step(
    typing: str, experiment: Experiment, patient_experiment: Experiment
) -> None:
    reasons = set()
    for tree in random_programs(typing, 5, seed=7, stateful=3 if typing == "loose" else 0):
        # one seed with the tight dead rule, one where every run ends by time
        for seed, setup in zip(SEEDS, (experiment, patient_experiment)):
            image = image_for_tree(tree, typing, setup.config.episode.limits())
            host = host_episode(tree, typing, setup, seed)
            brain, body = brain_episode(image, setup, seed)
            assert [s.action for s in brain.trajectory] == [s.action for s in host.trajectory], (tree, seed)
            assert [s.sensors_before for s in brain.trajectory] == [s.sensors_before for s in host.trajectory]
            assert brain.stop_reason == host.stop_reason
            body.check_end(brain.stop_reason)  # the brain ended by itself for the same reason
            assert body.latencies and max(body.latencies) < 2000  # under 1 ms from the cycle's end
            reasons.add(host.stop_reason)
    # the brain's own ends were exercised (loose programs with deviate actions alternate: no dead end here)
    assert reasons >= ({"dead", "time"} if typing == "strict" else {"time"})


def constant(action: str, experiment: Experiment) -> BrainImage:
    if action == "STOP":  # a sensor in an action position: the loose program idles
        return build_image("loose", ["SL"], experiment.config.episode.limits())
    return build_image("strict", (action,) * 64, experiment.config.episode.limits())


@pytest.mark.parametrize("action", [*ACTIONS, "STOP"])
def test_each_behaviour_goes_out_as_its_gait_phases_each_after_busy_rose_and_fell(
    action: str, experiment: Experiment
) -> None:
    body = BrainSimBody(constant(action, experiment), experiment.make_body())
    body.reset(0)
    rig = body.rig
    assert rig is not None
    seen: list[tuple[int, int, float, float]] = []  # cycle, word, and the BUSY rise and fall of the word before
    latch = rig.strobe

    def spy(cycle: int, word: int) -> None:
        seen.append((cycle, word, *rig.legs.busy_edges()))
        latch(cycle, word)

    rig.strobe = spy  # type: ignore[method-assign]
    chooser = BrainChooser(body)
    observation = body.sim.observe()
    for _ in range(2):
        assert chooser(observation.sensors) == action
        observation = body.step(action)
    body.halt()
    assert [word for _, word, _, _ in seen] == [*GAITS[action], *GAITS[action], p.ALL_STOP]
    for (before, _, _, _), (cycle, _, rose, fell) in zip(seen, seen[1:]):
        assert before < cycles_at(rose) < cycles_at(fell) <= cycle  # waited for BUSY to rise, then to fall
    assert body.end_reason == "button"  # the runner stopped it: the brain has no goal sensor


def test_a_change_of_behaviour_is_preceded_by_one_all_stop_phase(experiment: Experiment) -> None:
    """The resync: the legs' phase bits go back to their start phases before a new behaviour
    (not before the same one again, nor after STOP, nor for STOP itself, which is all-STOP)."""
    # SL touched: STOP (a sensor in an action position); else SR touched: LEFT; else FORW; SR+TS1: RIGHT
    tokens = ["IF_NOT", "SL", "IF_NOT", "SR", "FORW", "IF_NOT", "TS1", "LEFT", "RIGHT", "TS2"]
    image = build_image("loose", tokens, experiment.config.episode.limits())
    body = BrainSimBody(image, experiment.make_body())
    body.reset(0)
    rig = body.rig
    assert rig is not None
    chooser = BrainChooser(body)
    touched = {"": (), "SR": ("SR",), "SL": ("SL",), "RIGHT": ("SR", "TS1")}
    plan = [("", "FORW"), ("", "FORW"), ("SR", "LEFT"), ("SR", "LEFT"), ("SL", "STOP"), ("", "FORW"),
            ("SL", "STOP"), ("SR", "LEFT"), ("RIGHT", "RIGHT"), ("", "FORW")]
    first = len(rig.strobes)
    for reading, action in plan:
        sensors = tuple(name in touched[reading] for name in SENSORS)
        assert chooser(sensors) == action  # type: ignore[arg-type]
        body.step(action)
    words = [word for _, word in rig.strobes[first:]]
    g, stop = GAITS, p.ALL_STOP
    assert words == [*g["FORW"], *g["FORW"], stop, *g["LEFT"], *g["LEFT"], stop, stop, *g["FORW"], stop, stop,
                     *g["LEFT"], stop, *g["RIGHT"], stop, *g["FORW"]]
    assert rig.legs.cycles == [action for _, action in plan]  # the legs walked what the brain chose
    assert rig.legs.phases == p.START_PHASES


class DeadLegs(VirtualBoard):
    @property
    def busy(self) -> bool:
        return False


class StuckLegs(VirtualBoard):
    @property
    def busy(self) -> bool:
        return self.latched[-1:] != [p.ALL_STOP] or self.clock.now() < 1.0


def blinks(rig: BrainRig, start: float) -> int:
    """Rising edges of the LED in one blink period from ``start`` (seconds)."""
    begin, end = cycles_at(start), cycles_at(start + BLINK_PERIOD_S)
    level, rises = 0, 0
    for edge in rig.board.edges:
        on = edge.porta & p.BRAIN_PIN_LED
        if on and not level and begin <= edge.cycle < end:
            rises += 1
        level = on
    return rises


def faulted(image: BrainImage, experiment: Experiment, legs: type | None = None, hang_at: int | None = None) -> BrainRig:
    body = BrainSimBody(image, experiment.make_body())
    body.reset(0)
    rig = body.rig
    assert rig is not None
    if legs is not None:
        rig.legs.__class__ = legs
    if hang_at is not None:
        rig.board.write(hang_at, bytes([0x20, 0xFE]))  # bra *: the main line hangs, nobody feeds the COP
    rig.run_for(1.5)
    return rig


@pytest.mark.parametrize(
    ("fault", "code"),
    [("no-busy", p.FAULT_NO_BUSY), ("stuck-busy", p.FAULT_BUSY_STUCK), ("cop", p.FAULT_COP)],
)
def test_faults_end_with_all_stop_and_the_led_code(fault: str, code: int, experiment: Experiment) -> None:
    image = constant("FORW", experiment)
    rig = faulted(image, experiment, legs={"no-busy": DeadLegs, "stuck-busy": StuckLegs}.get(fault),
                  hang_at=image.symbols["think"] if fault == "cop" else None)
    assert rig.reason == p.BRAIN_REASONS[code] and not rig.running
    assert rig.strobes[-1][1] == p.ALL_STOP and rig.board.portb_writes[-1][1] == p.ALL_STOP
    assert [r.kind for r in rig.board.resets] == (["cop"] if fault == "cop" else [])
    end = rig.strobes[-1][0] / p.E_CLOCK_HZ
    rig.run_for(BLINK_PERIOD_S + 0.5)
    assert blinks(rig, end + 0.3) == code


def test_busy_timeouts_are_the_hosts(experiment: Experiment) -> None:
    rig = faulted(constant("FORW", experiment), experiment, legs=DeadLegs)
    first, end = rig.strobes[1][0], rig.strobes[-1][0]
    assert p.BUSY_RISE_S <= (end - first) / p.E_CLOCK_HZ <= p.BUSY_RISE_S + 2 * p.BRAIN_TICK_S


def test_driving_the_sensor_lines_as_outputs_is_caught(experiment: Experiment) -> None:
    image = constant("FORW", experiment)
    body = BrainSimBody(image, experiment.make_body())
    body.reset(0)
    rig = body.rig
    assert rig is not None
    start = image.symbols["restart"]
    at = next(a for a in range(start, start + 0x20) if rig.board.read(a, 2) == bytes([0xA7, 0x07]))  # staa DDRC,x
    rig.board.write(at, 0x63)  # com DDRC,x: PC5..PC0 would fight the sensor switches
    rig.board.reset_through(0xFFFA)
    with pytest.raises(PinConflict, match="drives PC pins"):
        rig.run_for(0.01)


def test_brain_sim_walks_the_host_runs_episode_with_a_drawn_gait_and_the_mazes_step_limit() -> None:
    """--port brain-sim on a config with robot.randomize and episode.steps_per_metre: the same
    gait draw as the simulator, and the brain ends by time when the host's runner does."""
    from dogbot.brain.emulator import open_brain_sim
    from dogbot.config import load_config
    from dogbot.evolve.reference import _tree
    from dogbot.resources import resolve_config

    config = load_config(resolve_config("maze2-randomized"), {"episode.steps_per_metre": 5, "episode.max_steps": 100})
    experiment = Experiment.from_config(config)
    assert experiment.limits(0).max_steps < config.episode.max_steps  # the maze's own limit is shorter
    tree = _tree(["IF_NOT", "SR", "IF_NOT", "TS4", "FORW", "RIGHT", "LEFT"])
    for seed in (3, 7):
        host = experiment.run(controller_for(behaviour_key(tree, "strict")), seed)
        chooser, body, _ = open_brain_sim(tree, "strict", experiment, "test")
        brain = experiment.run(chooser, seed, body=body, referee=body.sim)
        assert brain.trajectory == host.trajectory and brain.stop_reason == host.stop_reason
        body.check_end(brain.stop_reason)

