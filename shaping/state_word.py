"""The controller with a state word of Ch. 6 (Figure 6.2): two basic LCSs and a coordinator.

- The **sensorimotor interface** turns the world's sensor fields into messages: LCS_α reads the
  2-bit direction of A, LCS_β that of B, and the coordinator reads the state word, the transition
  bit — 1 at the rising edge of the microphone's signal, 0 otherwise — and, with the
  reinforcement sensor (Exp. 4-6, L668), whether the last action was rewarded (L616).
- Each basic LCS proposes a 4-bit motor command every cycle, plus a colour bit (0 white, 1
  black) the trainer can see when the agent talks to it (Exp. 2 and 5, L692).
- The **state word** is one bit, and its effect is hardwired: 0 executes LCS_α's command, 1
  LCS_β's (L616).
- The **coordinator** is an LCS whose two actions set the state word to 0 or 1 (L616).

Timing: the book's x(t+1) = g(s(t), x(t)), a(t) = f(s(t), x(t)) (L593, L616). In one call of
:meth:`StateWordController.act` the coordinator first writes the state word from the previous
word and the transition bit sensed since the last cycle, and the word it wrote selects the
command executed now; the move that follows is what the trainer judges, so the coordinator's
reinforcement arrives in the same cycle (Table 6.1: signal at t-1, phase at t).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from shaping.architectures import TAG_BITS, StimulusResponseLCS
from shaping.errors import ParameterError
from shaping.messages import ENVIRONMENT_TAG, encode_message
from shaping.system import ClassifierSystem

BASIC = {"alpha": "a_position", "beta": "b_position"}
"""The basic modules and the sensor field each reads (L616)."""
MOTOR_BITS = 4
MODULES = ("alpha", "beta", "coordinator")


@dataclass(frozen=True)
class Decision:
    """One cycle of the controller.

    Attributes:
        previous: The state word before this cycle.
        transition: The transition bit the coordinator read (rising edge of the signal).
        state_word: The state word written this cycle, which selected the executed module.
        executed: ``"alpha"`` or ``"beta"``.
        command: The executed motor command (None: no matching rule, the agent stands still).
        colour: The executed module's colour bit (None without communication or without a rule).
        coordinator_acted: False when the state word was forced (basic session) or the
            coordinator had no matching rule (the word is kept).
    """

    previous: int
    transition: int
    state_word: int
    executed: str
    command: int | None
    colour: int | None
    coordinator_acted: bool


class StateWordController:
    """The AutonoMouse controller of Figure 6.2.

    Args:
        n_classifiers: Rules per basic LCS (the book gives none; 100 as the Ch. 4 switch modules).
        n_coordinator_classifiers: Rules of the coordinator.
        colour: Basic modules also output the colour bit (agent-to-trainer communication, L692).
        reinforcement_sensor: The coordinator also reads whether the last action was rewarded (L668).
        lcs_params: Further :class:`~shaping.ClassifierSystem` parameters for every module.
        random_state: Seed of the modules' generators (each module gets its own stream).

    Attributes:
        modules_: The three :class:`~shaping.ClassifierSystem`\\ s by name, after :meth:`reset`.
        state_word_: The current state word.
    """

    def __init__(self, *, n_classifiers: int = 100, n_coordinator_classifiers: int = 100, colour: bool = False,
                 reinforcement_sensor: bool = False, lcs_params: Mapping[str, Any] | None = None,
                 random_state: int | None = None) -> None:
        self.n_classifiers = n_classifiers
        self.n_coordinator_classifiers = n_coordinator_classifiers
        self.colour = colour
        self.reinforcement_sensor = reinforcement_sensor
        self.lcs_params = lcs_params
        self.random_state = random_state

    def reset(self) -> "StateWordController":
        """Validate the flags, build fresh modules, state word 0 (phase α)."""
        for name in ("colour", "reinforcement_sensor"):
            if not isinstance(getattr(self, name), bool):
                raise ParameterError(f"StateWordController: {name}={getattr(self, name)!r} must be True or False")
        seeds = np.random.SeedSequence(self.random_state).spawn(len(MODULES))
        effector = MOTOR_BITS + self.colour
        self.modules_: dict[str, ClassifierSystem] = {
            name: self._module(self.n_classifiers, TAG_BITS + max(2, effector), effector, seed)
            for name, seed in zip(BASIC, seeds)}
        self.modules_["coordinator"] = self._module(self.n_coordinator_classifiers, TAG_BITS + self.coordinator_inputs,
                                                    1, seeds[2])
        self.state_word_ = 0
        self._heard = False
        self._acted: tuple[str, ...] = ()
        return self

    def restart(self) -> None:
        """State word 0: a session starts in phase α (L631)."""
        self.state_word_ = 0

    @property
    def coordinator_inputs(self) -> int:
        """Bits of the coordinator's message: state word, transition bit (, reinforcement bit)."""
        return 2 + self.reinforcement_sensor

    def _module(self, n: int, k: int, effector_length: int, seed: np.random.SeedSequence) -> ClassifierSystem:
        params = {"ga_n_replaced": max(1, n // 10), **(self.lcs_params or {})}
        params.update(n_classifiers=n, message_length=k, tag_length=TAG_BITS, effector_length=effector_length,
                      random_state=np.random.default_rng(seed))
        return StimulusResponseLCS(**params).reset()

    def _message(self, name: str, payload: int, width: int) -> int:
        k = self.modules_[name].message_length
        return encode_message(ENVIRONMENT_TAG, payload, payload_length=width, message_length=k, tag_length=TAG_BITS)

    def coordinator_message(self, state_word: int, transition: int, reinforcement_bit: int = 1) -> int:
        """The coordinator's input message ``tag | x | e (| r)``."""
        payload = (state_word << 1) | transition
        if self.reinforcement_sensor:
            payload = (payload << 1) | reinforcement_bit
        return self._message("coordinator", payload, self.coordinator_inputs)

    def act(self, sensors: Mapping[str, int], *, learning: frozenset[str] | set[str] = frozenset(),
            reinforcement_bit: int = 1, force_state: int | None = None) -> Decision:
        """One cycle: the coordinator writes the state word, which picks the command to execute.

        Args:
            sensors: The world's sensor fields (``a_position``, ``b_position``, ``microphone``).
            learning: Modules that learn this cycle (a module off the list acts frozen: no
                covering, and :meth:`learn` gives it no reinforcement).
            reinforcement_bit: The reinforcement sensor (1: last action rewarded); ignored
                without the sensor. A test session clamps it to 1 (L673).
            force_state: Set the state word instead of asking the coordinator (the basic session).
        """
        if not hasattr(self, "modules_"):
            self.reset()
        unknown = set(learning) - set(MODULES)
        if unknown:
            raise ParameterError(f"StateWordController.act: unknown modules {sorted(unknown)}; modules are {list(MODULES)}")
        heard = bool(sensors["microphone"])
        transition, self._heard = int(heard and not self._heard), heard
        previous = self.state_word_
        coordinator_acted = False
        acted = list(BASIC)
        if force_state is not None:
            if force_state not in (0, 1):
                raise ParameterError(f"StateWordController.act: force_state={force_state!r} must be 0 or 1")
            self.state_word_ = force_state
        else:
            coordinator = self.modules_["coordinator"]
            message = self.coordinator_message(previous, transition, int(bool(reinforcement_bit)))
            written = coordinator.act(message, learning="coordinator" in learning)
            self._cover_if_stuck("coordinator", learning)
            acted.append("coordinator")
            if written is not None:
                self.state_word_, coordinator_acted = int(written), True
        actions = {}
        for name, field in BASIC.items():
            actions[name] = self.modules_[name].act(self._message(name, int(sensors[field]), 2), learning=name in learning)
            self._cover_if_stuck(name, learning)
        self._acted = tuple(acted)
        executed = "beta" if self.state_word_ else "alpha"
        action = actions[executed]
        command = colour = None
        if action is not None:
            command, colour = (action >> 1, action & 1) if self.colour else (action, None)
        return Decision(previous, transition, self.state_word_, executed, command, colour, coordinator_acted)

    def _cover_if_stuck(self, name: str, learning: frozenset[str] | set[str]) -> None:
        """As :class:`~shaping.architectures.Architecture` does: a learning module whose matching
        effector rules are all punished below zero gets a new rule from the cover detector (L95)."""
        lcs = self.modules_[name]
        effector = lcs.match_set_.effector
        if name in learning and (effector.size == 0 or lcs.strength_[effector].max() <= 0.0):
            lcs.cover_detector(lcs.match_set_)

    def learn(self, reinforcement: Mapping[str, float | None]) -> None:
        """Close the cycle: each module that acted gets its reinforcement (absent: frozen cycle)."""
        unknown = set(reinforcement) - set(self._acted)
        if unknown:
            raise ParameterError(f"StateWordController.learn: modules {sorted(unknown)} did not act this cycle")
        for name in self._acted:
            self.modules_[name].learn(reinforcement.get(name))
        self._acted = ()

    def policy(self) -> dict[tuple[int, ...], int | None]:
        """The coordinator's likelier answer to each input, read from its rules (for inspection
        only: the book judges the coordinator from behaviour, L624). Conflict resolution draws a
        matching rule in proportion to its strength, so the likelier word is the one whose
        matching rules are stronger in sum (inhibition is ignored here). Keys are ``(x, e)`` or
        ``(x, e, r)``; None: no rule matches, or a tie."""
        lcs = self.modules_["coordinator"]
        shift = lcs.message_length - TAG_BITS - 1
        effector = (lcs.action_ >> (shift + 1)) == lcs.effector_tag
        word = (lcs.action_ >> shift) & 1
        out = {}
        for code in range(1 << self.coordinator_inputs):
            bits = tuple((code >> i) & 1 for i in reversed(range(self.coordinator_inputs)))
            message = self.coordinator_message(bits[0], bits[1], bits[2] if self.reinforcement_sensor else 1)
            matched = effector & ((message & lcs.care_[0]) == lcs.value_[0]) & ((message & lcs.care_[1]) == lcs.value_[1])
            weight = [float(np.maximum(lcs.strength_[matched & (word == w)], 0.0).sum()) for w in (0, 1)]
            out[bits] = None if weight[0] == weight[1] else int(weight[1] > weight[0])
        return out

    def coordinator_to_dict(self) -> dict:
        """The coordinator's rules and strengths (JSON-ready), to copy into another agent (L695)."""
        return self.modules_["coordinator"].to_dict()

    def load_coordinator(self, data: Mapping[str, Any]) -> None:
        """Replace the coordinator with rules saved by :meth:`coordinator_to_dict` (the transfer
        of Exp. 3 and 6); its random draws come from this controller's seed."""
        if not hasattr(self, "modules_"):
            self.reset()
        saved = dict(data)
        params = dict(saved.get("params", {}))
        expected = self.modules_["coordinator"].message_length
        if params.get("message_length") != expected:
            raise ParameterError(f"load_coordinator: the saved coordinator reads {params.get('message_length')}-bit "
                                 f"messages, this controller's reads {expected}")
        coordinator = ClassifierSystem.from_dict({**saved, "params": {**params, "random_state": None}})
        restored = StimulusResponseLCS(**{**coordinator.get_params(), "random_state": self.modules_["coordinator"].rng_})
        restored.reset(rules=[tuple(c[:3]) for c in coordinator.classifiers()])
        restored.strength_[:] = coordinator.strength_
        self.modules_["coordinator"] = restored
