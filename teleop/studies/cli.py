"""``hfa study novices|hierarchy``: the paper's studies from the command line (entry point ``study``)."""

from __future__ import annotations

import argparse
import json

from hfa.learners.tree import CV
from hfa.registry import parse_params
from teleop import recording, worlds
from teleop.cli import add_cluster_arguments, checked_command
from teleop.studies import hierarchy, novices, report


@checked_command
def _novices(args: argparse.Namespace) -> tuple[int, list[str]]:
    figures = novices.novices(n_demonstrators=args.demonstrators, minutes=args.minutes, starts=worlds.parse_starts(args.starts),
                              trials=args.trials, time_limit_s=args.time_limit, seed=args.seed, world_params=parse_params(args.param),
                              learner=parse_params(args.learner, "--learner", words=(CV,)), compensate=args.compensate, cloning=args.cloning, arcs=args.arcs,
                              oracle_controller=args.oracle_controller, n_jobs=args.jobs, scheduler=args.scheduler,
                              progress=True)
    if args.out:
        figures["files"] = report.write_novices(figures, args.out)
    return 0, [json.dumps(report.without_trials(figures))] if args.json else report.novices_lines(figures)


@checked_command
def _hierarchy(args: argparse.Namespace) -> tuple[int, list[str]]:
    figures = hierarchy.hierarchy(n_demonstrators=args.demonstrators, starts=worlds.parse_starts(args.starts), trials=args.trials,
                                  time_limit_s=args.time_limit, seed=args.seed, world_params=parse_params(args.param),
                                  compensate=args.compensate, teacher=args.teacher, n_jobs=args.jobs, scheduler=args.scheduler, progress=True)
    if args.out:
        figures["files"] = report.write_hierarchy(figures, args.out)
    return 0, [json.dumps(report.without_trials(figures))] if args.json else report.hierarchy_lines(figures)


def _common(p: argparse.ArgumentParser, *, starts: str, trials: int, time_limit: float) -> None:
    p.add_argument("--demonstrators", type=int, default=5, help="how many simulated people teach (default: 5)")
    p.add_argument("--starts", default=starts, help=f'evaluation start poses: "1,2,3" or "x,y,yaw;x,y,yaw" (default: {starts})')
    p.add_argument("--trials", type=int, default=trials, help=f"evaluation trials per start pose (default: {trials})")
    p.add_argument("--time-limit", type=float, default=time_limit, help=f"simulated seconds per trial (default: {time_limit:g})")
    p.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                   help="humanoid parameter (JSON value) on top of the camera noise pixel_noise_sd=12, e.g. servo_noise=true")
    p.add_argument("--compensate", action=argparse.BooleanOptionalAction, default=False,
                   help="sessions compensate each person's measured reaction time in the examples (default: no; "
                        "it helped in neither study, docs/studies.md)")
    p.add_argument("--seed", type=int, default=0, help="seed of the demonstrators and of the first trial (trial i: seed + i)")
    add_cluster_arguments(p)
    p.add_argument("--out", help="directory for the figures (JSON, PNG)")
    p.add_argument("--json", action="store_true", help="print one JSON object (without the per-trial lists)")


def add_parser(subparsers) -> None:
    """Register ``hfa study``."""
    study = subparsers.add_parser("study", help="the paper's studies: novices, hierarchy")
    sub = study.add_subparsers(dest="study", required=True)
    p = sub.add_parser("novices", help="N simulated demonstrators teach ball servoing in a few minutes; Fig. 5, ratios to the oracle")
    _common(p, starts=worlds.starts_text(novices.STUDY_STARTS), trials=10, time_limit=90.0)
    p.add_argument("--minutes", type=float, default=5.0, help="each demonstrator's budget of simulated training time (default: 5)")
    p.add_argument("--learner", action="append", default=[], metavar="KEY=VALUE",
                   help="transition-learner parameter for the sessions, e.g. min_samples_leaf=2, ccp_alpha=0.01 or ccp_alpha=cv "
                        "(pruning chosen by cross-validation)")
    p.add_argument("--cloning", action=argparse.BooleanOptionalAction, default=True,
                   help="also evaluate behaviour cloning (stateless tree, MLP) on the same examples (default: yes)")
    p.add_argument("--arcs", action=argparse.BooleanOptionalAction, default=False,
                   help="forwardL and forwardR walk on arcs toward the ball's side (default: no, straight as in the paper)")
    p.add_argument("--oracle-controller", metavar="MODULE:CLASS",
                   help="time another privileged controller as the oracle, e.g. humanoid.oracle:ArcServoOracle for --arcs")
    p.set_defaults(func=_novices)
    p = sub.add_parser("hierarchy", help="approach-and-stop as a hierarchy against one monolithic automaton")
    _common(p, starts="1,2,3", trials=5, time_limit=90.0)
    p.add_argument("--teacher", choices=recording.TEACHERS, default="faultless",
                   help="who teaches the top level and the monolithic automaton by the stop rule: a faultless expert at the person's "
                        "reaction time (default) or the person, mistakes and all")
    p.set_defaults(func=_hierarchy)
