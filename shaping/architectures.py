"""Architectures of behavioural modules (Ch. 3.2-3.3, Ch. 4.3-4.4), wired from a JSON-ready description.

Every module is one :class:`~shaping.ClassifierSystem`. A *basic* module reads sensor fields and
proposes a motor command; a *switch* reads one upward bit string from each module it selects
among and picks one, whose command goes to the motors (suppression, L179, L361). The bits a module
sends upward are part of its action, so their meaning is learned, not designed (L205, L361).

A description is a dict::

    {"modules": [
        {"name": "chase", "inputs": [["light_position", "light_far"]], "upward_bits": 1},
        {"name": "escape", "inputs": [["lair_position", "lair_far", "predator_heard"]], "upward_bits": 1},
        {"name": "switch", "selects": ["chase", "escape"]}]}

``inputs`` lists the messages a basic module gets each cycle, each a list of sensor fields. One
message is the monolithic architecture (Fig. 3.1a); several give the monolithic architecture with
distributed input (Fig. 3.1b), each message tagged with a source number after the 2 tag bits so
the sensor it comes from can be identified (L174); a source that senses nothing sends no message.
Optional keys: ``behaviour`` (the trainer's behaviour a basic module implements; default its
name), ``n_classifiers`` and ``frozen``.
A switch picks child ``code % len(selects)``; with 3 children and 2 bits, code 3 picks the first.

Where the upward bits come from is the architecture's ``upward`` option. ``"action"`` (the
default): they are the tail of the module's action, so one classifier proposes the command and
the bits, and the two are credited together. ``"separate"``: each module with upward bits has a
second, small classifier system reading the same input whose actions are the upward bits only, so
the bits are "a one-bit message to the switch" sent "besides the message directed to motors if
that is the case" (L351, L361) by classifiers of their own, which can be credited apart from the command.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from shaping.errors import Error
from shaping.messages import ENVIRONMENT_TAG, encode_message
from shaping.system import ClassifierSystem

TAG_BITS = 2
_BASIC_KEYS = {"name", "inputs", "upward_bits", "behaviour", "n_classifiers", "frozen"}
_SWITCH_KEYS = {"name", "selects", "upward_bits", "n_classifiers", "frozen"}


class DescriptionError(Error, ValueError):
    """An architecture description is malformed; the message names the module and the field."""


@dataclass(frozen=True)
class Decision:
    """What an architecture did in one cycle.

    Attributes:
        command: The motor command executed (None: no effector message, the mouse stands still).
        chain: Modules from the top switch down to the basic module whose command was executed.
        actions: Each module's full action (command or selection, then upward bits), None if it
            had no effector message.
        selected: For each switch, the module it selected (on the chain or not).
        upward: The upward bits each module sent (0 when it sent none).
    """

    command: int | None
    chain: tuple[str, ...]
    actions: Mapping[str, int | None]
    selected: Mapping[str, str]
    upward: Mapping[str, int]


class StimulusResponseLCS(ClassifierSystem):
    """A module that answers its input only: no classifier posts to the internal message list.

    The book's switch-architecture rules (L846 note 5: Chase 15, Escape 18, switch 6 bits, i.e.
    k = 5, 6 and 2) have actions that are a motor command and an upward bit, or a selection, with
    no room for a tag, so they cannot post internal messages; and an S-R task needs none (L290).
    Random classifiers are all effector classifiers (``effector_fraction=1.0``), but crossover
    and mutation of the action's tag bits still make internal ones, whose messages — posted as
    they are, tag ``00`` included — would be matched next cycle as if they were sensor or upward
    bits. Here such classifiers match but never post (the auction has no places).
    """

    posts_internal = False


def _bits_for(n: int) -> int:
    return max(1, math.ceil(math.log2(n))) if n > 1 else 0


class Architecture:
    """A built architecture: modules, their wiring and levels, and which modules are frozen.

    Args:
        description: The JSON-ready description (module docstring); it is validated here.
        sensors: Width in bits of every sensor field the world offers (``world.sensor_widths``).
        motor_bits: Width of a motor command (4 for two motors, 2 in Find Hidden).
        n_classifiers: Default population of a module without ``n_classifiers``.
        lcs_params: Further :class:`ClassifierSystem` parameters for every module.
        stimulus_response: Build every module as a :class:`StimulusResponseLCS` (no internal
            messages), as the book's Ch. 4 architectures are.
        upward: ``"action"`` (upward bits are the tail of a module's action) or ``"separate"``
            (posted by classifiers of their own, ``upward_modules``; module docstring).
            Non-canonical: the book does not say which (L351, L361).
        n_upward_classifiers: With ``upward="separate"``, the population of a module's upward
            classifiers, taken from the module's own: a module of n rules keeps n minus this many
            for its command, so every architecture keeps the same number of rules.
        random_state: Seed of the modules' generators (each module gets its own stream).

    Raises:
        DescriptionError: On an unknown field, module or key, a module selected twice, a switch
            child without upward bits, a child that sends as many bits upward as it receives (the
            book's information-compression requirement, L190), or a module the top switch does
            not reach.
    """

    def __init__(self, description: Mapping[str, Any], *, sensors: Mapping[str, int], motor_bits: int,
                 n_classifiers: int = 300, lcs_params: Mapping[str, Any] | None = None,
                 stimulus_response: bool = False, upward: str = "action", n_upward_classifiers: int = 20,
                 random_state: int | None = None) -> None:
        self.description = copy.deepcopy(dict(description))
        self.sensors = dict(sensors)
        self.motor_bits = motor_bits
        self.stimulus_response = stimulus_response
        if upward not in ("action", "separate"):
            raise DescriptionError(f"architecture: upward={upward!r} must be 'action' or 'separate'")
        self.upward = upward
        self.n_upward_classifiers = n_upward_classifiers
        specs = self._check(self.description)
        self.specs = specs
        self.parent = {child: name for name, s in specs.items() for child in s.get("selects", ())}
        roots = [n for n in specs if n not in self.parent]
        self.root = roots[0]
        self.levels = {}
        for name in self._postorder(self.root):
            children = specs[name].get("selects", ())
            self.levels[name] = 1 + max((self.levels[c] for c in children), default=0)
        self.order = tuple(sorted(specs, key=lambda n: self.levels[n]))
        """Modules in the order they act each cycle: level 1 first, the top switch last."""
        seeds = np.random.SeedSequence(random_state).spawn(len(specs))
        self.modules: dict[str, ClassifierSystem] = {}
        self.upward_modules: dict[str, ClassifierSystem] = {}
        """With ``upward="separate"``: the classifiers that post each module's upward bits."""
        self.frozen: set[str] = set()
        for (name, spec), seed in zip(specs.items(), seeds):
            n = spec.get("n_classifiers", n_classifiers)
            separate = upward == "separate" and spec.get("upward_bits", 0) > 0
            if separate and not (isinstance(n_upward_classifiers, int) and 2 <= n_upward_classifiers <= n - 2):
                raise DescriptionError(f"module {name!r}: n_upward_classifiers={n_upward_classifiers!r} must be an "
                                       f"integer in 2..{n - 2} (the module has {n} classifiers)")
            first, up = self.output_bits(name)
            k = max(TAG_BITS + sum(self._input_layout(spec)), TAG_BITS + first + (0 if separate else up))
            if separate:
                self.modules[name] = self._build(k, first, n - n_upward_classifiers, lcs_params, seed)
                self.upward_modules[name] = self._build(k, up, n_upward_classifiers, lcs_params, seed.spawn(1)[0])
            else:
                self.modules[name] = self._build(k, first + up, n, lcs_params, seed)
            if spec.get("frozen", False):
                self.frozen.add(name)
        self._acted: tuple[str, ...] = ()

    # ------------------------------------------------------------------ structure

    def _check(self, description: Mapping[str, Any]) -> dict[str, dict]:
        modules = description.get("modules")
        if not isinstance(modules, list) or not modules:
            raise DescriptionError("architecture: 'modules' must be a non-empty list")
        unknown = set(description) - {"modules", "name"}
        if unknown:
            raise DescriptionError(f"architecture: unknown keys {sorted(unknown)}")
        specs: dict[str, dict] = {}
        for i, spec in enumerate(modules):
            where = f"modules[{i}]"
            if not isinstance(spec, Mapping) or not isinstance(spec.get("name"), str) or not spec["name"]:
                raise DescriptionError(f"{where}: each module needs a non-empty string 'name'")
            name = spec["name"]
            where = f"module {name!r}"
            if name in specs:
                raise DescriptionError(f"{where}: the name is used twice")
            if ("inputs" in spec) == ("selects" in spec):
                raise DescriptionError(f"{where}: give exactly one of 'inputs' (basic module) or 'selects' (switch)")
            extra = set(spec) - (_BASIC_KEYS if "inputs" in spec else _SWITCH_KEYS)
            if extra:
                raise DescriptionError(f"{where}: unknown keys {sorted(extra)}")
            upward = spec.get("upward_bits", 0)
            if not isinstance(upward, int) or isinstance(upward, bool) or not 0 <= upward <= 4:
                raise DescriptionError(f"{where}: upward_bits={upward!r} must be an integer 0..4")
            if "inputs" in spec:
                groups = spec["inputs"]
                if not isinstance(groups, list) or not groups or not all(isinstance(g, list) and g for g in groups):
                    raise DescriptionError(f"{where}: 'inputs' must be a non-empty list of non-empty lists of sensor fields")
                for field in (f for g in groups for f in g):
                    if field not in self.sensors:
                        raise DescriptionError(f"{where}: unknown sensor field {field!r}; the world has {list(self.sensors)}")
            else:
                children = spec["selects"]
                if not isinstance(children, list) or len(children) < 2 or len(set(children)) != len(children):
                    raise DescriptionError(f"{where}: 'selects' must list two or more distinct modules")
            specs[name] = dict(spec)
        for name, spec in specs.items():
            for child in spec.get("selects", ()):
                if child not in specs:
                    raise DescriptionError(f"module {name!r}: selects unknown module {child!r}")
        for name, spec in specs.items():
            for child in spec.get("selects", ()):
                if not specs[child].get("upward_bits", 0):
                    raise DescriptionError(f"module {child!r}: selected by {name!r}, so it needs upward_bits >= 1")
        parents: dict[str, str] = {}
        for name, spec in specs.items():
            for child in spec.get("selects", ()):
                if child in parents:
                    raise DescriptionError(f"module {child!r}: selected by both {parents[child]!r} and {name!r}")
                parents[child] = name
        for name, parent in parents.items():
            spec = specs[name]
            up = spec.get("upward_bits", 0)
            received = (sum(self.sensors[f] for g in spec["inputs"] for f in g) if "inputs" in spec
                        else sum(specs[c].get("upward_bits", 0) for c in spec["selects"]))
            if up >= received:
                raise DescriptionError(f"module {name!r}: sends {up} upward bits to {parent!r} from {received} input bits; "
                                       "a lower module must send fewer bits than it receives (information compression, "
                                       "L190, L211)")
        roots = [n for n in specs if n not in parents]
        if len(roots) != 1:
            raise DescriptionError(f"architecture: exactly one top module is needed, found {roots or 'none (a cycle)'}")
        reached = set(self._postorder(roots[0], specs))
        if reached != set(specs):
            raise DescriptionError(f"architecture: modules {sorted(set(specs) - reached)} are not reached from {roots[0]!r}")
        if specs[roots[0]].get("upward_bits", 0):
            raise DescriptionError(f"module {roots[0]!r}: the top module sends no upward bits")
        return specs

    def _postorder(self, name: str, specs: Mapping[str, dict] | None = None) -> list[str]:
        specs = specs or self.specs
        out: list[str] = []
        stack, seen = [(name, False)], set()
        while stack:
            node, done = stack.pop()
            if done:
                out.append(node)
                continue
            if node in seen:
                continue
            seen.add(node)
            stack.append((node, True))
            stack.extend((c, False) for c in specs[node].get("selects", ()))
        return out

    def is_switch(self, name: str) -> bool:
        return "selects" in self.specs[name]

    @property
    def basic(self) -> tuple[str, ...]:
        return tuple(n for n in self.order if not self.is_switch(n))

    @property
    def switches(self) -> tuple[str, ...]:
        return tuple(n for n in self.order if self.is_switch(n))

    def behaviour(self, name: str) -> str:
        """The trainer behaviour a basic module implements."""
        return self.specs[name].get("behaviour", name)

    def behaviours_under(self, name: str) -> tuple[str, ...]:
        """The behaviours of the basic modules below ``name`` (itself if basic)."""
        return tuple(self.behaviour(n) for n in self._postorder(name) if not self.is_switch(n))

    def _input_layout(self, spec: Mapping[str, Any]) -> tuple[int, int]:
        """(source-id bits, longest payload) of a basic module's input messages."""
        if "inputs" in spec:
            groups = spec["inputs"]
            return _bits_for(len(groups)), max(sum(self.sensors[f] for f in g) for g in groups)
        return 0, sum(self.specs[c].get("upward_bits", 0) for c in spec["selects"])

    def output_bits(self, name: str) -> tuple[int, int]:
        """(command or selection bits, upward bits) of a module's action."""
        spec = self.specs[name]
        first = self.motor_bits if "inputs" in spec else _bits_for(len(spec["selects"]))
        return first, spec.get("upward_bits", 0)

    def _build(self, k: int, effector_length: int, n: int, lcs_params: Mapping[str, Any] | None,
               seed: np.random.SeedSequence) -> ClassifierSystem:
        params = dict(lcs_params or {})
        params.setdefault("ga_n_replaced", max(1, n // 10))  # m = 10% of |CS| whatever the module's size
        params.update(message_length=k, tag_length=TAG_BITS, effector_length=effector_length, n_classifiers=n,
                      random_state=np.random.default_rng(seed))
        return (StimulusResponseLCS if self.stimulus_response else ClassifierSystem)(**params).reset()

    def to_dict(self) -> dict[str, Any]:
        """The description, with the current frozen set (JSON-ready)."""
        out = copy.deepcopy(self.description)
        for spec in out["modules"]:
            spec["frozen"] = spec["name"] in self.frozen
        return out

    # ------------------------------------------------------------------ freezing

    def freeze(self, *names: str) -> None:
        """Freeze modules (L207): they keep performing but learn nothing."""
        self._known(names)
        self.frozen.update(names)

    def unfreeze(self, *names: str) -> None:
        self._known(names)
        self.frozen.difference_update(names)

    def _known(self, names: Sequence[str]) -> None:
        for n in names:
            if n not in self.specs:
                raise DescriptionError(f"architecture: no module {n!r}; modules are {list(self.specs)}")

    # ------------------------------------------------------------------ one cycle

    def messages(self, name: str, sensors: Mapping[str, int]) -> list[int]:
        """The tagged environment messages of basic module ``name`` for these sensor values.

        With distributed input a source whose fields are all 0 (nothing seen) posts no message,
        so there are "up to" one message per source each cycle (L398); one is kept if all are 0.
        """
        spec = self.specs[name]
        k = self.modules[name].message_length
        source_bits, _ = self._input_layout(spec)
        out, silent = [], []
        for source, group in enumerate(spec["inputs"]):
            payload, width = source if source_bits else 0, source_bits
            for field in group:
                payload, width = (payload << self.sensors[field]) | int(sensors[field]), width + self.sensors[field]
            message = encode_message(ENVIRONMENT_TAG, payload, payload_length=width, message_length=k, tag_length=TAG_BITS)
            (out if any(sensors[f] for f in group) else silent).append(message)
        return out or silent[:1]

    def split(self, name: str, action: int | None) -> tuple[int | None, int]:
        """(command or selection, upward bits) of a module's action; None acts as upward bits 0."""
        if action is None:
            return None, 0
        _, upward = self.output_bits(name)
        return action >> upward, action & ((1 << upward) - 1)

    def act_alone(self, name: str, sensors: Mapping[str, int]) -> Decision:
        """Let one basic module act on its own (training it apart, L207): the chain is the module."""
        if self.is_switch(name):
            raise DescriptionError(f"act_alone: {name!r} is a switch; only basic modules act alone")
        self._acted = (name,)
        action, upward = self._act_module(name, self.messages(name, sensors))
        return Decision(self.split(name, action)[0], (name,), {name: action}, {}, {name: upward})

    def _act_module(self, name: str, messages: list[int]) -> tuple[int | None, int]:
        """One module acts: (its full action, command or selection then upward bits; the upward bits)."""
        learning = name not in self.frozen
        action = self.modules[name].act(messages, learning=learning)
        self._cover_if_stuck(name, self.modules[name])
        if name not in self.upward_modules:
            return action, self.split(name, action)[1]
        upward = self.upward_modules[name].act(messages, learning=learning)
        self._cover_if_stuck(name, self.upward_modules[name])
        upward = upward or 0
        return (None if action is None else (action << self.output_bits(name)[1]) | upward), upward

    def _cover_if_stuck(self, name: str, lcs: ClassifierSystem) -> None:
        """Call the cover detector (L95) for a learning module whose match set has no effector
        classifier of positive strength: its rules for this situation are all punished below zero
        (a mouse pinned in a corner, say), and roulette among them would never try anything new."""
        effector = lcs.match_set_.effector
        if name not in self.frozen and (effector.size == 0 or lcs.strength_[effector].max() <= 0.0):
            lcs.cover_detector(lcs.match_set_)

    def act(self, sensors: Mapping[str, int]) -> Decision:
        """Every module acts, bottom up; the switches' choices decide whose command is executed."""
        actions: dict[str, int | None] = {}
        upward: dict[str, int] = {}
        for name in self.order:
            spec = self.specs[name]
            if "inputs" in spec:
                messages = self.messages(name, sensors)
            else:
                bits, width = 0, 0
                for child in spec["selects"]:
                    up = self.specs[child]["upward_bits"]
                    bits, width = (bits << up) | upward[child], width + up
                messages = [encode_message(ENVIRONMENT_TAG, bits, payload_length=width,
                                           message_length=self.modules[name].message_length, tag_length=TAG_BITS)]
            actions[name], upward[name] = self._act_module(name, messages)
        self._acted = self.order
        selected = {}
        for name in self.switches:
            children = self.specs[name]["selects"]
            selected[name] = children[(self.split(name, actions[name])[0] or 0) % len(children)]
        chain, node = [self.root], self.root
        while self.is_switch(node):
            node = selected[node]
            chain.append(node)
        command, _ = self.split(node, actions[node])
        return Decision(command, tuple(chain), actions, selected, upward)

    def learn(self, reinforcement: Mapping[str, float | None], upward: Mapping[str, float | None] | None = None) -> None:
        """Close the cycle: each module that acted learns its reinforcement (frozen or absent: None).

        ``upward`` is the reinforcement of the modules' upward classifiers (``upward="separate"``);
        without it they learn their module's.
        """
        unknown = set(reinforcement) - set(self._acted)
        if unknown:
            raise DescriptionError(f"learn: modules {sorted(unknown)} did not act this cycle")
        if upward is None:
            upward = reinforcement
        elif set(upward) - (set(self._acted) & set(self.upward_modules)):
            raise DescriptionError(f"learn: modules {sorted(set(upward) - (set(self._acted) & set(self.upward_modules)))} "
                                   "have no upward classifiers or did not act this cycle")
        for name in self._acted:
            self.modules[name].learn(None if name in self.frozen else reinforcement.get(name))
            if name in self.upward_modules:
                self.upward_modules[name].learn(None if name in self.frozen else upward.get(name))
        self._acted = ()


# ---------------------------------------------------------------------- the book's architectures

def monolithic(fields: Sequence[str]) -> dict[str, Any]:
    """One LCS, one message with every field (Fig. 3.1a)."""
    return {"name": "monolithic", "modules": [{"name": "global", "inputs": [list(fields)]}]}


def distributed_input(groups: Sequence[Sequence[str]]) -> dict[str, Any]:
    """One LCS, one tagged message per sensor group (Fig. 3.1b, L174, L398)."""
    return {"name": "distributed-input", "modules": [{"name": "global", "inputs": [list(g) for g in groups]}]}


def two_level_switch(basic: Mapping[str, Sequence[str]]) -> dict[str, Any]:
    """Basic modules (name -> fields) under one switch (Fig. 4.8, L361)."""
    modules = [{"name": n, "inputs": [list(f)], "upward_bits": 1} for n, f in basic.items()]
    return {"name": "two-level-switch", "modules": modules + [{"name": "switch", "selects": list(basic)}]}


def three_level_switch(basic: Mapping[str, Sequence[str]], lower: Sequence[str], *, name: str = "three-level-switch") -> dict[str, Any]:
    """SW1 selects among ``lower``; SW2 selects between SW1 and the remaining basic module (Fig. 3.4).

    ``lower=("chase", "feed")`` is the natural architecture (SW2 lets Escape suppress SW1);
    ``lower=("chase", "escape")`` is the "unnatural" one of Fig. 4.16.
    """
    rest = [n for n in basic if n not in lower]
    if len(rest) != 1 or len(lower) != 2 or not set(lower) <= set(basic):
        raise DescriptionError(f"three_level_switch: lower={list(lower)} must name two of {list(basic)}")
    modules = [{"name": n, "inputs": [list(f)], "upward_bits": 1} for n, f in basic.items()]
    modules += [{"name": "SW1", "selects": list(lower), "upward_bits": 1}, {"name": "SW2", "selects": ["SW1", rest[0]]}]
    return {"name": name, "modules": modules}
