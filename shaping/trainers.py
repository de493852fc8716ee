"""Reinforcement programs: the book's artificial trainers (L363, L442, L445-L450).

A program watches the geometry of each move (the agent only ever sees bits) and gives immediate,
step-by-step reinforcement: ``reward`` (+10) if the move is correct for the current goal,
``punishment`` (-15) otherwise (L465; ``punishment=0`` is the "only rewards" trainer of Table 4.2).
Its behaviours are listed in priority order with their releasers; the goal is the first active one
(L180: "if predator then Escape elif hungry then Feed else Chase").

``judge="result"`` judges the world after the cycle, where the objects moved too; ``"intention"``
judges the commanded move in the ideal kinematics with the objects held still (§5.2.3, L474).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from shaping import autonomouse as am
from shaping.worlds import FOOD_RANGE_PX, LAIR_RADIUS_PX, SONAR_RANGE_PX, Geometry, Move, sonar_reading

_EPS_PX = 1e-9


@dataclass(frozen=True)
class Judgement:
    """The trainer's verdict on one move: the goal it judged against, and whether it was correct."""

    goal: str
    correct: bool


def not_farther(distance_before_px: float, distance_after_px: float, moved: bool) -> bool:
    """RP-Chase's test (L363): the mouse moved and the target is not farther than before."""
    return moved and distance_after_px <= distance_before_px + _EPS_PX


def _gap(a: Geometry, target: tuple[float, float] | None) -> float:
    return am.distance(a.agent.xy, target)


def _still(before: Geometry, seen: Geometry) -> bool:
    return am.distance(before.agent.xy, seen.agent.xy) < _EPS_PX


def _turn_rad(before: Geometry, seen: Geometry) -> float:
    return math.remainder(seen.agent.heading_rad - before.agent.heading_rad, math.tau)


class ReinforcementProgram:
    """Base of the trainers. Subclasses list ``RULES``: ``(behaviour, releaser, rule)`` method names.

    Args:
        reward: Reinforcement of a correct move (+10, L465).
        punishment: Reinforcement of a wrong one (-15; 0 gives the rewards-only trainer).
        judge: ``"result"`` or ``"intention"`` (see the module docstring).
    """

    RULES: tuple[tuple[str, str, str], ...] = ()

    def __init__(self, *, reward: float = 10.0, punishment: float = -15.0, judge: str = "result") -> None:
        if judge not in ("result", "intention"):
            raise ValueError(f"{type(self).__name__}: judge={judge!r} must be 'result' or 'intention'")
        for name, value in (("reward", reward), ("punishment", punishment)):
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"{type(self).__name__}: {name}={value!r} must be a finite number")
        if reward <= 0 or punishment > 0:
            raise ValueError(f"{type(self).__name__}: need reward > 0 and punishment <= 0, got {reward}, {punishment}")
        self.reward = float(reward)
        self.punishment = float(punishment)
        self.judge = judge

    @property
    def behaviours(self) -> tuple[str, ...]:
        """Behaviour names, highest priority first."""
        return tuple(r[0] for r in self.RULES)

    def reset(self) -> None:
        """Forget any memory of past moves (a new run)."""

    def active(self, behaviour: str, g: Geometry) -> bool:
        """Whether ``behaviour``'s releaser is present (its goal applies) in ``g``."""
        return getattr(self, self._rule(behaviour)[1])(g)

    def goal(self, g: Geometry) -> str | None:
        """The highest-priority active behaviour, or None."""
        return next((b for b, releaser, _ in self.RULES if getattr(self, releaser)(g)), None)

    def correct(self, behaviour: str, move: Move) -> bool:
        """Whether ``move`` is correct for ``behaviour`` (whatever the current goal)."""
        seen = move.after if self.judge == "result" else move.ideal
        return bool(getattr(self, self._rule(behaviour)[2])(move.before, seen, move))

    def judge_move(self, move: Move) -> Judgement | None:
        """Judge ``move`` against the goal of the world before it (None if no goal applies)."""
        goal = self.goal(move.before)
        return None if goal is None else Judgement(goal, self.correct(goal, move))

    def reinforcement(self, correct: bool) -> float:
        return self.reward if correct else self.punishment

    def _rule(self, behaviour: str) -> tuple[str, str, str]:
        for rule in self.RULES:
            if rule[0] == behaviour:
                return rule
        raise KeyError(f"{type(self).__name__} has no behaviour {behaviour!r}; it has {list(self.behaviours)}")

    # releasers
    def always(self, g: Geometry) -> bool:
        return True

    def predator_present(self, g: Geometry) -> bool:
        return g.predator_heard

    def hungry(self, g: Geometry) -> bool:
        return _gap(g, g.food) < FOOD_RANGE_PX

    def light_seen(self, g: Geometry) -> bool:
        return g.light_visible

    # rules: (before, seen, move) -> correct
    def not_farther_from_light(self, before: Geometry, seen: Geometry, move: Move) -> bool:
        """RP-Chase (L363): reward iff the move does not increase the distance from the light.

        The mouse must also have moved: judged against a light held still (``"intention"``),
        standing still would otherwise always be rewarded.
        """
        return not_farther(_gap(before, before.light), _gap(seen, seen.light), not _still(before, seen))

    def to_lair_and_wait(self, before: Geometry, seen: Geometry, move: Move) -> bool:
        """RP-Escape (L363): approach the lair while it is far, stay still once it is close."""
        if _gap(before, before.lair) > LAIR_RADIUS_PX:
            return _gap(seen, seen.lair) < _gap(before, before.lair) - _EPS_PX
        return _still(before, seen)

    def not_farther_from_food(self, before: Geometry, seen: Geometry, move: Move) -> bool:
        """Feed (inferred, notes §5.3): like RP-Chase, with the food in place of the light."""
        return not_farther(_gap(before, before.food), _gap(seen, seen.food), not _still(before, seen))

    def farther_from_predator(self, before: Geometry, seen: Geometry, move: Move) -> bool:
        """Escape from a chasing predator (inferred, notes §5.3): reward iff the distance increases."""
        predator = seen.predator if seen.predator is not None else before.predator
        return _gap(seen, predator) > _gap(before, before.predator) + _EPS_PX


class ChaseTrainer(ReinforcementProgram):
    """RP-Chase for the Chase world (L363)."""

    RULES = (("chase", "always", "not_farther_from_light"),)


class EscapeTrainer(ReinforcementProgram):
    """RP-Escape alone: reach the lair and wait there while the predator is heard (L363)."""

    RULES = (("escape", "predator_present", "to_lair_and_wait"),)


class ChaseEscapeTrainer(ReinforcementProgram):
    """The Chase/Escape RP, the same for every architecture (L363): Escape while the predator is heard."""

    RULES = (("escape", "predator_present", "to_lair_and_wait"), ("chase", "always", "not_farther_from_light"))


class ChaseFeedEscapeTrainer(ReinforcementProgram):
    """Chase/Feed/Escape (L180): flee a present predator, else feed when hungry, else chase."""

    RULES = (("escape", "predator_present", "farther_from_predator"), ("feed", "hungry", "not_farther_from_food"),
             ("chase", "always", "not_farther_from_light"))


class FindHiddenTrainer(ReinforcementProgram):
    """Find Hidden (L442): chase a seen light; else search: approach what the sonar senses, move
    along what a bumper touches, or else keep turning the way it last turned."""

    RULES = (("chase", "light_seen", "approaches_light"), ("search", "always", "searches"))

    def __init__(self, *, reward: float = 10.0, punishment: float = -15.0, judge: str = "result") -> None:
        super().__init__(reward=reward, punishment=punishment, judge=judge)
        self.last_turn = 0

    def reset(self) -> None:
        self.last_turn = 0

    def approaches_light(self, before: Geometry, seen: Geometry, move: Move) -> bool:
        return _gap(seen, before.light) < _gap(before, before.light) - _EPS_PX

    def searches(self, before: Geometry, seen: Geometry, move: Move) -> bool:
        turn = _turn_rad(before, seen)
        direction = (turn > _EPS_PX) - (turn < -_EPS_PX)
        if before.sonar_px <= SONAR_RANGE_PX:
            ok = seen.sonar_px < before.sonar_px - _EPS_PX
        elif any(before.bumpers):
            ok = direction == 0 and not _still(before, seen)
        else:
            ok = direction != 0 and direction == (self.last_turn or direction)
        if direction:
            self.last_turn = direction
        return ok


SEARCH_CLASSES = ("very_close", "close", "far", "very_far")
"""The trainer's quantisation of the 0..255 sonar reading, 64 levels each (L450)."""


class SearchTrainer(ReinforcementProgram):
    """The sonar-granularity Search RP (L445-L450), on the trainer's 4 distance classes:
    very close -> back up, close -> turn, far -> forward slowly, very far -> forward quickly."""

    RULES = (("search", "always", "fits_distance"),)

    def distance_class(self, g: Geometry) -> str:
        return SEARCH_CLASSES[sonar_reading(g.sonar_px) // 64]

    def fits_distance(self, before: Geometry, seen: Geometry, move: Move) -> bool:
        turn = abs(_turn_rad(before, seen)) > _EPS_PX
        a, b = before.agent, seen.agent
        advance = (b.x_px - a.x_px) * math.cos(a.heading_rad) + (b.y_px - a.y_px) * math.sin(a.heading_rad)
        kind = self.distance_class(before)
        if kind == "very_close":
            return not turn and advance < -_EPS_PX
        if kind == "close":
            return turn
        speed = am.STEP_PX if kind == "far" else am.MAX_SPEED_PX
        return not turn and abs(advance - speed) < 1e-6
