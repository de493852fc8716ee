"""Demonstrations as offline datasets (Farama's Minari): ``hfa export DEMO --format minari``.

A demonstration is a journal of directives; replaying it in its world reproduces its episodes
tick by tick. The export replays it (and refuses if a phase does not give its recorded examples)
and writes every tick in the terms of the Gymnasium environment the world is
(:class:`hfa.world.GymEnvironment`), so that anyone's offline-learning tools can read it:

* **Episodes.** One per session episode: from a phase's first tick or a ``reset`` to the next
  reset, the end of the phase, or the environment's own end (terminated or truncated; the ticks
  after it, until the next reset, are left out). Phases follow in order in the one dataset, so a
  hierarchical demonstration's levels are all there; each episode's metadata names its phase.
  An episode the demonstrator cut (a reset, the end of a phase) ends truncated; one without a
  tick is left out.
* **Observations.** ``{"env": the environment's observation, "features": the world's features}``;
  parameterised features once per target (``facing(key)``); categorical values as indices into
  their values, numbers as float64 Boxes of shape (1,).
* **Actions.** The state the automaton was in during the tick (directed by the demonstrator, or
  chosen by the automaton while testing) as an index into ``metadata["hfa"]["actions"]``, one entry
  per (phase, state), start, done and failed included.
* **Rewards, terminations, truncations**: the environment's.
* **Infos**, one per observation as Minari's are: ``tick`` (the session's), ``env_action`` (the
  environment's action in the step that led to the observation; -1 at the episode's start and on
  ticks that performed none) and ``testing`` (that step's state was the automaton's choice).

Written with Minari's own writer, ``minari.create_dataset_from_buffers``, from whole episode
buffers: that needs ``minari[hdf5]`` (h5py) only. ``minari[create]`` adds jax for the one thing we
do not use, Minari's step-by-step ``EpisodeBuffer.add_step_data`` (``docs/decisions.md``).
"""

from __future__ import annotations

import contextlib
import itertools
import json
import os
import shutil
import tempfile
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterator, Mapping, Sequence

import numpy as np
from rich.console import Console
from rich.progress import Progress

from hfa.errors import DependencyNotInstalled, brief
from hfa.features import MAX_MAGNITUDE, Feature
from hfa.world import GymEnvironment, World
from teleop import demonstration, worlds
from teleop.errors import ExportError
from teleop.session import Session

FORMATS = ("minari",)
FORMAT = "hfa-minari"
FORMAT_VERSION = 1


def default_root() -> Path:
    """Minari's own datasets root: ``$MINARI_DATASETS_PATH``, else ``~/.minari/datasets``."""
    return Path(os.environ.get("MINARI_DATASETS_PATH") or Path.home() / ".minari" / "datasets")


def export_minari(demo_path: str | os.PathLike, *, out: str | os.PathLike | None = None, dataset_id: str | None = None,
                  progress: bool = False) -> dict[str, Any]:
    """Write the demonstration as the Minari dataset ``dataset_id`` under the datasets root ``out``.

    Args:
        demo_path: The demonstration file.
        out: The datasets root (``MINARI_DATASETS_PATH=out`` then loads it); default :func:`default_root`.
        dataset_id: Default ``hfa/<file stem>-v0``.
        progress: Show the replay's progress on stderr.

    Returns:
        ``dataset_id``, ``path`` (the dataset's directory), ``episodes``, ``steps``, ``env_id``, ``n_actions``.
    """
    minari = _minari()
    demo = demonstration.load(demo_path)
    dataset_id = f"hfa/{Path(demo_path).stem}-v0" if dataset_id is None else dataset_id
    _check_id(dataset_id)
    root = default_root() if out is None else Path(out)
    target = root / dataset_id
    if root.exists() and not root.is_dir():
        raise ExportError(f"--out {root}: is not a directory")
    if target.exists():
        raise ExportError(f"--out {root}: dataset {dataset_id!r} exists already at {target}; give another --id or remove it")
    world = worlds.make_world(demo["world"])
    try:
        if not isinstance(world, GymEnvironment):
            raise ExportError(f"{demo_path}: world {brief(worlds.check_spec(demo['world'])['id'])} is not a Gymnasium environment (its class does not "
                              "implement hfa.world.GymEnvironment; humanoid/BallField-v1 and Gymnasium worlds through hfa.gym.GymWorld do)")
        try:
            spec = world.env_spec()
        except ValueError as exc:
            raise ExportError(f"{demo_path}: world {brief(demo['world'])}: {exc}") from None
        recorder = _Recorder(world, demo["phases"])
        with tempfile.TemporaryDirectory() as tmp, Progress(console=Console(stderr=True), disable=not progress, transient=True) as bar:
            task = bar.add_task("replayed s", total=demonstration.duration_s(demo))

            def on_tick(i: int, session: Session) -> None:
                recorder.on_tick(i, session)
                bar.advance(task, world.tick_s)

            phases = demonstration.replay(demo, library=Path(tmp) / "library.json", world=world, on_phase=recorder.on_phase,
                                          on_tick=on_tick)
        recorder.end_episode()
        differ = [p["name"] for p in phases if not p["examples_match"]]
        if differ:
            raise ExportError(f"{demo_path}: phases {differ} replay with other examples than recorded (the simulator changed "
                              "since it was recorded), so the dataset would not be this demonstration; re-record it (hfa record-demo)")
        if not recorder.episodes:
            raise ExportError(f"{demo_path}: no episode has a tick; there is nothing to export")
        spaces = recorder.spaces()
    finally:
        worlds.close(world)
    metadata = {"format": FORMAT, "format_version": FORMAT_VERSION, "demonstration": Path(demo_path).name, "world": demo["world"],
                "note": demo["note"], "env_id": spec.id, "actions": recorder.actions, "features": recorder.feature_keys,
                "phases": [{"name": p["name"], "n_examples": p["n_examples"]} for p in phases]}
    _write(minari, dataset_id, root, recorder.episodes, spaces, env_spec=spec, metadata=metadata)
    return {"format": "minari", "dataset_id": dataset_id, "path": str(target), "episodes": len(recorder.episodes),
            "steps": sum(len(e.actions) for e in recorder.episodes), "env_id": spec.id, "n_actions": len(recorder.actions)}


def _minari() -> Any:
    try:
        import h5py  # noqa: F401  (Minari's HDF5 storage)
        import minari
    except ImportError as exc:
        raise DependencyNotInstalled(f"hfa export --format minari needs Minari with its HDF5 storage ({exc}); "
                                     "pip install 'hfa-toolkit[minari]'") from None
    return minari


def _check_id(dataset_id: Any) -> None:
    from minari.dataset.minari_dataset import parse_dataset_id

    if not isinstance(dataset_id, str) or ".." in dataset_id.split("/") or dataset_id.startswith("/"):
        raise ExportError(f"--id: {brief(dataset_id)} is not a Minari dataset id (namespace/name-vN)")
    try:
        parse_dataset_id(dataset_id)
    except Exception as exc:  # gymnasium.error.Error
        raise ExportError(f"--id: {brief(dataset_id)} is not a Minari dataset id (namespace/name-vN): {exc}") from None


@dataclass
class _Episode:
    meta: dict[str, Any]
    observations: list[dict[str, Any]] = field(default_factory=list)
    actions: list[int] = field(default_factory=list)
    rewards: list[float] = field(default_factory=list)
    terminations: list[bool] = field(default_factory=list)
    truncations: list[bool] = field(default_factory=list)
    infos: dict[str, list] = field(default_factory=lambda: {"tick": [], "env_action": [], "testing": []})


class _Recorder:
    """Observes a replay: one episode per session episode, one step per tick, in the environment's terms."""

    def __init__(self, world: World, phases: Sequence[Mapping[str, Any]]) -> None:
        self.world = world
        self.phases = phases
        self.episodes: list[_Episode] = []
        self.actions: list[dict[str, Any]] = []
        self._index: dict[tuple[int, str], int] = {}
        self._open: _Episode | None = None
        self._bindings: dict[str, str] = {}
        self._features = _feature_keys(world)
        self.feature_keys = [{"key": key, **f.to_dict(), **({"bindings": b} if b else {})} for key, (f, b) in self._features.items()]

    def on_phase(self, i: int, session: Session) -> None:
        self.end_episode()
        phase, refs = self.phases[i], session.records[0]["states"]  # the begin record: states in their dict form
        for state in session.state_names:
            self._index[(i, state)] = len(self.actions)
            behavior = {"atomic": "idle"} if state == "start" else refs.get(state)
            self.actions.append({"phase": phase["name"], "state": state, "behavior": behavior})
        self._bindings = dict(phase.get("bindings") or {})
        self._begin(i, session, phase["seed"], phase["start"])
        session.subscribe(lambda record: self._on_record(i, session, record))

    def _on_record(self, i: int, session: Session, record: Mapping[str, Any]) -> None:
        if record["op"] == "reset":
            self.end_episode()
            if record.get("bindings") is not None:
                self._bindings = dict(record["bindings"])
            self._begin(i, session, record["seed"], record["start"])

    def _begin(self, i: int, session: Session, seed: int, start: Any) -> None:
        self._open = _Episode({"phase": self.phases[i]["name"], "phase_index": i, "world_seed": seed, "start": json.dumps(start),
                               "bindings": json.dumps(self._bindings), "first_tick": session.tick})
        self._observe(session.tick, -1, False)

    def on_tick(self, i: int, session: Session) -> None:
        episode = self._open
        if episode is None:  # the environment ended the episode; the ticks until the next reset are not its steps
            return
        step = self.world.last_step()
        episode.actions.append(self._index[(i, session.state)])
        episode.rewards.append(step.reward)
        episode.terminations.append(step.terminated)
        episode.truncations.append(step.truncated)
        self._observe(session.tick, -1 if step.action is None else step.action, session.mode == "testing")
        if step.terminated or step.truncated:
            self.end_episode()

    def _observe(self, tick: int, env_action: int, testing: bool) -> None:
        episode = self._open
        episode.observations.append({"env": _tree(np.array, self.world.env_observation()), "features": self._feature_values()})
        for key, value in (("tick", tick), ("env_action", env_action), ("testing", testing)):
            episode.infos[key].append(value)

    def end_episode(self) -> None:
        """Close the open episode (truncated if the environment did not end it); one without a tick is dropped."""
        episode, self._open = self._open, None
        if episode is None or not episode.actions:
            return
        if not (episode.terminations[-1] or episode.truncations[-1]):
            episode.truncations[-1] = True
        self.episodes.append(episode)

    def _feature_values(self) -> dict[str, Any]:
        plain = self.world.observe()
        out = {}
        for key, (feature, bindings) in self._features.items():
            value = self.world.measure(feature.name, bindings) if bindings else plain[feature.name]
            out[key] = feature.values.index(value) if feature.kind == "categorical" else np.array([float(value)])
        return out

    def spaces(self) -> tuple[Any, Any]:
        """The observation and action spaces."""
        from gymnasium import spaces

        features = spaces.Dict({key: spaces.Discrete(len(f.values)) if f.kind == "categorical" else
                                spaces.Box(-MAX_MAGNITUDE, MAX_MAGNITUDE, shape=(1,), dtype=np.float64) for key, (f, _) in self._features.items()})
        return spaces.Dict({"env": self.world.observation_space, "features": features}), spaces.Discrete(len(self.actions))


def _feature_keys(world: World) -> dict[str, tuple[Feature, dict[str, str]]]:
    """Every feature of the world, a parameterised one once per binding to targets: ``facing(key)``."""
    out = {}
    for f in world.features:
        if not f.parameters:
            out[f.name] = (f, {})
            continue
        for combo in itertools.product(world.targets, repeat=len(f.parameters)):
            out[f"{f.name}({','.join(combo)})"] = (f, dict(zip(f.parameters, combo)))
    return out


def _tree(fn: Callable[[Any], Any], value: Any) -> Any:
    """``fn`` on the leaves of nested dicts and tuples (Gymnasium's Dict and Tuple observations)."""
    if isinstance(value, Mapping):
        return {k: _tree(fn, v) for k, v in value.items()}
    if isinstance(value, tuple):
        return tuple(_tree(fn, v) for v in value)
    return fn(value)


def _stack(items: list[Any]) -> Any:
    """Observations of one episode, leaf by leaf stacked along a first axis (Minari's episode layout)."""
    first = items[0]
    if isinstance(first, Mapping):
        return {k: _stack([item[k] for item in items]) for k in first}
    if isinstance(first, tuple):
        return tuple(_stack([item[j] for item in items]) for j in range(len(first)))
    return np.stack([np.asarray(item) for item in items])


@contextlib.contextmanager
def _datasets_path(path: Path) -> Iterator[None]:
    """Minari finds its root by ``MINARI_DATASETS_PATH`` only: point it at ``path`` for the block."""
    before = os.environ.get("MINARI_DATASETS_PATH")
    os.environ["MINARI_DATASETS_PATH"] = str(path)
    try:
        yield
    finally:
        if before is None:
            del os.environ["MINARI_DATASETS_PATH"]
        else:
            os.environ["MINARI_DATASETS_PATH"] = before


def _write(minari: Any, dataset_id: str, root: Path, episodes: list[_Episode], spaces: tuple[Any, Any], *, env_spec: Any,
           metadata: dict[str, Any]) -> None:
    """Write into a hidden temporary root beside the target, then move the dataset in with one rename."""
    from minari.data_collector import EpisodeBuffer

    buffers = [EpisodeBuffer(observations=_stack(e.observations), actions=np.array(e.actions, dtype=np.int64), rewards=list(e.rewards),
                             terminations=list(e.terminations), truncations=list(e.truncations),
                             infos={k: np.array(v) for k, v in e.infos.items()}) for e in episodes]
    try:
        env_json = env_spec.to_json()
        root.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=".hfa-export-", dir=root))  # hidden: Minari's listings skip it
    except (OSError, TypeError, ValueError) as exc:
        raise ExportError(f"--out {root}: cannot write the dataset: {exc}") from None
    try:
        with _datasets_path(tmp), warnings.catch_warnings():
            warnings.simplefilter("ignore")  # Minari's advice to name an author, an e-mail and a code permalink
            dataset = minari.create_dataset_from_buffers(
                dataset_id, buffers, observation_space=spaces[0], action_space=spaces[1], algorithm_name="hfa demonstration",
                description=f"The episodes of the hfa demonstration {metadata['demonstration']}, replayed; actions are its directed "
                            "states (metadata 'hfa': actions), the environment's own actions are infos['env_action'].")
            dataset.storage.update_metadata({"env_spec": env_json, "hfa": metadata})
            dataset.storage.update_episode_metadata([e.meta for e in episodes])
        _move_in(tmp, root, dataset_id)
    except OSError as exc:
        raise ExportError(f"--out {root}: cannot write the dataset: {exc}") from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _move_in(tmp: Path, root: Path, dataset_id: str) -> None:
    """Rename the highest part of ``dataset_id``'s path that ``root`` lacks (a new namespace moves with its metadata)."""
    parts = dataset_id.split("/")
    for k in range(1, len(parts) + 1):
        prefix = "/".join(parts[:k])
        if not (root / prefix).exists():
            os.rename(tmp / prefix, root / prefix)
            return
    raise ExportError(f"--out {root}: dataset {dataset_id!r} appeared at {root / dataset_id} while exporting; nothing was replaced")
