"""How sessions, demonstrations and evaluations name a world, start it and judge it.

A demonstration file or a journal names its world by registry id and parameters,
``{"id": "humanoid/BallField-v1", "params": {...}}`` (:mod:`hfa.registry`; ``hfa worlds`` lists
the ids). Files written before the registry say ``{"kind": "toy" | "humanoid", "params"}``; they
are read as the ids those kinds became (:data:`KIND_IDS`). A start is what the world's
``reset(options={"start": ...})`` takes, in JSON form: None (the world's own seeded start), a
number or a name of one of the world's starts, or a pose ``[x, y, yaw]``; the world refuses one
it does not have when it is reset. Runs are judged by the world's ground truth
(:class:`hfa.world.GroundTruth`), never by its features.
"""

from __future__ import annotations

import math
from typing import Any, Mapping

from hfa import registry
from hfa.errors import brief
from hfa.world import GroundTruth, World

KIND_IDS = {"toy": "hfa/Toy-v0", "humanoid": "humanoid/BallField-v1"}
"""The world kinds of files older than the registry, and the ids they are read as."""
KINDS = tuple(KIND_IDS)


def check_start(start: Any, where: str = "start") -> Any:
    """A start in its JSON form (None, a number, a name or [x, y, yaw]); ValueError names ``where``."""
    if start is None or (isinstance(start, int) and not isinstance(start, bool) and start >= 0) or (isinstance(start, str) and start):
        return start
    if isinstance(start, (list, tuple)) and start and all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in start):
        return [float(v) for v in start]
    raise ValueError(f"{where}: expected a start number or name, or a pose [x, y, yaw], got {brief(start)}")


def parse_starts(text: str) -> list[Any]:
    """``"1,2,3"``, ``"random"``, ``"key,door"`` or ``"x,y,yaw;x,y,yaw"`` (a single pose needs a ``;`` or a
    decimal point) as starts; with ``;`` a part may also be a start number (``"1;2;3;-2,0.5,0"``)."""
    if ";" in text or "." in text or "-" in text:
        parts = [part.strip() for part in text.split(";") if part.strip()]
        try:
            starts = [int(part) if part.isdigit() else [float(v) for v in part.split(",")] for part in parts]
        except ValueError:
            raise ValueError(f"--starts: expected pose numbers or x,y,yaw separated by ';', got {text!r}") from None
    else:
        starts = [None if v.strip() == "random" else int(v) if v.strip().isdigit() else v.strip() for v in text.split(",") if v.strip()]
    if not starts:
        raise ValueError(f"--starts: no start in {text!r}")
    return [check_start(s, f"--starts {text!r}") for s in starts]


def starts_text(starts) -> str:
    """The ``--starts`` text :func:`parse_starts` reads back as ``starts``."""
    return ";".join(start_label(s) for s in starts)


def start_label(start: Any) -> str:
    """How a start is named in results and plots."""
    if start is None:
        return "random"
    if isinstance(start, (int, str)):
        return str(start)
    return ",".join(f"{v:g}" for v in start)


def check_spec(spec: Any, where: str = "world") -> dict[str, Any]:
    """A world named ``{"id", "params"}`` (or an old ``{"kind", "params"}``), checked against the registry.

    Returns the id form; ValueError names the field, and an unknown id lists the known ones.
    """
    if isinstance(spec, Mapping) and "kind" in spec and "id" not in spec:
        if set(spec) - {"kind", "params"}:
            raise ValueError(f"{where}: unknown keys {brief(sorted(set(spec) - {'kind', 'params'}))}")
        if spec["kind"] not in KIND_IDS:
            raise ValueError(f"{where}.kind: must be one of {list(KINDS)} (files older than world ids), got {brief(spec['kind'])}")
        spec = {"id": KIND_IDS[spec["kind"]], "params": spec.get("params", {})}
    return registry.check_named(spec, where)


def is_legacy(spec: Any) -> bool:
    """True for a world named the old way, by kind."""
    return isinstance(spec, Mapping) and "kind" in spec and "id" not in spec


def identical_trials(spec: Mapping[str, Any], *, sees: bool = True) -> bool:
    """True when every trial from a start is the same run whatever its seed, as the world's
    registration declares (:meth:`hfa.registry.WorldSpec.identical_trials`): for a controller that
    looks through the sensors (``sees``) sensor noise counts, for one that does not only the rest."""
    spec = check_spec(spec)
    return registry.spec(spec["id"]).identical_trials(spec["params"], sees=sees)


def noise_params(spec: Mapping[str, Any]) -> list[str]:
    """The parameters that make a world's trials differ (what to give for independent trials)."""
    return [p.name for p in registry.spec(check_spec(spec)["id"]).params if p.noise]


def evaluation_spec(spec: Mapping[str, Any]) -> dict[str, Any]:
    """The world an evaluation runs in: the registration's evaluation parameters (noise, so that
    trials differ) under the ones ``spec`` gives."""
    spec = check_spec(spec)
    return check_spec({"id": spec["id"], "params": {**registry.spec(spec["id"]).evaluation, **spec["params"]}})


def tick_s(spec: Mapping[str, Any]) -> float:
    """Seconds per tick of the world a spec describes (its ``tick_s`` parameter, or that parameter's default)."""
    spec = check_spec(spec)
    declared = {p.name: p.default for p in registry.spec(spec["id"]).params}
    return float(spec["params"].get("tick_s", declared.get("tick_s") or 0.1))


def make_world(spec: Mapping[str, Any]) -> World:
    """Build the world a spec describes (checked first)."""
    spec = check_spec(spec)
    return registry.make(spec["id"], **spec["params"])


def name_of(world: World) -> dict[str, Any] | None:
    """The ``{"id", "params"}`` of a world made by the registry, or None."""
    return world.spec.to_dict() if world.spec is not None else None


def reset(world: World, *, seed: int, start: Any) -> None:
    """Reset ``world`` with the given seed at a start (None: the world's own seeded start)."""
    start = check_start(start)
    world.reset(seed=seed, options=None if start is None else {"start": tuple(start) if isinstance(start, list) else start})


def judged(world: World) -> GroundTruth:
    """The world's ground truth interface; a world without one cannot be judged."""
    if not isinstance(world, GroundTruth):
        raise ValueError(f"{type(world).__name__} has no ground truth (hfa.world.GroundTruth): runs in it cannot be judged")
    return world


def ended(world: World) -> bool:
    """The run is over by the ground truth: success or failure."""
    truth = judged(world).truth()
    return truth.success or truth.failure


def outcome(world: World) -> dict[str, Any]:
    """Ground truth at the end of a run: reached (success), fell (failure), final progress (the distance to the goal)."""
    truth = judged(world).truth()
    progress = None if truth.progress is None else round(float(truth.progress), 4)
    return {"reached": bool(truth.success), "fell": bool(truth.failure), "final_distance_m": progress}


def close(world: World) -> None:
    """Release what the world holds (the humanoid's physics client)."""
    world.close()
