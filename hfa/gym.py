"""Gymnasium environments as ``hfa`` worlds: the adapter :class:`GymWorld`.

A Gymnasium environment with a ``Discrete`` action space becomes a world whose atomic behaviours
are its actions (:func:`hfa.behaviors.action`, named by the user or by the environment's own
``actions`` enumeration where it has one) and whose features come from a small function the user
writes over the observation. Every value that function returns is checked against the feature
declarations, so a typo or a wrong type fails at once, naming the feature.

One tick is one environment step with the action of the running atomic behaviour; a tick with
no action running (an automaton's ``start`` state idles) only advances the clock. ``terminated``,
``truncated`` and the reward feed the ground truth (:class:`hfa.world.Truth`), which is for
judging a run only, never for features. A finished episode stays finished until the next reset.
The world is also a :class:`hfa.world.GymEnvironment`: its runs can become offline datasets.
"""

from __future__ import annotations

import enum
from typing import Any, Callable, Mapping, Sequence

from hfa.behaviors.atomic import action
from hfa.errors import FeatureError
from hfa.features import Feature
from hfa.world import EnvStep, GroundTruth, GymEnvironment, Truth, World

FeatureFunction = Callable[[Any], Mapping[str, Any]]
"""``observation -> {feature: value}``; a parameterised feature's value maps each target to a value."""


class ActionBody:
    """A body with named actions: ``perform(name)`` sets the action of the next ticks (None: none)."""

    def __init__(self, actions: Mapping[str, int]) -> None:
        self.actions = dict(actions)
        self.action: str | None = None

    def perform(self, name: str | None) -> None:
        if name is not None and name not in self.actions:
            raise ValueError(f"this body has no action {name!r}; it has {sorted(self.actions)}")
        self.action = name


def action_names(env: Any, actions: Sequence[str] | Mapping[str, int] | None) -> dict[str, int]:
    """Action name -> index: the given names (in index order, or a mapping), else the env's own ``actions`` enumeration."""
    from gymnasium.spaces import Discrete

    space = env.action_space
    if not isinstance(space, Discrete):
        raise TypeError(f"GymWorld needs a Discrete action space, got {space!r}")
    if actions is None:
        own = getattr(env.unwrapped, "actions", None)
        if not (isinstance(own, type) and issubclass(own, enum.IntEnum)):
            raise ValueError(f"{type(env.unwrapped).__name__} names no actions: give actions=[name of action 0, 1, ...]")
        actions = {a.name: int(a) for a in own}
    elif not isinstance(actions, Mapping):
        actions = {name: i for i, name in enumerate(actions)}
    out = {}
    for name, index in actions.items():
        if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index - int(space.start) < space.n:
            raise ValueError(f"action {name!r}: index {index!r} is not in the action space {space}")
        out[name] = index
    if len(set(out.values())) != len(out):
        raise ValueError(f"actions: two names for one action index in {out}")
    return out


class GymWorld(World, GroundTruth, GymEnvironment):
    """A Gymnasium environment as a world.

    Args:
        env: The environment (``Discrete`` actions).
        features: The feature declarations; parameterised ones take targets.
        feature_fn: ``observation -> {name: value}`` for every declared feature; a parameterised
            feature's value is ``{target: value}`` over every target (``{(t1, t2): value}`` with
            two parameters).
        actions: Action names in index order, or ``{name: index}`` (a subset is fine); default:
            the environment's own ``actions`` enumeration.
        targets: What parameters may be bound to.
        tick_s: Simulated seconds per step.
        success_return: A terminated episode succeeded iff its return is above this.
    """

    def __init__(self, env: Any, *, features: Sequence[Feature], feature_fn: FeatureFunction,
                 actions: Sequence[str] | Mapping[str, int] | None = None, targets: Sequence[str] = (),
                 tick_s: float = 0.1, success_return: float = 0.0) -> None:
        if not all(isinstance(f, Feature) for f in features):
            raise TypeError("features: must be Feature declarations")
        if len({f.name for f in features}) != len(features):
            raise ValueError(f"features: names repeat in {[f.name for f in features]}")
        if not callable(feature_fn):
            raise TypeError(f"feature_fn must be callable, got {feature_fn!r}")
        if not tick_s > 0:
            raise ValueError(f"tick_s must be positive, got {tick_s!r}")
        self.env = env
        self._features = tuple(features)
        self.feature_fn = feature_fn
        self._targets = tuple(targets)
        self.tick_s = float(tick_s)
        self.success_return = success_return
        self.body = ActionBody(action_names(env, actions))
        self._behaviors = ("idle", *(action(name).name for name in self.body.actions))
        self._closed = False
        self.reset(seed=0)

    @property
    def features(self) -> tuple[Feature, ...]:
        return self._features

    @property
    def targets(self) -> tuple[str, ...]:
        return self._targets

    @property
    def behaviors(self) -> tuple[str, ...]:
        return self._behaviors

    @property
    def time_s(self) -> float:
        return self._n_ticks * self.tick_s

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None) -> None:
        """Reset the environment with ``seed``; its layout comes from the seed, so ``start`` must be None."""
        options = dict(options or {})
        if options.pop("start", None) is not None or options:
            raise ValueError(f"reset options: a Gymnasium world draws its start from the seed; got {dict(options or {})!r}")
        observation, _ = self.env.reset(seed=seed)
        self.body.action = None
        self._n_ticks = self.n_steps = 0
        self.episode_return = 0.0
        self.terminated = self.truncated = False
        self._last_step = EnvStep(None, 0.0, False, False)
        self._read(observation)

    def _read(self, observation: Any) -> None:
        self.observation = observation
        values = self.feature_fn(observation)
        self._values = check_features(self._features, self._targets, values, getattr(self.feature_fn, "__name__", "feature_fn"))

    def observe(self) -> dict[str, Any]:
        return {f.name: self._values[f.name] for f in self._features if not f.parameters}

    def measure(self, name: str, bindings: Mapping[str, str]) -> Any:
        feature = next((f for f in self._features if f.name == name and f.parameters), None)
        if feature is None:
            raise KeyError(f"no parameterised feature {name!r}; parameterised: {[f.name for f in self._features if f.parameters]}")
        if set(bindings) != set(feature.parameters):
            raise KeyError(f"feature {name!r} takes parameters {list(feature.parameters)}, got bindings {dict(bindings)}")
        key = _target_key(feature, bindings)
        if key not in self._values[name]:
            raise KeyError(f"feature {name!r}: {dict(bindings)} binds to a target this world does not have; targets: {list(self._targets)}")
        return self._values[name][key]

    def tick(self) -> None:
        self._n_ticks += 1
        if self.body.action is None or self.terminated or self.truncated:
            self._last_step = EnvStep(None, 0.0, bool(self.terminated), bool(self.truncated))
            return
        index = self.body.actions[self.body.action]
        observation, reward, self.terminated, self.truncated, _ = self.env.step(index)
        self.n_steps += 1
        self.episode_return += float(reward)
        self._last_step = EnvStep(index, float(reward), bool(self.terminated), bool(self.truncated))
        self._read(observation)

    def truth(self) -> Truth:
        """Success: terminated with a return above ``success_return``; failure: truncated, or terminated otherwise."""
        success = bool(self.terminated) and self.episode_return > self.success_return
        return Truth(success=success, failure=bool(self.truncated) or (bool(self.terminated) and not success))

    def env_spec(self) -> Any:
        """The environment's own spec (with its wrappers); ValueError if it was not made by ``gymnasium.make``."""
        if self.env.spec is None:
            raise ValueError(f"{type(self.env.unwrapped).__name__} was not made by gymnasium.make, so it has no registered id")
        return self.env.spec

    @property
    def observation_space(self) -> Any:
        return self.env.observation_space

    def env_observation(self) -> Any:
        return self.observation

    def last_step(self) -> EnvStep:
        return self._last_step

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self.env.close()


def _target_key(feature: Feature, bindings: Mapping[str, str]) -> Any:
    return bindings[feature.parameters[0]] if len(feature.parameters) == 1 else tuple(bindings[p] for p in feature.parameters)


def check_features(features: Sequence[Feature], targets: Sequence[str], values: Any, source: str) -> dict[str, Any]:
    """Check what a feature function returned against the declarations; FeatureError names the feature and the value."""
    import itertools

    if not isinstance(values, Mapping):
        raise FeatureError(f"{source}: must return a mapping of feature values, got {type(values).__name__}")
    declared = {f.name for f in features}
    if set(values) != declared:
        raise FeatureError(f"{source}: returned features {sorted(map(str, values))}; declared {sorted(declared)} "
                           f"(missing {sorted(declared - set(values))}, extra {sorted(map(str, set(values) - declared))})")
    out: dict[str, Any] = {}
    for f in features:
        value = values[f.name]
        if not f.parameters:
            out[f.name] = _check_one(f, value, source, f.name)
            continue
        combos = list(itertools.product(targets, repeat=len(f.parameters)))
        keys = [c[0] for c in combos] if len(f.parameters) == 1 else combos
        if not isinstance(value, Mapping) or set(value) != set(keys):
            raise FeatureError(f"{source}: feature {f.name!r} takes {list(f.parameters)}: give a value for each of {keys}, got {value!r}")
        out[f.name] = {k: _check_one(f, value[k], source, f"{f.name}({k})") for k in keys}
    return out


def _check_one(feature: Feature, value: Any, source: str, label: str) -> Any:
    try:
        return feature.check(value)
    except FeatureError as exc:
        raise FeatureError(f"{source}: {label}: {exc}") from None
