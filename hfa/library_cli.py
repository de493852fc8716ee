"""``hfa library ls|show|validate PATH``: look into a library file from the shell."""

from __future__ import annotations

import argparse
import json

from hfa.errors import LibraryError
from hfa.library import Library


def _main(args: argparse.Namespace) -> int:
    lib = Library(args.path)
    if not lib.path.is_file():  # a library only starts empty when something is saved to it
        raise LibraryError(f"{args.path}: no such file")
    if args.action == "validate":
        names = lib.names()
        print(f"{args.path}: valid, {len(names)} automata")
    elif args.action == "ls":
        for name in lib.names():
            entry = lib.entry(name)
            print(f"{name}: {len(entry['states'])} states, {len(entry.get('examples', []))} examples, "
                  f"features {[f['name'] for f in entry.get('features', [])]}")
    else:
        if not args.name:
            raise SystemExit("hfa library show: give the automaton's NAME after the path")
        entry = lib.entry(args.name)
        summary = {k: entry.get(k, default) for k, default in (("parameters", []), ("states", {}), ("features", []), ("learner", {}))}
        summary["n_examples"] = len(entry.get("examples", []))
        summary["trees"] = {k: f"{len(t['feature'])} nodes" for k, t in (entry.get("trees") or {}).items()}
        print(json.dumps(summary, indent=2))
    return 0


def add_parser(subparsers) -> None:
    """Register ``hfa library``."""
    p = subparsers.add_parser("library", help="list, show or validate a behaviour library file")
    p.add_argument("action", choices=["ls", "show", "validate"])
    p.add_argument("path", help="the library file (JSON)")
    p.add_argument("name", nargs="?", help="with show: the automaton to show")
    p.set_defaults(func=_main)
