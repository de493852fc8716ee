"""Scripted demonstrators: who presses the buttons when no person does.

A demonstrator looks at a session as a person at the panel would, through a reaction delay: it
decides from the features it saw ``reaction_s`` ago and the state the robot is in now, and returns
the state to direct (or None). It keeps no memory of its own, everything it uses is in the session
(and a novice's randomness is drawn from its seed, the episode and the tick), so a session resumed
from its journal meets the same demonstrator it had.

* :class:`ExpertDemonstrator` runs the paper's forwardL/forwardR protocol,
  :class:`hfa.demonstrators.ForwardLRDemonstrator`, with a human-like delay.
* :class:`NoviceDemonstrator` is the expert with a settable delay and error rate: an error is a
  wrong button or a late one.
* :class:`StopWhenBigDemonstrator` teaches the hierarchy's top level: approach until the ball is
  big enough in the frame, then stop (or, given the servo protocol, the same task as one
  monolithic automaton).
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Protocol

import numpy as np

from hfa.automaton import FLAGS, START
from hfa.demonstrators import ForwardLRDemonstrator
from humanoid.camera import FOCAL_PX
from humanoid.field import BALL_RADIUS_M

HUMAN_REACTION_S = 0.3
"""Simple visual reaction time of a person pressing a button."""


class Demonstrator(Protocol):
    """Chooses the directive for the session's current tick, or None to let things be."""

    def act(self, session) -> str | None:
        """The state to direct now, or None."""


def _seen(session, reaction_s: float) -> dict[str, Any]:
    return session.observation(max(0, round(reaction_s / session.tick_s)))


def _check_delay(reaction_s: float) -> None:
    if isinstance(reaction_s, bool) or not isinstance(reaction_s, (int, float)) or not 0 <= reaction_s <= 5:
        raise ValueError(f"reaction_s must be a number of seconds in [0, 5], got {reaction_s!r}")


class ExpertDemonstrator:
    """The forwardL/forwardR protocol, seen through a reaction delay.

    Args:
        reaction_s: How old the features are that the decision is made from.
        protocol: The protocol (default: :class:`ForwardLRDemonstrator` with its defaults).
    """

    def __init__(self, *, reaction_s: float = HUMAN_REACTION_S, protocol: ForwardLRDemonstrator | None = None) -> None:
        _check_delay(reaction_s)
        self.reaction_s = reaction_s
        self.protocol = protocol if protocol is not None else ForwardLRDemonstrator()

    def act(self, session) -> str | None:
        want = self.protocol.choose(session.state, _seen(session, self.reaction_s))
        return None if want == session.state else want


class NoviceDemonstrator:
    """The expert's protocol with mistakes: each due press is, with probability ``error_rate``,
    late (skipped this tick, tried again the next) or on a wrong button (any other state).

    Args:
        reaction_s: The novice's reaction delay.
        error_rate: Probability that a due press goes wrong.
        wrong_share: Of the errors, the share that are wrong buttons (the rest are late).
        seed: Seed of the mistakes.
    """

    def __init__(self, *, reaction_s: float = 0.6, error_rate: float = 0.2, wrong_share: float = 0.5, seed: int = 0,
                 protocol: ForwardLRDemonstrator | None = None) -> None:
        _check_delay(reaction_s)
        for name, p in (("error_rate", error_rate), ("wrong_share", wrong_share)):
            if isinstance(p, bool) or not isinstance(p, (int, float)) or not 0 <= p <= 1:
                raise ValueError(f"{name} must be a probability in [0, 1], got {p!r}")
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
        self.reaction_s = reaction_s
        self.error_rate = error_rate
        self.wrong_share = wrong_share
        self.seed = seed
        self.expert = ExpertDemonstrator(reaction_s=reaction_s, protocol=protocol)

    @property
    def protocol(self) -> ForwardLRDemonstrator:
        """The protocol the novice tries to follow."""
        return self.expert.protocol

    def act(self, session) -> str | None:
        want = self.expert.act(session)
        if want is None:
            return None
        rng = np.random.default_rng([self.seed, session.episode, session.tick])
        if rng.random() >= self.error_rate:
            return want
        if rng.random() >= self.wrong_share:
            return None
        others = [s for s in session.state_names if s not in (START, *FLAGS, want, session.state)]
        return str(others[int(rng.integers(len(others)))]) if others else None


def ball_size_at(distance_m: float) -> float:
    """The ball's bounding-box area in native pixels seen from ``distance_m`` (pinhole camera)."""
    side_px = 2 * FOCAL_PX * BALL_RADIUS_M / distance_m
    return side_px * side_px


class StopWhenBigDemonstrator:
    """Direct ``approach`` until the ball's bounding box reaches ``stop_size_px``, then ``stop``.

    Args:
        stop_size_px: Ball size (bounding-box area, native pixels) at which to stop.
        approach, stop: The two states' names.
        servo: Teach a monolithic automaton instead: while not stopping, direct what this
            forwardL/forwardR protocol chooses (the paper's hierarchy study, variant a).
        hysteresis: Once stopped, go on approaching only if the size falls below this share of the threshold.
        reaction_s: Reaction delay.
    """

    def __init__(self, *, stop_size_px: float, approach: str = "approach", stop: str = "stop",
                 servo: ForwardLRDemonstrator | None = None, hysteresis: float = 0.85, reaction_s: float = HUMAN_REACTION_S) -> None:
        _check_delay(reaction_s)
        if isinstance(stop_size_px, bool) or not isinstance(stop_size_px, (int, float)) or not 0 < stop_size_px < math.inf:
            raise ValueError(f"stop_size_px must be a positive number, got {stop_size_px!r}")
        self.stop_size_px = stop_size_px
        self.approach = approach
        self.stop = stop
        self.servo = servo
        self.hysteresis = hysteresis
        self.reaction_s = reaction_s

    def choose(self, current: str, features: Mapping[str, Any]) -> str:
        """The state the robot should be in."""
        size = features["ball_size"] if features["ball_visible"] else 0.0
        threshold = self.stop_size_px * (self.hysteresis if current == self.stop else 1.0)
        if size >= threshold:
            return self.stop
        return self.approach if self.servo is None else self.servo.choose(current, features)

    def act(self, session) -> str | None:
        want = self.choose(session.state, _seen(session, self.reaction_s))
        return None if want == session.state else want


class VectorDemonstrator:
    """A ``choose(current, features)`` protocol that decides from the automaton's own feature vector, now.

    For worlds that step by discrete moves (a grid), where a reaction delay is no part of the
    task, and for parameterised features, which only the automaton's vector holds (bound to its
    targets: ``facing(target=$target)``).
    """

    def __init__(self, protocol) -> None:
        self.protocol = protocol

    def act(self, session) -> str | None:
        want = self.protocol.choose(session.state, session.automaton.observe(session.world))
        return None if want == session.state else want
