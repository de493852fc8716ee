"""What the panel's commands do, carried out by the control loop between ticks, through the session.

Each command of :mod:`teleop.panel_gui` is a method ``_op_<name>`` here; :meth:`Commands.do`
runs one and turns a refusal into a message for the page instead of an exception in a viser
worker thread. A new session is journaled from its first record; the journal of the previous
one is kept beside it (``journal.1.jsonl``, ...), never overwritten.
"""

from __future__ import annotations

import traceback
from pathlib import Path

from hfa.errors import Error
from teleop.errors import SessionError
from teleop.journal import Journal, resume
from teleop.panel_gui import DEFAULT_FEATURES, DEFAULT_STATES
from teleop.panel_library import LibraryOps, parse_states
from teleop.session import Session


class Commands:
    """The panel's session and run state, and the commands that change them.

    Attributes:
        session: The session being taught (None until one is started or resumed).
        paused, speed: Whether the clock runs, and how fast (simulated seconds per wall second).
        message: What the last command has to tell the page ("" if nothing).
        world_changed: Set when a command reset or rebuilt the world; the loop clears it.
    """

    def __init__(self, controls, library: LibraryOps, world, world_spec: dict, *, journal: Path, seed: int) -> None:
        self.controls, self.library, self.world, self.world_spec = controls, library, world, world_spec
        self.journal_path, self.seed = journal, seed
        self.session: Session | None = None
        self.paused, self.speed, self.blamed, self.message, self.world_changed = False, 1.0, [], "", False
        if journal.exists():
            controls.resume.visible = True
            controls.resume_md.content = f"A journal from an earlier run is at `{journal}`. Resume it, or start anew (it is kept)."
        else:
            self._op_fresh()

    def do(self, op: str, args: dict) -> None:
        """Carry out one command; a refusal or a failure becomes :attr:`message`."""
        self.message = ""
        try:
            getattr(self, f"_op_{op}")(**args)
        except (Error, ValueError, KeyError, OSError) as exc:
            self.message = f"**{op} refused:** {exc}"
        except Exception as exc:  # keep serving; the page shows what went wrong
            traceback.print_exc()
            self.message = f"**{op} failed:** {type(exc).__name__}: {exc}"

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
        self.session, self.blamed = session, []
        self.controls.resume.visible = False
        self.controls.set_states(session.state_names)
        self._show_name()
        self.controls.blame_md.visible = self.controls.accept_blame.visible = False
        self.world_changed = True

    def _new_session(self, **kwargs) -> Session:
        return Session(self.world, library=self.library.path, seed=self.seed, start=1, world_spec=self.world_spec, **kwargs)

    def _op_create(self, *, name: str, states: str, features: list[str]) -> None:
        self._start(self._new_session(name=name.strip(), states=parse_states(states), features=features))

    def _op_load(self, *, name: str, purpose: str) -> None:
        session = Session.reopen(self.world, library=self.library.path, name=name, seed=self.seed, start=1, world_spec=self.world_spec)
        self._start(session)
        if purpose == "test":
            session.test()

    def _op_resume(self) -> None:
        session, report = resume(self.journal_path, world=self.world, library=self.library.path)
        self._switch(session)
        self.message = str(report)

    def _op_fresh(self) -> None:
        self._op_create(name="ball_servo", states=DEFAULT_STATES, features=list(DEFAULT_FEATURES))

    # -- directives ----------------------------------------------------------------------------
    def _session(self) -> Session:
        if self.session is None:
            raise SessionError("there is no session yet: resume the earlier one or start a new one")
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
            raise SessionError("the automaton has made no transition of its own to blame (switch to test first)")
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
        self.world_changed = True

    def _op_pause(self) -> None:
        self.paused = not self.paused

    def _op_speed(self, *, factor: float) -> None:
        self.speed = float(factor)

    # -- library -------------------------------------------------------------------------------
    def _op_save(self, *, name: str | None = None) -> None:
        self._session().save(None if name is None else name.strip())
        self.library.refresh()
        self._show_name()
        self.message = f"saved {self.session.name!r} to {self.library.path}"

    def _show_name(self) -> None:
        self.controls.save.label = f"Save {self.session.name!r} to the library"
        self.controls.save_name.value = self.session.name

    def _op_delete(self, *, name: str) -> None:
        self.library.delete(name)

    def _op_download(self, *, client) -> None:
        self.library.download(client)

    def _op_upload(self, *, filename: str, content: bytes) -> None:
        self.library.upload(filename, content)
