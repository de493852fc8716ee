"""Scripted sessions: a demonstrator teaching through a session over planned episodes.

The plan is a list of :class:`Episode` s. In a training episode the demonstrator directs every
move; in a testing episode the automaton drives and the demonstrator corrects it whenever it
disagrees (each correction is followed by a refit and more testing), as the paper's demonstrators
did; it first lets the automaton make its own first move out of ``start``. The loop reads everything it needs from the session (episode, mode, tick, state), so
:func:`run` continues a session resumed from its journal exactly where the journal ends, and the
rest of the run is the one an uninterrupted process would have made.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from hfa.automaton import START
from teleop.demonstrators import Demonstrator
from teleop.session import Session
from teleop import worlds
from teleop.worlds import check_start


@dataclass(frozen=True)
class Episode:
    """One planned episode.

    Attributes:
        seed: World seed.
        start: Start pose (``teleop.worlds`` form).
        test: The automaton drives and the demonstrator only corrects.
        time_limit_s: The episode ends after this much simulated time...
        end_state: ...or, if set, once the automaton has been in this state for ``hold_s``;
            without it, when the world's ground truth says the run succeeded or failed.
        hold_s: See ``end_state``.
        bindings: What the automaton's parameters are bound to in this episode (None: as before).
        until_flag: The episode ends when the automaton raises its done or failed flag (a
            sub-behaviour such as ``go_to(target)`` taught on its own).
    """

    seed: int
    start: Any = None
    test: bool = False
    time_limit_s: float = 60.0
    end_state: str | None = None
    hold_s: float = 2.0
    bindings: dict[str, str] | None = None
    until_flag: bool = False

    def __post_init__(self) -> None:
        check_start(self.start, "episode start")
        if not self.time_limit_s > 0:
            raise ValueError(f"episode time_limit_s must be positive, got {self.time_limit_s!r}")


def episode_over(session: Session, episode: Episode) -> bool:
    """True when the episode has ended by its plan."""
    world = session.world
    if world.time_s >= episode.time_limit_s - 1e-9:
        return True
    if episode.until_flag and (session.automaton.done or session.automaton.failed):
        return True
    if episode.end_state is not None:
        held_s = (session.tick - session.state_entered_tick) * session.tick_s
        return session.state == episode.end_state and held_s >= episode.hold_s - 1e-9
    return worlds.ended(world)


def run(session: Session, demonstrator: Demonstrator, plan: list[Episode], *, save: bool = True,
        on_tick=None) -> Session:
    """Play the plan to its end; the session must have been created with ``plan[0]``'s seed and start.

    Args:
        save: Save the automaton to the session's library at the end.
        on_tick: Called with the session after every tick (progress bars, kill tests).
    """
    if not plan or plan[0].test:
        raise ValueError("a plan needs at least one episode, and the first must be a training episode")
    while True:
        if session.episode >= len(plan):
            raise ValueError(f"the session is in episode {session.episode}, beyond the plan's {len(plan)}")
        episode = plan[session.episode]
        if episode.test != (session.mode == "testing"):
            session.test() if episode.test else session.train()
            continue
        if episode_over(session, episode):
            if session.episode + 1 == len(plan):
                break
            following = plan[session.episode + 1]
            session.reset(seed=following.seed, start=following.start, bindings=following.bindings)
            continue
        fresh_start = session.state == START and session.state_entered_tick == session.tick
        if session.last_directive_tick != session.tick and not (episode.test and fresh_start):
            want = demonstrator.act(session)
            if want is not None:
                session.direct(want)
                continue
        session.step()
        if on_tick is not None:
            on_tick(session)
    if save and session.records[-1]["op"] != "save":
        session.save()
    return session
