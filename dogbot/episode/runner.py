"""The episode runner: read the sensors, ask the program, act, until a stop condition holds.

The paper's stop conditions (section 4, stage 2), checked after every step in
this order:

- success: the goal is reached (as the referee sees it; without one, never);
- dead: the same action has been chosen more than ``dead_repeats`` times in a row;
- time: ``max_steps`` steps have been taken.

The runner does not know whether the body is the simulator or the real robot;
it calls ``body.halt()`` on every way out, so hardware always ends at STOP.
Without a referee the goal terms are unknown: ``min_distance`` is NaN and
``is_goal`` and ``has_obstacle`` are false.
Ctrl-C deferred by ``dogbot.interrupt`` takes effect between steps (on the hardware
link also between BUSY polls, mid-phase: ``halt()`` then stops the legs).

The rules live in ``Episode``, which a caller can also step itself: the
Gymnasium environment (``dogbot.envs``) feeds it an agent's actions instead of
a controller's, so its episodes end exactly where the runner's do.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from dogbot.episode.body import Body, Controller, Referee
from dogbot.interrupt import check_interrupt
from dogbot.robot import Observation


@dataclass(frozen=True)
class EpisodeLimits:
    max_steps: int = 100
    dead_repeats: int = 50


@dataclass(frozen=True)
class StepRecord:
    """One step: the action chosen from ``sensors_before`` and the pose after it."""

    action: str
    sensors_before: tuple[bool, ...]
    after: Observation


@dataclass
class EpisodeResult:
    time: int
    is_goal: bool
    min_distance: float
    has_obstacle: bool
    is_killed: bool
    stop_reason: str  # "goal", "dead", "time"
    start: Observation
    final: Observation
    trajectory: list[StepRecord] = field(default_factory=list)

    def terms(self) -> dict[str, float | int | bool]:
        """The paper's fitness variables, by their paper names."""
        return {
            "isGoal": self.is_goal,
            "minDistance": self.min_distance,
            "hasObstacle": self.has_obstacle,
            "iskilled": self.is_killed,
            "Time": self.time,
        }


class Episode:
    """One episode's bookkeeping and its stop rules, a step at a time.

    ``run_episode`` drives it with a controller; the Gymnasium environment
    (``dogbot.envs``) drives it with an agent's actions. Both therefore stop
    for the same reasons at the same step: ``stop_reason`` is None while the
    episode goes on, then "goal", "dead" or "time" (checked in that order
    after every step). The caller calls ``body.halt()`` on every way out.
    """

    __slots__ = ("body", "referee", "limits", "record", "start", "observation", "trajectory", "min_distance",
                 "time", "stop_reason", "_previous_action", "_run_length", "_dead_repeats", "_max_steps")

    def __init__(self, body: Body, limits: EpisodeLimits, *, referee: Referee | None, record: bool = True):
        self.body = body
        self.referee = referee
        self.limits = limits
        self.record = record
        self._dead_repeats, self._max_steps = limits.dead_repeats, limits.max_steps

    def begin(self, seed: int | None = None) -> Observation:
        """Put the robot at the start; the episode may be over at once (started at the goal)."""
        referee = self.referee
        self.observation = self.start = self.body.reset(seed)
        self.min_distance = referee.distance_to_goal() if referee is not None else math.nan
        self.trajectory: list[StepRecord] = []
        self._previous_action: str | None = None
        self._run_length = 0
        self.time = 0
        self.stop_reason: str | None = None
        if referee is not None and referee.goal_reached():
            self.stop_reason = "goal"
        elif self.limits.max_steps <= 0:
            self.stop_reason = "time"
        return self.observation

    def step(self, action: str) -> Observation:
        """One cycle of ``action``; afterwards ``stop_reason`` says whether the episode is over."""
        # (Few attribute look-ups: this runs once per step of every episode.)
        if action == self._previous_action:
            run_length = self._run_length = self._run_length + 1
        else:
            run_length = self._run_length = 1
            self._previous_action = action
        before = self.observation
        self.observation = observation = self.body.step(action)
        time = self.time = self.time + 1
        if self.record:
            self.trajectory.append(StepRecord(action, before.sensors, observation))
        referee = self.referee
        if referee is not None:
            distance = referee.distance_to_goal()
            if distance < self.min_distance:
                self.min_distance = distance
            if referee.goal_reached():
                self.stop_reason = "goal"
                return observation
        if run_length > self._dead_repeats:
            self.stop_reason = "dead"
        elif time >= self._max_steps:
            self.stop_reason = "time"
        return observation

    def result(self) -> EpisodeResult:
        """The finished episode (call once ``stop_reason`` is set)."""
        stop_reason = self.stop_reason
        assert stop_reason is not None, "the episode is still going"
        referee = self.referee
        return EpisodeResult(
            time=self.time,
            is_goal=stop_reason == "goal",
            min_distance=self.min_distance,
            has_obstacle=referee is not None and referee.obstacle_to_goal(),
            is_killed=stop_reason == "dead",
            stop_reason=stop_reason,
            start=self.start,
            final=self.observation,
            trajectory=self.trajectory,
        )


def run_episode(
    controller: Controller,
    body: Body,
    limits: EpisodeLimits = EpisodeLimits(),
    *,
    referee: Referee | None,
    seed: int | None = None,
    record: bool = True,
) -> EpisodeResult:
    """Run one episode of ``controller`` on ``body`` from the start pose, judged by ``referee``."""
    try:
        controller.reset()
        episode = Episode(body, limits, referee=referee, record=record)
        observation = episode.begin(seed)
        step = episode.step
        while episode.stop_reason is None:
            check_interrupt()
            observation = step(controller(observation.sensors))
        return episode.result()
    finally:
        body.halt()
