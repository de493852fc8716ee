"""``hfa worlds``: the registered worlds, with their parameters, features, targets, atomic behaviours and starts.

Listing a world builds one with its default parameters (the features and behaviours are the
world's own), so a world whose optional package is missing is listed with the reason instead.
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from hfa import registry
from hfa.files import quiet_stdout


def describe(world_id: str) -> dict[str, Any]:
    """What ``hfa worlds --json`` prints for one id."""
    entry = registry.spec(world_id)
    out: dict[str, Any] = {"id": entry.id, "doc": entry.doc, "entry_point": entry.entry_point, "params": [p.to_dict() for p in entry.params]}
    try:
        world = registry.make(world_id)
    except Exception as exc:  # a missing optional package: list the id with the reason
        return {**out, "error": f"{type(exc).__name__}: {exc}"}
    try:
        out.update(features=[f.to_dict() for f in world.features], targets=list(world.targets), behaviors=list(world.behaviors),
                   starts=world.starts, tick_s=world.tick_s,
                   demonstrators=sorted(registry.load(entry.demonstrators)()) if entry.demonstrators else [],
                   oracle=entry.oracle or None)
    finally:
        world.close()
    return out


def _feature_text(f: dict) -> str:
    params = f"({', '.join(f['parameters'])})" if f.get("parameters") else ""
    return f"{f['name']}{params}:{f['kind']}"


def _run(args: argparse.Namespace) -> int:
    ids = [args.id] if args.id else list(registry.registry())
    with quiet_stdout():  # simulators print banners on file descriptor 1
        worlds = [describe(i) for i in ids]
    if args.json:
        print(json.dumps({"worlds": worlds}))
        return 0
    for w in worlds:
        print(f"{w['id']}  {w['doc']}")
        if w["params"]:
            print("  params:    " + ", ".join(f"{p['name']}={p['default']!r} ({p['type']}" + (f" in {p['range']}" if "range" in p else "")
                                            + (f" one of {p['choices']}" if "choices" in p else "") + ")" for p in w["params"]))
        if "error" in w:
            print(f"  unavailable: {w['error']}")
            continue
        print("  features:  " + ", ".join(_feature_text(f) for f in w["features"]))
        print("  targets:   " + (", ".join(w["targets"]) or "-"))
        print("  behaviors: " + ", ".join(w["behaviors"]))
        print("  starts:    " + (", ".join(w["starts"]) or "drawn from the seed"))
        if w["demonstrators"] or w["oracle"]:
            print("  teachers:  " + (", ".join(w["demonstrators"]) or "-") + (f"; oracle (privileged) {w['oracle']}" if w["oracle"] else ""))
    return 0


def add_parser(subparsers) -> None:
    """Register ``hfa worlds``."""
    p = subparsers.add_parser("worlds", help="list the registered worlds: parameters, features, targets, behaviours, starts")
    p.add_argument("id", nargs="?", help="only this world id")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_run)
