"""``hfa panel``: teach the robot in a browser, the paper's WiiMote as a viser web panel.

Starts the simulated humanoid on the ball field (or the toy world) and serves the panel, on
loopback unless told otherwise. Everything it does goes through :class:`teleop.session.Session`,
so what works in a script works in the browser. viser callbacks only enqueue commands
(:mod:`teleop.panel_gui`); :meth:`Panel.run`, on the main thread, is the control loop that owns
the robot: it drains the queue, ticks the session at the chosen speed and refreshes the views.
Every directive is in the journal before it is acknowledged, so killing the server loses none,
and the next start offers to resume.
"""

from __future__ import annotations

import argparse
from collections import deque
import queue
import signal
import sys
import threading
import time
import traceback
from pathlib import Path

from hfa.behaviors.atomic import ATOMIC
from hfa.errors import Error
from teleop.panel_diagram import diagram_svg
from teleop.panel_gui import DEFAULT_STATES, Controls
from teleop.panel_library import LibraryOps, parse_states
from teleop.panel_scene import FollowCamera, make_scene
from teleop.panel_views import CameraViews, FeaturePlots, has_cameras

FRAME_S = 0.1
"""Wall seconds between two refreshes of the views."""
TRAIL = 8
"""How many of the latest states the status line lists (a state held for one tick still shows)."""
LOOPBACK = ("127.0.0.1", "localhost", "::1")


class Panel:
    """The control loop and the commands it carries out, over one session at a time."""

    def __init__(self, server, world, world_spec: dict, *, library: Path, journal: Path, seed: int = 0) -> None:
        from teleop.journal import Journal

        self.server, self.world, self.world_spec, self.seed = server, world, world_spec, seed
        self.journal_path, self._journal = journal, Journal
        self.commands: queue.SimpleQueue = queue.SimpleQueue()
        self.session = None
        self.paused, self.speed, self.blamed, self.message = False, 1.0, [], ""
        self.trail: deque[str] = deque(maxlen=TRAIL)
        features = [f.name for f in world.features]
        self.controls = Controls(server, self.enqueue, behaviours=sorted(ATOMIC), features=features)
        self.library = LibraryOps(library, self.controls)
        self.scene, self.follow = make_scene(server, world), FollowCamera()
        with self.controls.live:
            self.plots = FeaturePlots(server.gui, world.features, tick_s=world.tick_s)
        with self.controls.cameras:
            self.cameras = CameraViews(server.gui, world) if has_cameras(world) else None
        self.controls.cameras.visible = self.cameras is not None
        self._shown_svg = None
        if journal.exists():
            self.controls.resume.visible = True
            self.controls.resume_md.content = f"A journal from an earlier run is at `{journal}`. Resume it, or start anew (it is kept)."
        else:
            self._op_create(name="ball_servo", states=DEFAULT_STATES, features=["ball_x", "ball_visible"])

    def enqueue(self, op: str, **args) -> None:
        """What every callback does: hand a command to the control loop."""
        self.commands.put((op, args))

    # -- the loop ------------------------------------------------------------------------------
    def run(self, stop: threading.Event) -> None:
        """Carry out commands, tick and refresh until ``stop`` is set."""
        due = shown = time.monotonic()
        while not stop.is_set():
            while not self.commands.empty():
                self._do(*self.commands.get())
                self._track()
            now = time.monotonic()
            if self.session is not None and not self.paused and now >= due:
                self.session.step()
                self._track()
                self.plots.add(self.world.time_s, self.world.observe())
                due = max(due + self.world.tick_s / self.speed, now)
            if now - shown >= FRAME_S:
                self._show()
                shown = now
            stop.wait(max(0.0, min(due, shown + FRAME_S) - time.monotonic()))

    def _do(self, op: str, args: dict) -> None:
        self.message = ""
        try:
            getattr(self, f"_op_{op}")(**args)
        except (Error, ValueError, KeyError, OSError) as exc:
            self.message = f"**{op} refused:** {exc}"
        except Exception as exc:  # keep serving; the page shows what went wrong
            traceback.print_exc()
            self.message = f"**{op} failed:** {type(exc).__name__}: {exc}"

    def _track(self) -> None:
        if self.session is not None and (not self.trail or self.trail[-1] != self.session.state):
            self.trail.append(self.session.state)

    def _show(self) -> None:
        c = self.controls
        self.scene.update()
        if c.follow.value:
            self.follow.update(self.server.get_clients(), self.scene.robot_pose())
        else:
            self.follow.reset()
        if self.cameras is not None:
            self.cameras.update()
        self.plots.update()
        if self.session is None:
            c.status.content = "No session yet: resume the earlier one or start a new one." + self._note()
            return
        snap = self.session.snapshot()
        auto = self.session.automaton
        svg = diagram_svg(tuple(snap["states"]), snap["state"], auto.examples, snap["distribution"] if auto.fitted else {}, snap["mode"])
        if svg != self._shown_svg:
            c.diagram.content, self._shown_svg = svg, svg
        run = "paused" if self.paused else f"{self.speed:g}× real time"
        c.status.content = (f"**{snap['name']}** · {snap['mode']} · state **{snap['state']}** · t = {snap['time_s']:.1f} s · "
                            f"episode {snap['episode']} · {snap['n_examples']} examples · {run}\n\n"
                            f"latest states: {' → '.join(self.trail)}" + self._note())

    def _note(self) -> str:
        return f"\n\n{self.message}" if self.message else ""

    # -- sessions ------------------------------------------------------------------------------
    def _start(self, session) -> None:
        """Make ``session`` the panel's, journaled to a fresh journal (an old one is kept aside)."""
        if self.journal_path.exists():
            n = 1
            while (kept := self.journal_path.with_suffix(f".{n}{self.journal_path.suffix}")).exists():
                n += 1
            self.journal_path.rename(kept)
        session.subscribe(self._journal(self.journal_path), past=True)
        self._switch(session)

    def _switch(self, session) -> None:
        if self.session is not None:
            self.session.close()
        self.session, self.blamed = session, []
        self.trail.clear()
        self.controls.resume.visible = False
        self.controls.set_states(session.state_names)
        self.controls.save.label = f"Save {session.name!r} to the library"
        self.controls.blame_md.visible = self.controls.accept_blame.visible = False
        self.scene.rebuild()

    def _new_session(self, **kwargs):
        from teleop.session import Session

        return Session(self.world, library=self.library.path, seed=self.seed, start=1, world_spec=self.world_spec, **kwargs)

    def _op_create(self, *, name: str, states: str, features: list[str]) -> None:
        self._start(self._new_session(name=name.strip(), states=parse_states(states), features=features))

    def _op_load(self, *, name: str, purpose: str) -> None:
        from teleop.session import Session

        session = Session.reopen(self.world, library=self.library.path, name=name, seed=self.seed, start=1, world_spec=self.world_spec)
        self._start(session)
        if purpose == "test":
            session.test()

    def _op_resume(self) -> None:
        from teleop.journal import resume

        session, report = resume(self.journal_path, world=self.world, library=self.library.path)
        self._switch(session)
        self.message = str(report)

    def _op_fresh(self) -> None:
        self._op_create(name="ball_servo", states=DEFAULT_STATES, features=["ball_x", "ball_visible"])

    # -- directives ----------------------------------------------------------------------------
    def _session(self):
        if self.session is None:
            raise Error("there is no session yet: resume the earlier one or start a new one")
        return self.session

    def _op_direct(self, *, state: str) -> None:
        self._session().direct(state)
        self.controls.blame_md.visible = self.controls.accept_blame.visible = False

    def _op_test(self) -> None:
        self._session().test()

    def _op_train(self) -> None:
        self._session().train()

    def _op_toggle(self) -> None:
        session = self._session()
        if session.mode == "testing":
            session.train()
        else:
            session.test()

    def _op_undo(self) -> None:
        removed = self._session().undo(1)
        self.message = f"undid the last directive ({len(removed)} examples removed)"

    def _op_wrong(self) -> None:
        """Pause at the mistake and offer the examples behind it; the next state pressed is the correction."""
        session = self._session()
        last = session.snapshot()["last_transition"]
        if last is None:
            raise Error("the automaton has made no transition of its own to blame (switch to test first)")
        self.paused, self.blamed = True, session.blame()
        lines = [f"- {e.kind} at t = {e.time_s:.1f} s: {e.state} → {e.next_state} with "
                 + ", ".join(f"{k}={v:.0f}" if isinstance(v, float) else f"{k}={v}" for k, v in e.features.items())
                 for e in self.blamed[:5]]
        c = self.controls
        c.blame_md.content = (f"**Wrong: {last['from']} → {last['to']}.** Paused. Press the state it should have gone to "
                              f"(a correction), then resume. The examples behind the mistake, nearest first:\n\n"
                              + ("\n".join(lines) if lines else "none (no example of this leaf has that label)"))
        c.blame_md.visible = True
        c.accept_blame.visible = bool(self.blamed)
        c.accept_blame.label = f"Drop the {min(len(self.blamed), 5)} suggested examples"

    def _op_forget(self) -> None:
        self._session().forget(self.blamed[:5])
        self.message = f"dropped {min(len(self.blamed), 5)} examples"
        self.blamed = []
        self.controls.accept_blame.visible = False

    def _op_reset(self, *, start: int) -> None:
        session = self._session()
        session.reset(seed=self.seed + session.episode + 1, start=start)
        self.trail.clear()
        self.scene.rebuild()
        self.follow.reset()

    def _op_pause(self) -> None:
        self.paused = not self.paused

    def _op_speed(self, *, factor: float) -> None:
        self.speed = float(factor)

    # -- library -------------------------------------------------------------------------------
    def _op_save(self) -> None:
        self._session().save()
        self.library.refresh()
        self.message = f"saved {self.session.name!r} to {self.library.path}"

    def _op_delete(self, *, name: str) -> None:
        self.library.delete(name)

    def _op_download(self, *, client) -> None:
        self.library.download(client)

    def _op_upload(self, *, filename: str, content: bytes) -> None:
        self.library.upload(filename, content)


def exposure_warning(host: str, port: int) -> str | None:
    """The warning for listening beyond loopback: the panel has no authentication."""
    if host in LOOPBACK:
        return None
    return (f"warning: the panel has no authentication; anyone who can reach {host}:{port} can drive the robot "
            "and change the library")


def main(*, host: str = "127.0.0.1", port: int = 8080, library: str = "hfa-library.json", journal: str | None = None,
         world: str = "humanoid", seed: int = 0) -> int:
    """Serve the panel until interrupted (Ctrl-C or SIGTERM)."""
    import viser

    from teleop.worlds import make_world

    warning = exposure_warning(host, port)
    if warning:
        print(warning, file=sys.stderr)
    library_path = Path(library).absolute()
    journal_path = Path(journal) if journal else library_path.with_name(library_path.stem + ".journal.jsonl")
    spec = {"kind": world, "params": {}}
    sim = make_world(spec)
    server = viser.ViserServer(host=host, port=port)
    server.scene.set_up_direction("+z")
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    try:
        Panel(server, sim, spec, library=library_path, journal=journal_path, seed=seed).run(stop)
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
    return 0


def add_parser(subparsers) -> None:
    """Register ``hfa panel``."""
    p = subparsers.add_parser("panel", help="train automata in a browser (a viser web panel over a teleop session)")
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (default: loopback only)")
    p.add_argument("--port", type=int, default=8080)
    p.add_argument("--library", default="hfa-library.json", help="the behaviour library file")
    p.add_argument("--journal", help="the session journal (default: LIBRARY's name + .journal.jsonl)")
    p.add_argument("--world", choices=["humanoid", "toy"], default="humanoid", help="the simulated world")
    p.add_argument("--seed", type=int, default=0, help="seed of the first episode")
    p.set_defaults(func=lambda a: main(host=a.host, port=a.port, library=a.library, journal=a.journal, world=a.world, seed=a.seed))


if __name__ == "__main__":
    parser = argparse.ArgumentParser(prog="python -m teleop.panel")
    add_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["panel", *sys.argv[1:]])
    sys.exit(args.func(args))
