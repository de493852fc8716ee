"""``hfa library ls|show|validate PATH``: look into a library file from the shell."""

from __future__ import annotations

import argparse
import json

from hfa.cli import printable
from hfa.errors import LibraryError
from hfa.library import Library


def _main(args: argparse.Namespace) -> int:
    lib = Library(args.path)
    try:
        exists = lib.path.is_file()  # a library only starts empty when something is saved to it
    except OSError as exc:  # a name too long for the file system
        raise LibraryError(f"{args.path}: cannot be read: {exc}") from None
    if not exists:
        raise LibraryError(f"{args.path}: no such file")
    if args.action == "validate":
        names = lib.names()
        print(printable(f"{args.path}: valid, {len(names)} automata"))
    elif args.action == "ls":
        entries = lib.entries()  # one read, not one per automaton
        for name in sorted(entries):
            entry = entries[name]
            print(printable(f"{name}: {len(entry['states'])} states, {len(entry.get('examples', []))} examples, "
                            f"features {[f['name'] for f in entry.get('features', [])]}"))
    else:
        if not args.name:
            raise SystemExit("hfa library show: give the automaton's NAME after the path")
        entry = lib.entry(args.name)
        summary = {k: entry.get(k, default) for k, default in (("parameters", []), ("states", {}), ("features", []), ("learner", {}))}
        summary["n_examples"] = len(entry.get("examples", []))
        summary["trees"] = {k: f"{len(t['feature'])} nodes" for k, t in (entry.get("trees") or {}).items()}
        print(json.dumps(summary, indent=2))  # ASCII: json escapes every non-ASCII character
    return 0


def add_parser(subparsers) -> None:
    """Register ``hfa library``."""
    p = subparsers.add_parser("library", help="list, show or validate a behaviour library file")
    p.add_argument("action", choices=["ls", "show", "validate"])
    p.add_argument("path", help="the library file (JSON)")
    p.add_argument("name", nargs="?", help="with show: the automaton to show")
    p.set_defaults(func=_main)
