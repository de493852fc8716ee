"""What the panel's commands do, carried out by the control loop between ticks, through the session.

Each command of :mod:`teleop.panel_gui` is a method ``_op_<name>`` here; :meth:`Commands.do`
runs one and turns a refusal, or any failure, into a message in the note beside the control that
was used, instead of an exception in the loop. Values from the page are checked here, whatever
the page let through. A new session is journaled from its first record; the journal of the
previous one is kept beside it (``journal.1.jsonl``, ...), never overwritten.

An episode ends, as an ``hfa eval`` trial does, when the world's ground truth says it succeeded
or failed (:func:`teleop.worlds.ended`: the ball reached, the robot fallen, the goal entered): the
clock pauses and the page keeps "success after N s" until the next reset. A world without ground
truth runs on until reset.
"""

from __future__ import annotations

import math
import time
import traceback
from pathlib import Path
from typing import Any

from hfa.automaton import FLAGS
from hfa.behaviors.atomic import ATOMIC
from hfa.errors import Error
from hfa.library import Library
from hfa.world import GroundTruth
from teleop import demonstration, evaluation, worlds
from teleop.errors import SessionError
from teleop.journal import Journal, resume
from teleop.panel_gui import RANDOM_START, first_automaton, start_labels
from teleop.panel_library import AUTOMATON, LibraryOps, add_state, check_targets, feature_choices, parse_states
from teleop.events import BEGIN_FIELDS
from teleop.session import Session

SPEEDS = (0.25, 4.0)
"""Slowest and fastest speed the loop runs at (simulated seconds per wall second)."""
SETTLE_S = 1.5
"""How long after the last keystroke a refused or clamped speed is corrected in its box."""
NOTES = {"direct": "drive_note", "test": "drive_note", "train": "drive_note", "toggle": "drive_note", "undo": "drive_note",
         "wrong": "drive_note", "forget": "drive_note", "resume": "drive_note", "fresh": "drive_note",
         "reset": "sim_note", "pause": "sim_note", "step": "sim_note", "speed": "sim_note", "save": "save_note",
         "load": "library_note", "delete": "library_note", "download": "library_note", "upload": "library_note",
         "create": "form_note", "add_state": "form_note", "describe": "form_note", "watch": "library_note"}
"""Which note, beside which controls, answers each command."""
DIRECTIVES = ("direct", "test", "train", "toggle", "undo", "wrong", "forget", "reset", "save", "step")
"""What a person may not do to a demonstration being played."""


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


class Commands:
    """The panel's session and run state, and the commands that change them.

    Attributes:
        session: The session being taught (None until one is started or resumed).
        paused, speed: Whether the clock runs, and how fast (simulated seconds per wall second).
        one_step: One tick is due although the clock is paused (the S key).
        start: The start R resets to (the last one chosen; the world's first named start at first,
            None for a world that draws its start from the seed).
        ended: How the episode ended (the outcome, "reached in N s" ...), or None while it runs.
        world_changed: Set when a command reset or rebuilt the world; the loop clears it.
        speed_box_due: When the Speed box is to be set to the speed run at (a refused or clamped value was typed), or None.
    """

    def __init__(self, controls, library: LibraryOps, world, world_spec: dict, *, journal: Path, seed: int) -> None:
        self.controls, self.library, self.world, self.world_spec = controls, library, world, worlds.check_spec(world_spec)
        self.journal_path, self.seed = journal, seed
        self.session: Session | None = None
        self.starts = start_labels(world)
        self.paused, self.speed, self.start, self.world_changed = False, 1.0, _start(self.starts[0]), False
        self.speed_box_due: float | None = None
        self.one_step = False  # set by "step": the loop runs one tick although paused
        self.blamed: list = []
        self.dropped: list = []  # dropped on "Drop", forgotten by the session at the next command unless U brings them back
        self.ended: str | None = None
        self.watching: list | None = None  # while a demonstration plays: its phases still to come, and this phase's events
        if journal.exists():
            controls.resume.visible = True
            controls.resume_md.content = f"A journal from an earlier run is at `{journal}`. Resume it, or start anew (it is kept)."
        else:
            self._op_fresh()

    def do(self, op: str, args: dict) -> None:
        """Carry out one command; its answer, a refusal or a failure goes to the note beside its controls."""
        note = getattr(self.controls, NOTES.get(op, "drive_note"))
        note.content = ""
        try:
            if self.watching is not None and op in DIRECTIVES:
                raise SessionError("a demonstration is playing: wait for its end, or start a new session (New automaton, or Resume)")
            if op != "undo":
                self._commit_drop()
            answer = getattr(self, f"_op_{op}")(**args)
            note.content = answer or ""
        except (Error, ValueError, KeyError, OSError) as exc:
            note.content = f"**{op} refused:** {exc}"
        except Exception as exc:  # keep serving; the page shows what went wrong, the terminal the traceback
            traceback.print_exc()
            note.content = f"**{op} failed:** {type(exc).__name__}: {exc}"

    # -- sessions ------------------------------------------------------------------------------
    def _start(self, session: Session) -> None:
        """Make ``session`` the panel's, journaled to a fresh journal (an old one is kept aside)."""
        if self.journal_path.exists():
            n = 1
            while (kept := self.journal_path.with_suffix(f".{n}{self.journal_path.suffix}")).exists():
                n += 1
            self.journal_path.rename(kept)
        session.subscribe(Journal(self.journal_path), past=True)
        self._switch(session)

    def _switch(self, session: Session) -> None:
        if self.session is not None:
            self.session.close()
        self.session, self.blamed, self.dropped, self.ended, self.watching = session, [], [], None, None
        self.controls.resume.visible = self.controls.confirm.visible = False
        self.controls.set_states(session.state_names)
        self._show_name()
        self._hide_blame()
        self.world_changed = True

    def _new_session(self, **kwargs) -> Session:
        return Session(self.world, library=self.library.path, seed=self.seed, start=self.start, world_spec=self.world_spec, **kwargs)

    def _op_create(self, *, name: str, states: str, features: list[str], learner: dict | None = None, confirmed: bool = True) -> str:
        parsed, settings, offered = parse_states(states), _learner(learner or {}), feature_choices(self.world)
        for state, ref in parsed.items():
            check_targets(ref.get("bindings", {}), self.world, f"state {state!r}")
        unknown = [f for f in features if f not in offered]
        if unknown:
            raise SessionError(f"features {unknown}: not features of this world; it has {list(offered)}")
        if self.session is not None and not confirmed:
            self.controls.confirm.visible = True
            return (f"This closes **{self.session.name}** ({_plural(len(self.session.automaton.examples), 'example')}; its journal is "
                    "kept). Save it first to keep it in the library. Press **Yes** to go on.")
        self._start(self._new_session(name=name.strip(), states=parsed, features=[offered[f] for f in features], learner=settings))
        return f"created **{self.session.name}**: {', '.join(parsed)}"

    def _op_add_state(self, *, text: str, name: str, behaviour: str, bindings: str = "") -> str:
        new_text, added = add_state(text, name, behaviour, bindings)
        bound = parse_states(new_text)[added].get("bindings", {})
        params = Library(self.library.path).entry(behaviour[len(AUTOMATON):])["parameters"] if behaviour.startswith(AUTOMATON) else []
        unbound, extra = [q for q in params if q not in bound], [q for q in bound if q not in params]
        if extra:
            raise SessionError(f"state {added!r}: {behaviour} has no parameter {extra[0]!r}; its parameters: {params}")
        if unbound:
            raise SessionError(f"state {added!r}: bind {', '.join(unbound)} of {behaviour} to one of the world's targets "
                               f"{list(self.world.targets)} (Bindings: {unbound[0]}={self.world.targets[0] if self.world.targets else 'TARGET'})")
        check_targets(bound, self.world, f"state {added!r}")
        self.controls.states.value = new_text
        how = f"{behaviour}, " + ", ".join(f"{k}={v}" for k, v in bound.items()) if bound else behaviour
        return f"added state **{added}** ({how}); press Create when the states are complete"

    def _op_describe(self, *, behaviour: str) -> str:
        """What a behaviour offered by the form is: an atomic behaviour's purpose, or a library automaton's states."""
        if behaviour.startswith(AUTOMATON):
            name = behaviour[len(AUTOMATON):]
            entry = Library(self.library.path).entry(name)
            refs = {s: r.get("behavior", r) for s, r in entry["states"].items()}
            states = ", ".join(f"{s} ({'automaton ' + r['automaton'] if 'automaton' in r else r.get('atomic', '?')})"
                               for s, r in refs.items())
            feats = ", ".join(f["name"] for f in entry.get("features", []))
            params = entry.get("parameters", [])
            bind = (f"; parameters {', '.join(params)}: bind each to one of the world's targets ({', '.join(self.world.targets)}) "
                    f"in Bindings, e.g. {params[0]}={self.world.targets[0] if self.world.targets else 'TARGET'}") if params else ""
            text = (f"**{name}** (library automaton): states {states}; features {feats}; "
                    f"{_plural(len(entry.get('examples', [])), 'example')}{bind}")
        else:
            doc = (ATOMIC[behaviour].__doc__ or "").strip().splitlines()
            text = f"**{behaviour}**: {doc[0] if doc else 'an atomic behaviour'}"
        self.controls.behaviour_md.content = text
        return ""

    def _op_load(self, *, name: str, purpose: str) -> str:
        session = Session.reopen(self.world, library=self.library.path, name=name, seed=self.seed, start=self.start, world_spec=self.world_spec)
        self._start(session)
        if purpose == "test":
            session.test()
        return f"loaded **{name}** to {purpose}"

    def _op_resume(self) -> str:
        session, report = resume(self.journal_path, world=self.world, library=self.library.path)
        self._switch(session)
        return str(report)

    def _op_watch(self, *, path: str) -> str:
        """Play a recorded demonstration in this world at the panel's speed; the library is not written."""
        demo = demonstration.load(path)
        if worlds.check_spec(demo["world"]) != self.world_spec:
            raise SessionError(f"{path}: recorded in the world {demo['world']}; this panel runs {self.world_spec}")
        self.watching = [path, list(demo["phases"]), []]
        self._next_phase()
        return f"playing `{path}`: {_plural(len(demo['phases']), 'phase')}"

    def _next_phase(self) -> None:
        path, phases, _ = self.watching
        phase = phases.pop(0)
        begin = {k: phase[k] for k in BEGIN_FIELDS if k != "world"} | {"world": self.world_spec}
        session = Session.from_begin(begin, world=self.world, library=self.library.path)
        self._switch(session)
        self.watching = [path, phases, list(phase["events"]) + [{"op": "end", "tick": phase["end_tick"]}]]
        self.paused = False

    def play(self) -> bool:
        """Before a tick while watching: apply the demonstration's records that are due, then the next phase or the end.

        Returns False when the demonstration has ended (no tick follows).
        """
        session, events = self._session(), self.watching[2]
        while events and events[0]["tick"] <= session.tick:
            event = events.pop(0)
            if event["op"] != "end":
                session.apply(event, save=False)
            elif self.watching[1]:
                self._next_phase()
                return True
            else:
                path, self.watching, self.paused = self.watching[0], None, True
                self.controls.sim_note.content = (f"`{path}` played to its end: {_plural(len(session.automaton.examples), 'example')}. "
                                                  "Paused; start a new session, or resume yours, to train.")
                return False
        return True

    def _op_fresh(self) -> None:
        self._op_create(**first_automaton(self.world, self.world_spec))

    # -- directives ----------------------------------------------------------------------------
    def _session(self) -> Session:
        if self.session is None:
            raise SessionError("there is no session yet: resume the earlier one or start a new one")
        return self.session

    def _op_direct(self, *, state: str) -> None:
        self._session().direct(state)
        self._hide_blame()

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

    def _op_undo(self) -> str:
        if self.dropped:
            n, self.dropped = len(self.dropped), []
            return f"brought back the {_plural(n, 'dropped example')}"
        removed = self._session().undo(1)
        return f"undid the last directive ({_plural(len(removed), 'example')} removed)"

    def _op_wrong(self) -> None:
        """Pause at the mistake and offer the examples behind it; the next state pressed is the correction."""
        session = self._session()
        last = session.snapshot()["last_transition"]
        if last is None:
            raise SessionError("the automaton has made no transition of its own to blame (switch to test first)")
        self.paused, self.blamed = True, session.blame()[:5]
        episodes = _episodes(session)
        lines = [f"- {e.kind} in {episodes.get(e.directive, 'an earlier session')}, at t = {e.time_s:.1f} s: {e.state} → "
                 f"{e.next_state} with " + ", ".join(f"{k}={v:.0f}" if isinstance(v, float) else f"{k}={v}"
                                                      for k, v in e.features.items() if k not in FLAGS)
                 for e in self.blamed]
        c = self.controls
        c.blame_md.content = (f"**Wrong: {last['from']} → {last['to']}.** Paused. Press the state it should have gone to "
                              f"(a correction), then resume (P). The examples behind the mistake, nearest first:\n\n"
                              + ("\n".join(lines) if lines else "none (no example of this leaf has that label)"))
        c.blame_md.visible = True
        c.accept_blame.visible = bool(self.blamed)
        c.accept_blame.label = "Drop this example" if len(self.blamed) == 1 else f"Drop these {len(self.blamed)} examples"

    def _op_forget(self) -> str:
        if not self.blamed:
            raise SessionError("nothing to drop: press That was wrong (W) first")
        self.dropped, self.blamed = self.blamed, []
        self._hide_blame()
        return f"dropped {_plural(len(self.dropped), 'example')} (U brings them back)"

    def _commit_drop(self) -> None:
        """What Drop took away is forgotten by the session (and journaled) once another command comes."""
        if self.dropped:
            dropped, self.dropped = self.dropped, []
            self._session().forget(dropped)

    def _hide_blame(self) -> None:
        self.controls.blame_md.visible = self.controls.accept_blame.visible = False

    def _op_reset(self, *, start: Any = None) -> None:
        session = self._session()
        if start is not None:
            if str(start) not in self.starts:
                raise SessionError(f"start must be one of {', '.join(self.starts)}, got {start!r}")
            self.start = _start(str(start))
        session.reset(seed=self.seed + session.episode + 1, start=self.start)
        self.ended, self.paused, self.world_changed = None, False, True

    def _op_pause(self) -> None:
        self.paused = not self.paused

    def _op_step(self) -> str:
        """One tick while paused: an action of a grid world (a pickup, a toggle) is one step, shorter than a key press."""
        if not self.paused:
            raise SessionError("one step is for a paused clock: pause (P) first")
        self._session()
        self.one_step = True
        return "one step"

    def _op_speed(self, *, factor: Any) -> str:
        low, high = SPEEDS
        try:
            value = float(factor)
        except (TypeError, ValueError):
            value = math.nan
        self.speed_box_due = time.monotonic() + SETTLE_S  # the box shows the speed run at, once typing stops
        if not math.isfinite(value):
            raise SessionError(f"speed {factor!r} is not a number; still {self.speed:g}× real time")
        clamped = min(max(value, low), high)
        self.speed = clamped
        if clamped != value:
            return f"speed {value:g} is outside {low:g}..{high:g}: running at {clamped:g}× real time"
        self.speed_box_due = None
        return ""

    def settle(self, now: float) -> None:
        """Put the speed the loop runs at in its box, once the person has stopped typing a value that was refused or clamped.

        Not at once: every keystroke is a value, and "0.5" passes through "0", which writing "0.25" back would mangle.
        """
        if self.speed_box_due is not None and now >= self.speed_box_due:
            self.speed_box_due = None
            self.controls.speed.value = self.speed

    def check_end(self) -> None:
        """After a tick: once the world's ground truth says the run succeeded or failed, pause and say so, as an eval trial ends."""
        if (self.ended is None and self.session is not None and self.watching is None and isinstance(self.world, GroundTruth)
                and worlds.ended(self.world)):
            truth = worlds.outcome(self.world)
            t = self.world.time_s
            if evaluation.reach_success(truth):
                self.ended = f"**success after {t:.1f} s**: an `hfa eval` success. Paused; reset (R) for the next episode."
            else:
                self.ended = f"**failure after {t:.1f} s**: an `hfa eval` failure. Paused; reset (R) for the next episode."
            self.paused = True

    def check_finished(self) -> None:
        """After a tick in training: when the active state's automaton has just finished, pause for the teacher.

        A sub-automaton raises ``done`` (or ``failed``) for one tick and starts again; that tick is
        when the next state is to be taught (with ``done`` true in its examples), and no one presses
        a key within one tick, so the clock stops there until the teacher directs and resumes.
        """
        session = self.session
        if session is None or self.watching is not None or session.mode != "training":
            return
        vector = session.automaton.observe(self.world)
        flag = "done" if vector.get("done") else "failed" if vector.get("failed") else None
        if flag is not None:
            self.paused = True
            self.controls.drive_note.content = (f"**{session.state} finished ({flag})**: paused. Press the state that comes next "
                                                f"(taught with {flag} = True), then resume (P).")

    # -- library -------------------------------------------------------------------------------
    def _op_save(self, *, name: str | None = None) -> str:
        self._session().save(None if name is None else name.strip())
        self.library.refresh()
        self._show_name()
        return f"saved **{self.session.name}** to `{self.library.path}`"

    def _show_name(self) -> None:
        self.controls.save.label = f"Save {self.session.name!r} to the library"
        self.controls.save_name.value = self.session.name

    def _op_delete(self, *, name: str) -> str:
        self.library.delete(name)
        return f"deleted **{name}**"

    def _op_download(self, *, client) -> None:
        self.library.download(client)

    def _op_upload(self, *, filename: str, content: bytes) -> None:
        self.library.upload(filename, content)


def _start(label: str):
    """A start button's label as the world's reset takes it: a number, a name, or None (random)."""
    return None if label == RANDOM_START else int(label) if label.isdigit() else label


def _learner(form: dict) -> dict:
    """The form's learner settings as :class:`hfa.learners.TransitionLearner` takes them, or a refusal naming the field."""
    out = dict(form)
    leaf = out.get("min_samples_leaf", 1)
    if not isinstance(leaf, (int, float)) or isinstance(leaf, bool) or not math.isfinite(leaf) or leaf != int(leaf) or leaf < 1:
        raise SessionError(f"examples per leaf: must be a whole number from 1, got {leaf!r}")
    out["min_samples_leaf"] = int(leaf)
    alpha = out.get("ccp_alpha", 0.0)
    if not isinstance(alpha, (int, float)) or isinstance(alpha, bool) or not math.isfinite(alpha) or alpha < 0:
        raise SessionError(f"cost-complexity α: must be a number from 0, got {alpha!r}")
    out["ccp_alpha"] = float(alpha)
    return out


def _episodes(session: Session) -> dict[int, str]:
    """Directive serial -> "episode N", from the session's records (examples it was started with have none)."""
    out, episode = {}, 0
    for record in session.records[1:]:
        if record["op"] == "reset":
            episode += 1
        for e in record.get("examples", []) if record["op"] == "direct" else []:
            out[e["directive"]] = f"episode {episode}"
    return out
