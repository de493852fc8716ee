"""``hfa panel``: teach the robot in a browser, the paper's WiiMote as a viser web panel.

Starts a registered world (``--world ID``: the humanoid on the ball field by default, the toy,
DoorKey, an AutonoMouse world, any world of ``hfa worlds``) and serves the panel, on loopback
unless told otherwise. The panel knows no simulator: its 3D scene, images and ground-truth
readouts come from the world's optional interfaces (:class:`hfa.world.Views`,
:class:`hfa.world.GroundTruth`). Everything it does goes through :class:`teleop.session.Session`,
so what works in a script works in the browser. viser callbacks only enqueue commands
(:mod:`teleop.panel_gui`); :meth:`Panel.run`, on the main thread, is the control loop that owns
the robot: it drains the queue, ticks the session at the chosen speed and refreshes the views.
Every directive is in the journal before it is acknowledged, so killing the server loses none,
and the next start offers to resume. The server lets in only requests with the start's token and
WebSockets from its own origin (:mod:`teleop.panel_gate`); it prints the address to open.
"""

from __future__ import annotations

import argparse
import queue
import signal
import sys
import threading
import time
import traceback
from collections import deque
from pathlib import Path

from hfa.errors import LibraryError
from hfa.library import Library
from teleop.panel_commands import Commands
from teleop.panel_diagram import diagram_svg, tree_markdown
from teleop.panel_gate import LOOPBACK, Guard, guarded_server
from teleop.panel_gui import Controls, first_automaton, start_labels
from teleop.panel_library import LibraryOps, feature_choices
from hfa.world import GroundTruth
from teleop.panel_scene import FollowCamera, SceneView
from teleop.panel_views import FeaturePlots, frame_views
from teleop.session import choices
from teleop.worlds import KIND_IDS, check_spec, make_world

FRAME_S = 0.1
"""Wall seconds between two refreshes of the views."""
TRAIL = 8
"""How many of the latest states the status line lists (a state held for one tick still shows)."""
BUDGET_S = 300.0
"""The paper's novices had 5 minutes of training; the status line counts simulated time against it."""


class Panel:
    """The control loop: views of the world and the session, and the commands queued by the page."""

    def __init__(self, server, world, world_spec: dict, *, library: Path, journal: Path, seed: int = 0) -> None:
        self.server, self.world = server, world
        self.queue: queue.SimpleQueue = queue.SimpleQueue()
        self.trail: deque[str] = deque(maxlen=TRAIL)
        self.beat = time.monotonic()
        offer, world_spec = choices(world), check_spec(world_spec)
        self.controls = Controls(server, self.enqueue, behaviours=offer["atomic"], features=list(feature_choices(world)),
                                 starts=start_labels(world), first=first_automaton(world, world_spec))
        self.scene, self.follow = SceneView(server, world), FollowCamera()
        with self.controls.live:
            self.plots = FeaturePlots(server.gui, [f for f in world.features if not f.parameters], tick_s=world.tick_s)
        with self.controls.cameras:
            self.cameras = frame_views(server, world)
        self.controls.cameras.visible = self.cameras is not None
        self._shown: dict[str, str] = {}
        library_ops = LibraryOps(library, self.controls, world)
        self.commands = Commands(self.controls, library_ops, world, world_spec, journal=journal, seed=seed)
        self._follow_world()

    def enqueue(self, op: str, **args) -> None:
        """What every callback does: hand a command to the control loop."""
        self.queue.put((op, args))

    def alive(self) -> dict:
        """For the page: how long ago the loop last went round."""
        return {"loop_age_s": round(time.monotonic() - self.beat, 1)}

    def run(self, stop: threading.Event) -> None:
        """Carry out commands, tick and refresh until ``stop`` is set; no error in a command or a tick ends it."""
        cmd = self.commands
        due = shown = time.monotonic()
        while not stop.is_set():
            self.beat = now = time.monotonic()
            while not self.queue.empty():
                cmd.do(*self.queue.get())
                self._guarded(self._follow_world)
                self._track()
            cmd.settle(now)
            if cmd.session is not None and (cmd.one_step or not cmd.paused and now >= due):
                cmd.one_step = False
                self._guarded(self._tick)
                due = max(due + self.world.tick_s / cmd.speed, now)
            if now - shown >= FRAME_S:
                self._guarded(self._show, pause=False)
                shown = now
            stop.wait(max(0.0, min(due, shown + FRAME_S) - time.monotonic()))

    def _guarded(self, step, *, pause: bool = True) -> None:
        """Run one part of the loop; a failure is shown in the page and the loop goes on.

        A failure in a tick or a command's aftermath pauses the clock (the episode may be
        inconsistent); one in refreshing the views does not: a picture that failed to send once
        (viser 1.1 can raise from a call made off its event loop) must not end an episode.
        """
        try:
            step()
        except Exception as exc:
            what = "paused by an error in the control loop" if pause else "a view failed to refresh (the clock runs on)"
            said = f"**{what}:** {type(exc).__name__}: {exc}"
            if self.controls.sim_note.content != said:  # once per error, not ten times a second
                traceback.print_exc()
                self.controls.sim_note.content = said
            if pause:
                self.commands.paused = True

    def _tick(self) -> None:
        cmd = self.commands
        if cmd.watching is not None and not cmd.play():
            return
        cmd.session.step()
        self._track()
        self.plots.add(self.world.time_s, self.world.observe())
        cmd.check_end()
        cmd.check_finished()

    def _follow_world(self) -> None:
        """After a command reset or rebuilt the world: redraw it, start the trail afresh."""
        if self.commands.world_changed:
            self.commands.world_changed = False
            self.trail.clear()
            self.scene.rebuild()
            self.follow.reset()

    def _track(self) -> None:
        session = self.commands.session
        if session is not None and (not self.trail or self.trail[-1] != session.state):
            self.trail.append(session.state)

    def _set(self, handle, key: str, content: str) -> None:
        """Send ``content`` only when it changed (every send is a message to every tab)."""
        if self._shown.get(key) != content:
            handle.content, self._shown[key] = content, content

    def _show(self) -> None:
        self._guarded(self._show_session, pause=False)  # first: the status and the diagram show even if a view below fails
        c = self.controls
        self.scene.update()
        focus = self.scene.focus()
        if c.follow.value and focus is not None:
            self.follow.update(self.server.get_clients(), focus)
        else:
            self.follow.reset()
        if self.cameras is not None:
            self.cameras.update()
        self.plots.update()

    def _show_session(self) -> None:
        c, cmd = self.controls, self.commands
        if cmd.session is None:
            self._set(c.status, "status", "No session yet: resume the earlier one or start a new one.")
            return
        snap, auto = cmd.session.snapshot(), cmd.session.automaton
        c.show_mode(snap["mode"])
        self._set(c.diagram, "svg", diagram_svg(tuple(snap["states"]), snap["state"], auto.examples,
                                                snap["distribution"] if auto.fitted else {}, snap["mode"]))
        self._set(c.tree_md, "tree", tree_markdown(auto, snap["state"]))
        run = "paused" if cmd.paused else f"{cmd.speed:g}× real time"
        self._set(c.status, "status", (
            f"**{snap['name']}** · {snap['mode']} · state **{snap['state']}** · t = {snap['time_s']:.1f} s · episode {snap['episode']} · {run}\n\n"
            f"{clock_line(cmd.session, self.world.tick_s, dropped=len(cmd.dropped))}\n\n"
            f"latest states: {' → '.join(self.trail)}\n\n{cmd.ended or self._truth()}"))

    def _truth(self) -> str:
        """Ground truth for the person watching (the automaton never sees it)."""
        if not isinstance(self.world, GroundTruth):
            return "(this world gives no ground truth)"
        progress = self.world.truth().progress
        return "" if progress is None else f"{progress:.2f} from the goal (ground truth)"


def clock_line(session, tick_s: float, *, dropped: int = 0, budget_s: float = BUDGET_S) -> str:
    """The session's clock against the paper's training budget, and what has been taught (less what was just dropped)."""
    used_s = session.tick * tick_s
    n_directives = sum(r["op"] == "direct" for r in session.records)
    left = f"{_mmss(budget_s - used_s)} left" if used_s <= budget_s else f"{_mmss(used_s - budget_s)} over"
    return (f"session clock {_mmss(used_s)} of the {_mmss(budget_s)} budget ({left}) · "
            f"{len(session.automaton.examples) - dropped} examples · {n_directives} directives")


def _mmss(seconds: float) -> str:
    return f"{int(seconds // 60)}:{int(seconds % 60):02d}"


def _interrupt(signum, frame) -> None:
    raise KeyboardInterrupt


def main(*, host: str = "127.0.0.1", port: int = 8080, library: str = "hfa-library.json", journal: str | None = None,
         world: str = "humanoid", seed: int = 0, load: str | None = None, watch: str | None = None) -> int:
    """Serve the panel until interrupted (Ctrl-C or SIGTERM); print the address to open, token included."""
    library_path = Path(library).absolute()
    journal_path = Path(journal) if journal else library_path.with_name(library_path.stem + ".journal.jsonl")
    try:
        spec = check_spec({"id": KIND_IDS.get(world, world), "params": {}}, "--world")
    except ValueError as exc:  # an unknown id: the message lists the known ones
        print(f"hfa panel: {exc}", file=sys.stderr)
        return 2
    if load is not None:  # refused before serving: in the page the message would go unseen by whoever typed the command
        try:
            if not library_path.is_file():
                raise LibraryError(f"{library_path}: no such library file")
            Library(library_path).entry(load)
        except LibraryError as exc:  # names the file and the automata it has
            print(f"hfa panel: --load {load}: {exc}", file=sys.stderr)
            return 2
    sim = make_world(spec)
    panel: Panel | None = None
    guard = Guard(host=host, alive=lambda: panel.alive() if panel is not None else {"loop_age_s": 0.0})
    server = guarded_server(guard, host=host, port=port)
    server.scene.set_up_direction("+z")
    stop = threading.Event()
    # SIGTERM ends the panel like Ctrl-C. The handler must not set ``stop``: it runs on the main
    # thread, which may be inside ``stop.wait()`` holding the event's lock (a deadlock).
    signal.signal(signal.SIGTERM, _interrupt)
    try:
        panel = Panel(server, sim, spec, library=library_path, journal=journal_path, seed=seed)
        if load is not None:
            panel.enqueue("load", name=load, purpose="train")
        if watch is not None:
            panel.enqueue("watch", path=watch)
        where = "" if host in LOOPBACK else f" (listening on {host}; anyone with this address and token can drive the robot)"
        print(f"hfa panel: open {guard.url()}{where}", flush=True)
        panel.run(stop)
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
    p.add_argument("--world", default="humanoid", metavar="ID",
                   help="a registered world id (hfa worlds lists them), or humanoid or toy; default humanoid")
    p.add_argument("--seed", type=int, default=0, help="seed of the first episode")
    p.add_argument("--load", metavar="NAME", help="reopen the library's automaton NAME for more training at start")
    p.add_argument("--watch", metavar="DEMO", help="play a recorded demonstration (demos/*.json) in the page at start")
    p.set_defaults(func=lambda a: main(host=a.host, port=a.port, library=a.library, journal=a.journal, world=a.world, seed=a.seed,
                                       load=a.load, watch=a.watch))


if __name__ == "__main__":
    parser = argparse.ArgumentParser(prog="python -m teleop.panel")
    add_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["panel", *sys.argv[1:]])
    sys.exit(args.func(args))
