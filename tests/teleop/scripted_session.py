"""A scripted teleop session in the toy world, run as a subprocess by the journal crash test.

``python scripted_session.py JOURNAL LIBRARY [--resume] [--pace-s S]`` teaches the ball servo with
the expert demonstrator, journaling to JOURNAL; with ``--resume`` it resumes the journal and
finishes the plan. It prints ``tick N`` after every tick (flushed), so the test knows where it is.
"""

from __future__ import annotations

import argparse
import sys
import time

from teleop import Journal, Session, resume
from teleop.demonstrators import NoviceDemonstrator
from teleop.recording import BALL_SERVO_FEATURES, BALL_SERVO_STATES
from teleop.script import Episode, run

WORLD = {"kind": "toy", "params": {}}
PLAN = [Episode(seed=31, start=1, time_limit_s=40.0), Episode(seed=32, start=2, time_limit_s=40.0),
        Episode(seed=33, start=3, test=True, time_limit_s=40.0), Episode(seed=34, start=2, test=True, time_limit_s=40.0)]
DEMONSTRATOR = NoviceDemonstrator(reaction_s=0.4, error_rate=0.15, seed=7)


def session(journal: str | None, library: str) -> Session:
    """A fresh session of the plan (journaled if ``journal`` is given)."""
    from teleop.worlds import make_world

    observers = [Journal(journal)] if journal else []
    return Session(make_world(WORLD), name="servo", states=BALL_SERVO_STATES, features=BALL_SERVO_FEATURES, library=library,
                   seed=PLAN[0].seed, start=PLAN[0].start, world_spec=WORLD, observers=observers)


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("journal")
    p.add_argument("library")
    p.add_argument("--resume", action="store_true")
    p.add_argument("--pace-s", type=float, default=0.0)
    args = p.parse_args()
    if args.resume:
        s, report = resume(args.journal)
        print(f"resumed {report}", flush=True)
    else:
        s = session(args.journal, args.library)

    def on_tick(s: Session) -> None:
        print(f"tick {s.tick}", flush=True)
        time.sleep(args.pace_s)

    run(s, DEMONSTRATOR, PLAN, on_tick=on_tick)
    s.close()
    print("finished", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
