"""The teleop subcommands of ``hfa``: ``replay``, ``eval``, ``record-demo`` and ``export`` (entry points in pyproject.toml)."""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

from rich.console import Console
from rich.progress import Progress

from hfa.files import quiet_stdout
from hfa.library import Library
from hfa.registry import parse_params
from teleop import demonstration, evaluation, worlds
from teleop.errors import Error


DEFAULT_WORLD = "humanoid/BallField-v1"


class CommandError(Error, ValueError):
    """Bad command-line input."""


def checked_command(fn):
    """Run a command whose function returns ``(exit code, stdout lines)``; bad input becomes one error line."""

    def run(args: argparse.Namespace) -> int:
        try:
            with quiet_stdout():
                code, lines = fn(args)
            for line in lines:
                print(line)
            return code
        except (ValueError, KeyError) as exc:
            if isinstance(exc, Error):
                raise
            raise CommandError(str(exc)) from None

    return run


def _world(name: str) -> dict:
    """A world named on the command line by id (or by an old kind name)."""
    return {"id": worlds.KIND_IDS.get(name, name), "params": {}}


def _tick_bar(progress: Progress, total_s: float, tick_s: float):
    task = progress.add_task("simulated s", total=total_s)

    def on_tick(session) -> None:
        if session.tick % 10 == 0:
            progress.update(task, completed=min(total_s, session.tick * tick_s))

    return on_tick


@checked_command
def _replay(args: argparse.Namespace) -> tuple[int, list[str]]:
    lines: list[str] = []
    demo = demonstration.load(args.demo)
    t0 = time.perf_counter()
    phases = demonstration.replay(demo, library=args.library, save_name=args.save)
    out = {"demo": args.demo, "library": args.library, "phases": phases, "examples_match": all(p["examples_match"] for p in phases),
           "wall_time_s": round(time.perf_counter() - t0, 2)}
    if args.json:
        lines.append(json.dumps(out))
    else:
        for p in phases:
            saved = f", saved as {p['name']!r}" if p["saved"] else ""
            lines.append(f"{p['name']}: {p['n_examples']} examples, {'identical to' if p['examples_match'] else 'DIFFERENT FROM'} the recorded ones{saved}")
    return (0 if out["examples_match"] else 1), lines


@checked_command
def _eval(args: argparse.Namespace) -> tuple[int, list[str]]:
    lines: list[str] = []
    if not Path(args.library).is_file():
        raise CommandError(f"{args.library}: no such library file")
    if args.demo:
        named = demonstration.load(args.demo)["world"]
    elif args.world:
        named = _world(args.world)
    else:  # the world the automaton was taught in, as its library entry names it
        named = Library(args.library).entry(args.name)["world"] or _world(DEFAULT_WORLD)
    spec = worlds.check_spec(named)
    spec = worlds.evaluation_spec({"id": spec["id"], "params": {**spec["params"], **parse_params(args.param)}})
    band = tuple(float(v) for v in args.stop_band.split(","))
    if len(band) != 2:
        raise CommandError(f"--stop-band: expected MIN,MAX in metres, got {args.stop_band!r}")
    figures = evaluation.evaluate(args.library, args.name, world=spec, starts=worlds.parse_starts(args.starts), trials=args.trials,
                                  time_limit_s=args.time_limit, goal=args.goal, stop_band_m=band, seed=args.seed, n_jobs=args.jobs,
                                  scheduler=args.scheduler, oracle=args.oracle,
                                  oracle_controller=args.oracle_controller, progress=True)
    if args.out:
        figures["files"] = evaluation.write_results(figures, args.out)
    if args.json:
        lines.append(json.dumps({k: v for k, v in figures.items() if k != "trials"}))
    else:
        if figures["identical_trials"]:
            lines.append(f"note: {figures['note']}")
        for label, r in figures["per_start"].items():
            ratio = f", {r['median_time_ratio_to_oracle']}x the oracle's {r['oracle_median_time_s']} s" if "oracle" in figures else ""
            lines.append(f"start {label}: success {r['n_success']}/{r['n_trials']}, median {r['median_time_s']} s{ratio}, "
                         f"fell {r['n_fell']}, median final distance {r['median_final_distance_m']} m")
        ratio = f" ({figures['median_time_ratio_to_oracle']}x the privileged oracle's)" if "oracle" in figures else ""
        lines.append(f"overall: {figures['success_rate']:.0%} success, median {figures['median_time_s']} s{ratio}, "
                     f"{figures['wall_time_s']} s wall")
        if args.out:
            print(f"wrote {', '.join(figures['files'].values())}", file=sys.stderr)
    return 0, lines


@checked_command
def _record(args: argparse.Namespace) -> tuple[int, list[str]]:
    lines: list[str] = []
    from teleop import recording
    from teleop.demonstrators import HUMAN_REACTION_S, ExpertDemonstrator, NoviceDemonstrator

    spec = {**_world(args.world), "params": parse_params(args.param)}
    if args.demonstrator == "expert":
        demonstrator = ExpertDemonstrator(reaction_s=HUMAN_REACTION_S if args.reaction_s is None else args.reaction_s)
    else:
        demonstrator = NoviceDemonstrator(reaction_s=0.6 if args.reaction_s is None else args.reaction_s, error_rate=args.error_rate,
                                          seed=args.seed)
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp, Progress(console=Console(stderr=True), transient=True) as progress:
        library = args.library or str(Path(tmp) / "library.json")
        demo = recording.record(args.recipe, world=spec, library=library, demonstrator=demonstrator, journal_dir=args.journal_dir,
                                on_tick=_tick_bar(progress, recording.MAX_DEMO_S, worlds.tick_s(spec)))
    duration = demonstration.duration_s(demo)
    if duration > recording.MAX_DEMO_S:
        raise CommandError(f"the {args.recipe} demonstration took {duration:.1f} s of simulated time, more than {recording.MAX_DEMO_S} s")
    demonstration.write(args.out, demo)
    out = {"out": args.out, "recipe": args.recipe, "world": spec, "simulated_s": round(duration, 1),
           "phases": [{"name": p["name"], "n_examples": p["n_examples"], "n_directives": sum(e["op"] == "direct" for e in p["events"])} for p in demo["phases"]],
           "wall_time_s": round(time.perf_counter() - t0, 2)}
    if args.json:
        lines.append(json.dumps(out))
    else:
        for p in out["phases"]:
            lines.append(f"{p['name']}: {p['n_examples']} examples from {p['n_directives']} directives")
        lines.append(f"wrote {args.out}: {out['simulated_s']} s simulated, {out['wall_time_s']} s wall")
    return 0, lines


def add_cluster_arguments(p: argparse.ArgumentParser) -> None:
    """``--jobs`` and ``--scheduler``, as every command that runs trials takes them."""
    p.add_argument("--jobs", type=int, default=-1, help="worker processes (-1: one per core)")
    p.add_argument("--scheduler", metavar="ADDR", help="run the trials on this Dask scheduler (tcp://host:8786) instead")


@checked_command
def _export(args: argparse.Namespace) -> tuple[int, list[str]]:
    from teleop import export

    if args.format not in export.FORMATS:
        raise CommandError(f"--format: {args.format!r} is not a format hfa exports; formats: {list(export.FORMATS)}")
    t0 = time.perf_counter()
    out = export.export_minari(args.demo, out=args.out, dataset_id=args.id, progress=True)
    out["wall_time_s"] = round(time.perf_counter() - t0, 2)
    if args.json:
        return 0, [json.dumps(out)]
    return 0, [f"wrote {out['dataset_id']} ({out['episodes']} episodes, {out['steps']} steps, {out['n_actions']} actions, "
               f"environment {out['env_id']}) to {out['path']}"]


def add_replay_parser(subparsers) -> None:
    """Register ``hfa replay``."""
    p = subparsers.add_parser("replay", help="replay a demonstration in the simulator and save what it teaches")
    p.add_argument("demo", help="the demonstration file (JSON)")
    p.add_argument("--library", required=True, help="library file to save the automata to (and read used ones from)")
    p.add_argument("--save", metavar="NAME", help="name for the last phase's automaton (default: the recorded name)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_replay)


def add_eval_parser(subparsers) -> None:
    """Register ``hfa eval``."""
    p = subparsers.add_parser("eval", help="run a library automaton from start poses; success and time to reach")
    p.add_argument("name", help="the automaton")
    p.add_argument("--library", required=True, help="the library file")
    p.add_argument("--world", help="world id (`hfa worlds` lists them; default: the world the automaton's library entry names, "
                                   f"or {DEFAULT_WORLD} if it names none)")
    p.add_argument("--demo", help="take the world and its parameters from this demonstration file instead")
    p.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                   help="world parameter (JSON value), e.g. servo_noise=true; the humanoid gets pixel_noise_sd=12 unless given "
                        "(pixel_noise_sd=0 and no servo noise: one trial per start, the trials would be identical)")
    p.add_argument("--starts", default="1,2,3", help='the world\'s starts: "1,2,3", "random" (drawn from each seed), names, or "x,y,yaw;x,y,yaw"')
    p.add_argument("--trials", type=int, default=10, help="trials per start pose")
    p.add_argument("--time-limit", type=float, default=120.0, help="simulated seconds per trial")
    p.add_argument("--goal", choices=evaluation.GOALS, default="reach",
                   help="reach: success is reaching the ball; stop: standing still for 2 s within --stop-band of it")
    p.add_argument("--stop-band", default="0.15,0.40", help="goal stop: MIN,MAX distance from the ball in metres")
    p.add_argument("--seed", type=int, default=0, help="seed of the first trial (trial i: seed + i)")
    add_cluster_arguments(p)
    p.add_argument("--oracle", action=argparse.BooleanOptionalAction, default=None,
                   help="also run the privileged ground-truth controller and report median_time_ratio_to_oracle "
                        "(default: where the task has one, reaching the ball on the humanoid)")
    p.add_argument("--oracle-controller", metavar="MODULE:CLASS",
                   help="time this privileged controller as the oracle instead of the world's own "
                        "(e.g. humanoid.oracle:ArcServoOracle, which may also walk on arcs)")
    p.add_argument("--out", help="directory for trials.json, trials.csv and time_to_reach.png")
    p.add_argument("--json", action="store_true", help="print one JSON object (without the per-trial list)")
    p.set_defaults(func=_eval)


def add_record_parser(subparsers) -> None:
    """Register ``hfa record-demo``."""
    from teleop.recording import RECIPES

    p = subparsers.add_parser("record-demo", help="record a shipped demonstration with the scripted expert")
    p.add_argument("recipe", choices=sorted(RECIPES))
    p.add_argument("--out", required=True, help="the demonstration file to write")
    p.add_argument("--world", default=DEFAULT_WORLD, help=f"world id (`hfa worlds` lists them; default: {DEFAULT_WORLD})")
    p.add_argument("--param", action="append", default=[], metavar="KEY=VALUE", help="world parameter (JSON value)")
    p.add_argument("--demonstrator", choices=["expert", "novice"], default="expert", help="who teaches the servo (default: expert)")
    p.add_argument("--reaction-s", type=float, help="the demonstrator's reaction delay (default: expert 0.3 s, novice 0.6 s)")
    p.add_argument("--error-rate", type=float, default=0.2, help="novice: probability that a due press goes wrong")
    p.add_argument("--seed", type=int, default=0, help="novice: seed of the mistakes")
    p.add_argument("--library", help="also keep the taught automata in this library (default: a temporary one)")
    p.add_argument("--journal-dir", help="journal each phase to DIR/NAME.jsonl")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_record)


def add_export_parser(subparsers) -> None:
    """Register ``hfa export``."""
    p = subparsers.add_parser("export", help="write a demonstration's episodes as an offline dataset (Minari)")
    p.add_argument("demo", help="the demonstration file (JSON)")
    p.add_argument("--format", required=True, help="the dataset format: minari")
    p.add_argument("--out", help="the datasets root to write under (default: $MINARI_DATASETS_PATH, else ~/.minari/datasets)")
    p.add_argument("--id", help="the dataset id (default: hfa/<demo file name>-v0)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_export)
