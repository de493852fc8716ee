"""The reinforcement programs of Ch. 6 (§6.4): the basic trainer, the rigid RP and the flexible RP.

The target behaviour is {αβ}*: α = approach A, β = approach B (L611). A trainer never reads the
agent's state word (L624): it sees the *phase* the agent appears to be in (:func:`seen_phase`),
from its move (which object it approaches) or, when the agent talks to it, from its colour
(L692). A move that approaches both objects is ambiguous (Fig. 6.4): the trainer takes it to be
the phase it expects. A move that approaches neither shows no phase.

- :class:`RigidRP` (L631): the trainer's phase changes at each transition signal, and
  R(t) compares the trainer's and the agent's phases at t (Table 6.2). With external signals the
  agent sees this as incoherent (Table 6.3, :func:`rigid_table`, :func:`agent_view`); with result-
  based signals and the reinforcement sensor it is coherent (Tables 6.4, 6.5, L668).
  :func:`book_tables` prints them (``hfa shaping run ch6-exp1``, ``ch6-exp4`` to ``ch6-exp6``).
- :class:`FlexibleRP` (L662-L666): after an error the trainer adapts to the agent: an agent that
  does not change behaviour at a signal is punished and the previous phase restored; one that
  changes behaviour without a signal is punished and the trainer changes phase.

Reward +10, punishment -15 (L465).
"""

from __future__ import annotations

from typing import Any

from shaping.forgetful import SIGNAL_RADIUS_PX, Scene, other
from shaping.trainers import ReinforcementProgram
from shaping.worlds import Move

PHASES = ("A", "B")
"""α and β by the object approached; state word 0 is α (L616)."""
COLOURS = {"A": 0, "B": 1}
"""The colour the basic sessions teach for each phase: α white (0), β black (1) (notes §2.9)."""
BOTH = "both"
_EPS_PX = 1e-9


def approaches(move: Move, target: str) -> bool:
    """The move is α (target A) or β (B) behaviour: it brings the agent nearer ``target``, judged
    in the ideal kinematics (L474), or keeps it inside the target's signal area (the object is
    reached; circling there while no signal comes is still approaching it)."""
    before: Scene = move.before
    after: Scene = move.ideal
    return (after.distance(target) < before.distance(target) - _EPS_PX
            or (before.distance(target) < SIGNAL_RADIUS_PX and after.distance(target) < SIGNAL_RADIUS_PX))


def seen_phase(move: Move, colour: int | None = None) -> str | None:
    """The phase an observer sees: from the colour when given, else ``"A"``/``"B"`` for the object
    the move approaches, :data:`BOTH` when it approaches both, None when neither."""
    if colour is not None:
        return PHASES[colour]
    a, b = approaches(move, "A"), approaches(move, "B")
    return BOTH if a and b else "A" if a else "B" if b else None


class BasicTrainer(ReinforcementProgram):
    """The basic sessions' trainer: reward a move that approaches the module's object (and,
    with communication, shows that object's colour)."""

    def correct_for(self, target: str, move: Move, colour: int | None = None, *, communication: bool = False) -> bool:
        return approaches(move, target) and (not communication or colour == COLOURS[target])


class RigidRP(ReinforcementProgram):
    """RP_rig (L631): start in phase α, change phase at every transition signal, reward iff the
    agent is seen in the trainer's phase (Table 6.2).

    Args:
        communication: Read the agent's phase from its colour (Exp. 5) instead of its move.

    Attributes:
        phase: The trainer's current phase.
    """

    def __init__(self, *, reward: float = 10.0, punishment: float = -15.0, communication: bool = False) -> None:
        super().__init__(reward=reward, punishment=punishment)
        if not isinstance(communication, bool):
            raise ValueError(f"{type(self).__name__}: communication={communication!r} must be True or False")
        self.communication = communication
        self.reset()

    def reset(self, phase: str = "A") -> None:
        """A new session starts in ``phase`` (α, L631)."""
        if phase not in PHASES:
            raise ValueError(f"{type(self).__name__}.reset: phase={phase!r} must be one of {PHASES}")
        self.phase = phase
        self.last_seen: str | None = None

    @staticmethod
    def next_phase(phase: str, signal: bool) -> str:
        """The trainer's phase at t from its phase at t-1 and the signal at t-1 (Table 6.1)."""
        return other(phase) if signal else phase

    @staticmethod
    def agrees(trainer_phase: str, agent_phase: str | None) -> bool:
        """Table 6.2: + iff the trainer's and the agent's phases at t are the same."""
        return agent_phase == trainer_phase

    def _seen(self, move: Move, colour: int | None) -> str | None:
        seen = seen_phase(move, colour if self.communication else None)
        return self.phase if seen == BOTH else seen

    def judge_cycle(self, signal: bool, move: Move, colour: int | None = None) -> bool:
        """Judge the move at t given the signal at t-1 (the transition bit the agent read)."""
        self.phase = self.next_phase(self.phase, signal)
        seen = self._seen(move, colour)
        if seen is not None:
            self.last_seen = seen
        return self.agrees(self.phase, seen)


class FlexibleRP(RigidRP):
    """RP_flex (L662-L666): the trainer adapts its phase to the agent after an error (Exp. 1-3)."""

    def judge_cycle(self, signal: bool, move: Move, colour: int | None = None) -> bool:
        self.phase = self.next_phase(self.phase, signal)
        seen = self._seen(move, colour)
        changed = seen is not None and self.last_seen is not None and seen != self.last_seen
        if signal and not changed:  # kept its behaviour at a signal: punish, restore the previous phase
            correct, self.phase = False, other(self.phase)
        elif not signal and changed:  # changed behaviour without a signal: punish, follow it
            correct, self.phase = False, seen
        else:
            correct = self.agrees(self.phase, seen)
        if seen is not None:
            self.last_seen = seen
        return correct


def rigid_table(*, reinforcement_sensor: bool = False) -> list[dict[str, Any]]:
    """Table 6.1 (or 6.4 with the sensor) from :class:`RigidRP`'s own rules, in the book's order.

    Each row: the trainer's and the agent's phases at t-1, the signal at t-1, both phases at t,
    the sign of R(t) and, with the sensor, the sign of R(t-1) under the same rule (1: reward).
    """
    rows = []
    for trainer_before in PHASES:
        for agent_before in PHASES:
            for signal in (False, True):
                for agent_now in PHASES:
                    trainer_now = RigidRP.next_phase(trainer_before, signal)
                    row = {"trainer_before": trainer_before, "agent_before": agent_before, "signal": signal,
                           "trainer_now": trainer_now, "agent_now": agent_now,
                           "reward": RigidRP.agrees(trainer_now, agent_now)}
                    if reinforcement_sensor:
                        row["sensor"] = int(RigidRP.agrees(trainer_before, agent_before))
                    rows.append(row)
    return rows


def agent_view(rows: list[dict[str, Any]]) -> list[tuple]:
    """Table 6.3 / 6.5: the rows as the agent sees them, ``(agent t-1, [sensor,] signal, agent t, R)``."""
    return [(r["agent_before"], *(() if "sensor" not in r else (r["sensor"],)), r["signal"], r["agent_now"], r["reward"])
            for r in rows]


_SHOWN = {"signal": lambda v: "ON" if v else "OFF", "reward": lambda v: "+" if v else "−", "sensor": int,
          **{k: {"A": "α", "B": "β"}.get for k in ("trainer_before", "agent_before", "trainer_now", "agent_now")}}
"""How a cell of :func:`rigid_table` is printed: the book's α, β, ON, OFF, + and −."""


def _cells(row: dict[str, Any], *keys: str) -> list[Any]:
    return [_SHOWN[k](row[k]) for k in keys]


def book_tables(*, reinforcement_sensor: bool = False) -> dict[str, dict[str, Any]]:
    """Tables 6.1-6.3 (or, with the sensor, 6.4-6.5) as printed tables: ``{"title", "headers",
    "rows", "notes"}`` by table number, built from :func:`rigid_table`, so they show what
    :class:`RigidRP` does. The agent's view marks each rule with the rules that see the same
    situation and get the opposite sign (L631); with the sensor there are none, and the
    error-recovery rules are marked (L673)."""
    rows = rigid_table(reinforcement_sensor=reinforcement_sensor)
    view = agent_view(rows)
    clash = [", ".join(str(j + 1) for j, other_row in enumerate(view) if other_row[:-1] == seen[:-1] and other_row[-1] != seen[-1]) or "–"
             for seen in view]
    agent_keys = ("agent_before", *(("sensor",) if reinforcement_sensor else ()), "signal", "agent_now", "reward")
    agent_headers = ["rule", "agent t−1", *(["sensor"] if reinforcement_sensor else []), "signal t−1", "agent t", "R(t)",
                     "same situation, opposite sign"]
    agent_rows = [[i + 1, *_cells(r, *agent_keys), clash[i]] for i, r in enumerate(rows)]
    coherence = (f"{len(incoherent(view))} of the {len({v[:-1] for v in view})} situations the agent can see get both signs"
                 + (" (L668)." if reinforcement_sensor else " (L631): it cannot learn a policy from them (L662)."))
    if reinforcement_sensor:
        return {
            "6.4": {"title": "Table 6.4: rigid RP with the reinforcement sensor, the sign of R(t−1) (L668)",
                    "headers": ["rule", "trainer t−1", "agent t−1", "sensor", "signal t−1", "trainer t", "agent t", "R(t)",
                                "error recovery (L673)"],
                    "rows": [[i + 1, *_cells(r, "trainer_before", "agent_before", "sensor", "signal", "trainer_now", "agent_now", "reward"),
                              "yes" if r["sensor"] == 0 and r["reward"] else ""] for i, r in enumerate(rows)],
                    "notes": "From RigidRP's rules (shaping/phase_trainers.py); sensor 1: the last action was rewarded."},
            "6.5": {"title": "Table 6.5: what the agent sees with the reinforcement sensor, coherent", "headers": agent_headers,
                    "rows": agent_rows, "notes": coherence},
        }
    simple = dict.fromkeys(tuple(_cells(r, "trainer_now", "agent_now", "reward")) for r in rows)
    return {
        "6.1": {"title": "Table 6.1: rigid RP, the trainer's strategy at time t (L631)",
                "headers": ["rule", "trainer t−1", "agent t−1", "signal t−1", "trainer t", "agent t", "R(t)"],
                "rows": [[i + 1, *_cells(r, "trainer_before", "agent_before", "signal", "trainer_now", "agent_now", "reward")]
                         for i, r in enumerate(rows)],
                "notes": "From RigidRP's rules (shaping/phase_trainers.py): the trainer's phase flips at a signal."},
        "6.2": {"title": "Table 6.2: the same, simplified: R(t) compares the two phases at t",
                "headers": ["trainer t", "agent t", "R(t)"], "rows": [list(r) for r in simple], "notes": ""},
        "6.3": {"title": "Table 6.3: the rigid RP seen by the agent, incoherent", "headers": agent_headers, "rows": agent_rows,
                "notes": coherence},
    }


def incoherent(view: list[tuple]) -> list[tuple]:
    """Agent-visible situations (all but R) that the trainer both rewards and punishes (L631)."""
    signs: dict[tuple, set] = {}
    for *situation, reward in view:
        signs.setdefault(tuple(situation), set()).add(reward)
    return sorted(s for s, r in signs.items() if len(r) == 2)
