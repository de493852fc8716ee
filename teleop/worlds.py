"""The world kinds a session, a demonstration or an evaluation can name, and what they share.

A demonstration file or a journal says ``{"kind": "toy" | "humanoid", "params": {...}}``; this
module builds that world, turns a start (``1``, ``2``, ``3`` or ``[x, y, yaw]``; ``None`` for the
world's seeded default) into its reset options, and reads the ground truth an evaluation records
(reached, fallen, distance to the ball). Both kinds use the paper's three start poses of
:data:`humanoid.field.START_POSES`, so a toy-world evaluation is laid out like the humanoid's.
The humanoid is imported only when asked for: it starts a physics engine.
"""

from __future__ import annotations

from typing import Any, Mapping

from hfa.errors import brief, cut
from hfa.toy import ToyWorld
from hfa.world import World
from humanoid.field import start_pose

_TOY_PARAMS = ToyWorld.PARAMETER_RANGES
_HUMANOID_PARAMS = {"tick_s": (0.001, 1.0), "vision_hz": (0.1, 100.0), "servo_noise": None, "ball_height_m": (0.05, 2.0),
                    "pixel_noise_sd": (0.0, 128.0)}
"""Each parameter's range (None: a boolean). ``pixel_noise_sd`` is the camera's pixel noise
(:class:`humanoid.vision.StereoVision` ``noise_sd``, 0..255 units)."""
KINDS = ("toy", "humanoid")


def check_start(start: Any, where: str = "start") -> Any:
    """A start in its JSON form (None, 1, 2, 3 or [x, y, yaw]); ValueError names ``where``."""
    if start is None:
        return None
    try:
        pose = start_pose(tuple(start) if isinstance(start, list) else start)
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None
    return start if isinstance(start, int) else [float(v) for v in pose]


def parse_starts(text: str) -> list[Any]:
    """``"1,2,3"`` or ``"x,y,yaw;x,y,yaw"`` (a single pose needs a ``;`` or a decimal point) as starts."""
    if ";" in text or "." in text or "-" in text:
        starts = [[float(v) for v in part.split(",")] for part in text.split(";") if part.strip()]
    else:
        starts = [int(v) for v in text.split(",") if v.strip()]
    if not starts:
        raise ValueError(f"--starts: no start in {text!r}")
    return [check_start(s, f"--starts {text!r}") for s in starts]


def start_label(start: Any) -> str:
    """How a start is named in results and plots."""
    if start is None:
        return "random"
    if isinstance(start, int):
        return str(start)
    return ",".join(f"{v:g}" for v in start)


def check_spec(spec: Any, where: str = "world") -> dict[str, Any]:
    """A world spec ``{"kind", "params"}`` with known kind and parameter names; ValueError names the field."""
    if not isinstance(spec, Mapping):
        raise ValueError(f"{where}: must be an object with 'kind' and 'params', got {brief(spec)}")
    unknown = set(spec) - {"kind", "params"}
    if unknown:
        raise ValueError(f"{where}: unknown keys {brief(sorted(unknown))}")
    kind = spec.get("kind")
    if kind not in KINDS:
        raise ValueError(f"{where}.kind: must be one of {list(KINDS)}, got {brief(kind)}")
    params = spec.get("params", {})
    allowed = _TOY_PARAMS if kind == "toy" else _HUMANOID_PARAMS
    if not isinstance(params, Mapping):
        raise ValueError(f"{where}.params: must be an object, got {brief(params)}")
    for key, value in params.items():
        if key not in allowed:
            raise ValueError(f"{where}.params.{cut(str(key))}: not a parameter of the {kind} world; known: {list(allowed)}")
        bounds = allowed[key]
        if bounds is None:
            if not isinstance(value, bool):
                raise ValueError(f"{where}.params.{key}: {brief(value)} is not true or false")
        elif isinstance(value, bool) or not isinstance(value, (int, float)) or not bounds[0] <= value <= bounds[1]:
            raise ValueError(f"{where}.params.{key}: {brief(value)} is not a number from {bounds[0]:g} to {bounds[1]:g}")
    return {"kind": kind, "params": dict(params)}


def tick_s(spec: Mapping[str, Any]) -> float:
    """Seconds per tick of the world a spec describes (both kinds default to 0.1 s)."""
    return float(check_spec(spec)["params"].get("tick_s", 0.1))


def make_world(spec: Mapping[str, Any]) -> World:
    """Build the world a spec describes (checked first)."""
    spec = check_spec(spec)
    if spec["kind"] == "toy":
        return ToyWorld(**spec["params"])
    from humanoid.vision import StereoVision
    from humanoid.world import HumanoidWorld

    params = dict(spec["params"])
    noise_sd = params.pop("pixel_noise_sd", 0.0)
    return HumanoidWorld(**params, vision=StereoVision(noise_sd=noise_sd))


def kind_of(world: World) -> str | None:
    """The kind name of a world built here, or None for any other world."""
    if type(world) is ToyWorld:
        return "toy"
    if type(world).__name__ == "HumanoidWorld" and type(world).__module__ == "humanoid.world":
        return "humanoid"
    return None


def reset(world: World, *, seed: int, start: Any) -> None:
    """Reset ``world`` with the given seed at a start (None: the world's own seeded start)."""
    start = check_start(start)
    kind = kind_of(world)
    if start is None:
        world.reset(seed=seed)
    elif kind == "toy":
        world.reset(seed=seed, options={"pose": start_pose(tuple(start) if isinstance(start, list) else start)})
    else:
        world.reset(seed=seed, options={"start": tuple(start) if isinstance(start, list) else start})


def outcome(world: World) -> dict[str, Any]:
    """Ground truth at the end of a run: reached, fell, final distance to the ball (evaluation only)."""
    distance = world.ball_distance_m() if hasattr(world, "ball_distance_m") else world.distance()
    fell = bool(world.fallen()) if hasattr(world, "fallen") else False
    return {"reached": bool(world.reached()), "fell": fell, "final_distance_m": round(float(distance), 4)}


def close(world: World) -> None:
    """Release what the world holds (the humanoid's physics client)."""
    if hasattr(world, "close"):
        world.close()
