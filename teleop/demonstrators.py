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
* :class:`SimulatedNovice` is a person with a :class:`SkillProfile`: a reaction-time distribution,
  late and wrong presses, overshooting turns and a protocol variant (the novices study).
* The hierarchy's stop teacher is the world's own (its camera says how big the ball looks from
  where to stop): ``hfa.registry.demonstrator(world_id, "stop_when_big")``, seen through a
  reaction delay as ``ExpertDemonstrator(protocol=...)``, or by the person themself,
  :meth:`SimulatedNovice.deciding_by` (mistakes and all).
"""

from __future__ import annotations

import math
import dataclasses
from dataclasses import dataclass
from typing import Any, Collection, Mapping, Protocol

import numpy as np

from hfa.automaton import FLAGS, START
from hfa.demonstrators import CENTRE_PX, ForwardLRDemonstrator

HUMAN_REACTION_S = 0.3
"""Simple visual reaction time of a person pressing a button."""


class Demonstrator(Protocol):
    """Chooses the directive for the session's current tick, or None to let things be."""

    def act(self, session) -> str | None:
        """The state to direct now, or None."""


def _seen(session, reaction_s: float) -> dict[str, Any]:
    return session.observation(max(0, round(reaction_s / session.tick_s)))


def _waits(session, patient: bool | Collection[str], want: str, reaction_s: float) -> bool:
    """Whether a ``patient`` teacher (see :class:`ExpertDemonstrator`) holds back the press of ``want``:
    the view it decided from, ``reaction_s`` old, is not newer than its last press."""
    waits = patient is True or bool({want, session.state} & set(patient or ()))
    return waits and session.tick - round(reaction_s / session.tick_s) <= session.last_directive_tick


def _check_delay(reaction_s: float) -> None:
    if isinstance(reaction_s, bool) or not isinstance(reaction_s, (int, float)) or not 0 <= reaction_s <= 5:
        raise ValueError(f"reaction_s must be a number of seconds in [0, 5], got {reaction_s!r}")


class ExpertDemonstrator:
    """A ``choose(current, features)`` protocol, by default the forwardL/forwardR one, seen through a reaction delay.

    Args:
        reaction_s: How old the features are that the decision is made from.
        protocol: The protocol (default: :class:`ForwardLRDemonstrator` with its defaults).
        patient: Press only on what was seen after the last press, as a person who waits to see a press
            take effect: no press undoes the previous one because of a view older than it, so a noisy
            feature near a threshold is not answered with a press every tick. True: every press; a set
            of state names: presses into or out of those states only (the monolithic stop teacher is
            patient about ``stop``, as the hierarchy's stop teacher, and hasty about servoing, as its person).
    """

    def __init__(self, *, reaction_s: float = HUMAN_REACTION_S, protocol=None, patient: bool | Collection[str] = False) -> None:
        _check_delay(reaction_s)
        self.reaction_s = reaction_s
        self.protocol = protocol if protocol is not None else ForwardLRDemonstrator()
        self.patient = patient

    def act(self, session) -> str | None:
        want = self.protocol.choose(session.state, _seen(session, self.reaction_s))
        if want == session.state or _waits(session, self.patient, want, self.reaction_s):
            return None
        return want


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
        return _err(rng, session, want, error_rate=self.error_rate, wrong_share=self.wrong_share)


def _err(rng: np.random.Generator, session, want: str, *, error_rate: float, wrong_share: float) -> str | None:
    """A due press of ``want`` as a person makes it: with probability ``error_rate`` it goes wrong,
    and of those errors the share ``wrong_share`` hits another state's button; the rest come late
    (None: tried again next tick)."""
    if rng.random() >= error_rate:
        return want
    if rng.random() >= wrong_share:
        return None
    others = [s for s in session.state_names if s not in (START, *FLAGS, want, session.state)]
    return str(others[int(rng.integers(len(others)))]) if others else None


@dataclass(frozen=True)
class SkillProfile:
    """How one simulated person teaches ball servoing (the novices study's demonstrators).

    Attributes:
        name: What the study calls this person.
        reaction_median_s, reaction_sigma: Reaction time, log-normal: each tick's decision is made
            from features ``exp(N(log median, sigma))`` seconds old (0: always the median).
        late_rate: Probability that a due press comes late (skipped this tick, tried again next).
        wrong_rate: Probability that a due press hits another state's button.
        overshoot_px: A turn goes on until the ball is this far past the centre on the other
            side (0: stops as the protocol says, within ``stop_turning_within_px``).
        turn_beyond_px, stop_turning_within_px: The person's protocol
            (:class:`hfa.demonstrators.ForwardLRDemonstrator`): also turn when the visible ball
            is this far off centre; turn until it is this close.
    """

    name: str
    reaction_median_s: float = HUMAN_REACTION_S
    reaction_sigma: float = 0.0
    late_rate: float = 0.0
    wrong_rate: float = 0.0
    overshoot_px: float = 0.0
    turn_beyond_px: float = math.inf
    stop_turning_within_px: float = 60.0

    def __post_init__(self) -> None:
        _check_delay(self.reaction_median_s)
        for name in ("late_rate", "wrong_rate"):
            p = getattr(self, name)
            if isinstance(p, bool) or not isinstance(p, (int, float)) or not 0 <= p <= 1:
                raise ValueError(f"profile {self.name!r}: {name} must be a probability in [0, 1], got {p!r}")
        if self.late_rate + self.wrong_rate > 1:
            raise ValueError(f"profile {self.name!r}: late_rate + wrong_rate must be at most 1")
        for name in ("reaction_sigma", "overshoot_px", "stop_turning_within_px"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 <= v < math.inf:
                raise ValueError(f"profile {self.name!r}: {name} must be a finite non-negative number, got {v!r}")
        if not self.turn_beyond_px > 0:
            raise ValueError(f"profile {self.name!r}: turn_beyond_px must be positive, got {self.turn_beyond_px!r}")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (``turn_beyond_px`` None for never)."""
        out = dataclasses.asdict(self)
        out["turn_beyond_px"] = None if self.turn_beyond_px == math.inf else self.turn_beyond_px
        return out


class SimulatedNovice:
    """A person with a :class:`SkillProfile`: a drawn reaction time, late and wrong presses, and
    turns that overshoot. Its randomness is drawn from its seed, the episode and the tick, so a
    resumed session meets the same person.

    Args:
        profile: The person's skills.
        seed: Seed of the reaction times and mistakes.
        rule: Decide by this ``choose(current, features)`` protocol instead of the servo protocol
            (see :meth:`deciding_by`).
        patient: As for :class:`ExpertDemonstrator`, judged on the view of each drawn reaction time.
    """

    def __init__(self, profile: SkillProfile, *, seed: int = 0, rule=None, patient: bool | Collection[str] = False) -> None:
        if not isinstance(profile, SkillProfile):
            raise TypeError(f"profile must be a SkillProfile, got {type(profile).__name__}")
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
        self.profile = profile
        self.seed = seed
        self.protocol = ForwardLRDemonstrator(turn_beyond_px=profile.turn_beyond_px,
                                              stop_turning_within_px=profile.stop_turning_within_px)
        self.rule = rule
        self.patient = patient

    def deciding_by(self, rule, *, patient: bool | Collection[str] = False) -> SimulatedNovice:
        """This person (the same profile and seed: reaction times, late and wrong presses) deciding by
        ``rule``, e.g. the stop rule over ``self`` as its servo, which keeps the overshooting turns:
        the same person teaching a hierarchy's top level or a monolithic automaton."""
        return SimulatedNovice(self.profile, seed=self.seed, rule=rule, patient=patient)

    @property
    def reaction_s(self) -> float:
        """The median reaction time (what a recipe's second-phase teacher is given)."""
        return self.profile.reaction_median_s

    def choose(self, current: str, features: Mapping[str, Any]) -> str:
        """The state this person wants, from what they saw (the rule, or the protocol with overshooting turns)."""
        if self.rule is not None:
            return self.rule.choose(current, features)
        overshoot = self.profile.overshoot_px
        if overshoot > 0 and current in ("left", "right") and features["ball_visible"]:
            offset = features["ball_x"] - CENTRE_PX
            past = offset if current == "left" else -offset  # turning left moves the ball right in the frame
            return current if past < overshoot else "forward" + ("L" if offset < 0 else "R")
        return self.protocol.choose(current, features)

    def reaction_time(self, rng: np.random.Generator) -> float:
        """One drawn reaction time (seconds, at most 5)."""
        prof = self.profile
        return min(prof.reaction_median_s * (math.exp(prof.reaction_sigma * float(rng.standard_normal())) if prof.reaction_sigma else 1.0), 5.0)

    def act(self, session) -> str | None:
        rng = np.random.default_rng([self.seed, session.episode, session.tick])
        prof = self.profile
        reaction_s = self.reaction_time(rng)
        want = self.choose(session.state, _seen(session, reaction_s))
        if want == session.state or _waits(session, self.patient, want, reaction_s):
            return None
        errors = prof.late_rate + prof.wrong_rate
        return _err(rng, session, want, error_rate=errors, wrong_share=prof.wrong_rate / errors if errors else 0.0)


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
