"""``hfa library ls|show|validate|migrate PATH``: look into a library file from the shell."""

from __future__ import annotations

import argparse
import json
from collections import Counter
from typing import Any, Mapping

from hfa import registry
from hfa.cli import printable
from hfa.errors import LibraryError
from hfa.learners.contradictions import contradictions
from hfa.learners.tree import pruning_text
from hfa.library import FORMAT_VERSION, Library


def summary(name: str, entry: Mapping[str, Any]) -> dict[str, Any]:
    """What ``show --json`` prints of one entry: its world, parameters, states with their behaviours
    and bindings, features, learner, example counts, tree sizes and the pruning cross-validation chose."""
    examples = entry.get("examples", [])
    return {"name": name, "world": entry["world"], "parameters": list(entry.get("parameters", [])),
            "states": {s: {"behavior": dict(v["behavior"]), "bindings": dict(v["bindings"])} for s, v in entry["states"].items()},
            "features": list(entry.get("features", [])), "learner": dict(entry.get("learner", {})),
            "n_examples": len(examples), "examples_by_kind": dict(sorted(Counter(e["kind"] for e in examples).items())),
            "trees": {k: len(t["feature"]) for k, t in (entry.get("trees") or {}).items()},
            "pruning": {k: t["cv"] for k, t in (entry.get("trees") or {}).items() if "cv" in t}}


def _call(name: str, bindings: Mapping[str, str]) -> str:
    return f"{name}({', '.join(f'{k}={v}' for k, v in bindings.items())})" if bindings else name


def _world_text(world: Mapping[str, Any] | None) -> str:
    if world is None:
        return "no world named"
    return f"{world['id']} {json.dumps(world['params'])}" if world["params"] else world["id"]


def _feature_text(f: Mapping[str, Any]) -> str:
    return _call(f["name"], f.get("bindings", {}))


def _state_text(state: Mapping[str, Any]) -> str:
    (kind, ref), = state["behavior"].items()
    return f"{kind} {_call(ref, state['bindings'])}"


def _line(s: Mapping[str, Any]) -> str:
    """One automaton in ``ls``: its name with its parameters, world, states and behaviours, features."""
    states = ", ".join(f"{n}={_call(next(iter(v['behavior'].values())), v['bindings'])}" for n, v in s["states"].items())
    name = f"{s['name']}({', '.join(s['parameters'])})" if s["parameters"] else s["name"]
    return (f"{name}: {_world_text(s['world'])}; {len(s['states'])} states [{states}]; {s['n_examples']} examples; "
            f"features [{', '.join(_feature_text(f) for f in s['features'])}]")


def _show(s: Mapping[str, Any]) -> list[str]:
    width = max((len(n) for n in s["states"]), default=0)
    trees = ", ".join(f"{k} {n} nodes" + (f" ({pruning_text(s['pruning'][k])})" if k in s["pruning"] else "") for k, n in s["trees"].items()) or "not fitted"
    kinds = ", ".join(f"{n} {k}" for k, n in s["examples_by_kind"].items())
    flags = s.get("contradictions", [])
    return [f"{s['name']}", f"  world:      {_world_text(s['world'])}",
            f"  parameters: {', '.join(s['parameters']) or 'none'}", "  states:",
            *(f"    {n:<{width}}  {_state_text(v)}" for n, v in s["states"].items()),
            f"  features:   {', '.join(_feature_text(f) + ':' + f['kind'] for f in s['features']) or 'none'}",
            f"  learner:    {', '.join(f'{k}={v}' for k, v in s['learner'].items()) or 'the defaults'}",
            f"  examples:   {s['n_examples']}{f' ({kinds})' if kinds else ''}", f"  trees:      {trees}",
            f"  contradictions: {len(flags) or 'none'}" + (" (same features, different next states: the outvoted label is the likely slip)" if flags else ""),
            *(f"    {c['text']}" for c in flags)]


def _main(args: argparse.Namespace) -> int:
    lib = Library(args.path)
    try:
        exists = lib.path.is_file()  # a library only starts empty when something is saved to it
    except OSError as exc:  # a name too long for the file system
        raise LibraryError(f"{args.path}: cannot be read: {exc}") from None
    if not exists:
        raise LibraryError(f"{args.path}: no such file")
    if args.world is not None and args.action != "migrate" or args.param and args.world is None:
        raise SystemExit("hfa library: --world (and --param) go with migrate")
    if args.action == "validate":
        names = lib.names()
        print(printable(f"{args.path}: valid, {len(names)} automata"))
    elif args.action == "migrate":
        world = None if args.world is None else registry.check_named({"id": args.world, "params": registry.parse_params(args.param)})
        done = lib.migrate(world)
        named = f", {done['n_named']} now name {_world_text(world)}" if world is not None else ""
        text = f"{args.path}: version {done['from_version']} -> {FORMAT_VERSION}, {done['n_automata']} automata{named}"
        print(json.dumps({"path": str(args.path), **done, "to_version": FORMAT_VERSION}) if args.json else printable(text))
    elif args.action == "ls":
        entries = lib.entries()  # one read, not one per automaton
        summaries = [summary(name, entries[name]) for name in sorted(entries)]
        if args.json:
            print(json.dumps({"path": str(args.path), "automata": summaries}))
        for s in [] if args.json else summaries:
            print(printable(_line(s)))
    else:
        if not args.name:
            raise SystemExit("hfa library show: give the automaton's NAME after the path")
        auto, entry = lib.load_with_entry(args.name)
        found = contradictions(auto.examples.examples, auto.encoder, stateless=auto.learner.stateless)
        shown = {**summary(args.name, entry), "contradictions": [{**c.to_dict(), "text": c.text()} for c in found]}
        print(json.dumps(shown) if args.json else "\n".join(printable(line) for line in _show(shown)))
    return 0


def add_parser(subparsers) -> None:
    """Register ``hfa library``."""
    p = subparsers.add_parser("library", help="list, show, validate or migrate a behaviour library file")
    p.add_argument("action", choices=["ls", "show", "validate", "migrate"])
    p.add_argument("path", help="the library file (JSON)")
    p.add_argument("name", nargs="?", help="with show: the automaton to show")
    p.add_argument("--json", action="store_true", help="ls, show, migrate: print one JSON object")
    p.add_argument("--world", help="with migrate: the world id to name in entries that name none (version 1 entries)")
    p.add_argument("--param", action="append", default=[], metavar="KEY=VALUE", help="with migrate --world: a world parameter (JSON value)")
    p.set_defaults(func=_main)
