"""The panel's controls: folders of viser GUI elements whose callbacks only enqueue commands.

viser runs callbacks on worker threads, so none of them touches the session or the world: each
puts ``(op, arguments)`` on a queue that the control loop (:mod:`teleop.panel`) drains between
ticks, and writes what to display into the handles kept here (``status``, ``diagram``, ...).
Every element is created on the server's GUI, so every browser tab shows the same session.
Each group of controls has its own note just below it (``drive_note``, ``save_note``, ...): the
answer to a press appears next to what was pressed, and the status line sits below the Drive
buttons, so nothing it says can move them.

Keyboard: viser 1.1 has no per-button key bindings, but its command palette (Ctrl/Cmd+K) takes
commands with a hotkey; the panel's page script (:mod:`teleop.panel_gate`) keeps them live
whatever has the focus, except a text field. State ``i`` of the automaton is key ``i`` (1..9),
``start`` is 0, ``done`` D and ``failed`` F; T switches train/test, U undoes, W is "that was
wrong", P pauses or resumes, S runs one tick while paused (a grid world's one step), R resets
to the last start chosen.
"""

from __future__ import annotations

from typing import Any, Callable

DEFAULT_STATES = "left=turn_left, right=turn_right, forwardL=walk_forward, forwardR=walk_forward"
"""The paper's ball-servo automaton, offered as the first automaton to train."""
DEFAULT_FEATURES = ("ball_x", "ball_visible")
"""Its features: where the ball is across the image, and whether it is seen."""
RANDOM_START = "random"
"""The start button of a world without named starts: the world draws its start from the seed."""
FLAG_KEYS = {"start": "0", "done": "D", "failed": "F"}
MODES = {"training": "Train", "testing": "Test"}
ON, OFF = "green", "gray"
LEARNER_HELP = ("**Learner.** *Stateless*: one classifier for every state (a policy of the features alone, no memory). "
                "*Pruning*: a leaf needs at least this many examples (1 = none), and cost-complexity α cuts branches "
                "that explain little (0 = none). *Decision*: argmax takes the most probable next state; sample draws it "
                "from the leaf's probabilities.")


def first_automaton(world, spec: dict) -> dict[str, Any]:
    """What the panel offers to train first (name, states, features).

    The paper's ball servo where the world has its behaviours and features; else one state per
    atomic behaviour of the world's body, over its plain features, named after the world's id.
    """
    plain = [f.name for f in world.features if not f.parameters]
    parts = dict(p.partition("=")[::2] for p in DEFAULT_STATES.split(", "))
    if set(DEFAULT_FEATURES) <= set(plain) and set(parts.values()) <= set(world.behaviors):
        return {"name": "ball_servo", "states": DEFAULT_STATES, "features": list(DEFAULT_FEATURES)}
    name = spec["id"].partition("/")[2].rsplit("-v", 1)[0].lower()
    return {"name": name, "states": ", ".join(f"{b}={b}" for b in world.behaviors if b != "idle"), "features": plain}


def start_labels(world) -> list[str]:
    """The start buttons: the world's named starts, or one that lets the world draw its start."""
    return list(world.starts) or [RANDOM_START]


class Controls:
    """Every control of the panel; ``enqueue(op, **arguments)`` is all a callback does."""

    def __init__(self, server, enqueue: Callable[..., None], *, behaviours: list[str], features: list[str], starts: list[str],
                 first: dict[str, Any]) -> None:
        self.server, self.gui, self.enqueue = server, server.gui, enqueue
        self._state_buttons: list[Any] = []
        gui = self.gui
        gui.configure_theme(control_width="large")
        gui.main_panel.dock_right()  # docked, so the 3D view (and the robot in it) is never under the controls
        with gui.add_folder("Previous session", visible=False) as self.resume:
            self.resume_md = gui.add_markdown("")
            gui.add_button("Resume it", color="green").on_click(lambda _: enqueue("resume"))
            gui.add_button("Start a new session").on_click(lambda _: enqueue("fresh"))
        with gui.add_folder("Drive (the WiiMote)"):
            self._drive()
        self.status = gui.add_markdown("Starting…")
        self.diagram = gui.add_html("")
        with gui.add_folder("Simulation"):
            self._simulation(starts)
        side = gui.add_panel()  # a second column, so the controls above need no scrolling
        with side.add_tab("Live"):
            self.live = gui.add_folder("Features (last 10 s)")
            self.cameras = gui.add_folder("Images")
        with side.add_tab("Library"):
            self._library()
        with side.add_tab("New automaton"):
            self._new_automaton(behaviours, features, first)
        with side.add_tab("Learned tree"):
            self.tree_md = gui.add_markdown("")
        side.dock_left()
        side.set_width(380)

    def _drive(self) -> None:
        gui, enqueue = self.gui, self.enqueue
        self.drive = gui.add_folder("States")
        self.modes = {mode: gui.add_button(word, color=OFF) for mode, word in MODES.items()}
        self.modes["training"].on_click(lambda _: enqueue("train"))
        self.modes["testing"].on_click(lambda _: enqueue("test"))
        gui.add_command("Switch train/test", hotkey="T").on_trigger(lambda _: enqueue("toggle"))
        self._button("Undo last directive (U)", "undo", "U")
        self._button("That was wrong (W)", "wrong", "W", color="red")
        self.drive_note = gui.add_markdown("")
        self.blame_md = gui.add_markdown("", visible=False)
        self.accept_blame = gui.add_button("Drop the suggested examples", visible=False, color="orange")
        self.accept_blame.on_click(lambda _: enqueue("forget"))

    def show_mode(self, mode: str) -> None:
        """Highlight the active mode's button (and mark it in its label)."""
        for m, button in self.modes.items():
            label, color = (f"{MODES[m]} ✓", ON) if m == mode else (MODES[m], OFF)
            if button.label != label:
                button.label, button.color = label, color

    def _simulation(self, starts: list[str]) -> None:
        gui = self.gui
        self.start = gui.add_button_group("Reset to start", starts)
        self.start.on_click(lambda e: self.enqueue("reset", start=e.target.value))
        gui.add_command("Reset to the last start", hotkey="R").on_trigger(lambda _: self.enqueue("reset", start=None))
        self._button("Pause / resume (P)", "pause", "P")
        self._button("One step while paused (S)", "step", "S")
        self.speed = gui.add_slider("Speed (× real time)", 0.25, 4.0, 0.25, 1.0)
        self.speed.on_update(lambda _: self.enqueue("speed", factor=self.speed.value))
        self.follow = gui.add_checkbox("Camera follows the robot", True)
        self.sim_note = gui.add_markdown("")

    def _library(self) -> None:
        gui = self.gui
        self.save = self._button("Save to the library", "save", None, note="save_note")
        self.save_name = gui.add_text("Save as (name)", "")
        self._button("Save under this name", "save", None, note="save_note", name=lambda: self.save_name.value)
        self.save_note = gui.add_markdown("")
        self.entries = gui.add_dropdown("Automata", ["(empty)"])
        self._button("Load to test", "load", None, note="library_note", name=lambda: self.entries.value, purpose="test")
        self._button("Load to train further", "load", None, note="library_note", name=lambda: self.entries.value, purpose="train")
        self._button("Delete", "delete", None, note="library_note", name=lambda: self.entries.value)
        self._button("Download library file", "download", None, client=True)
        upload = gui.add_upload_button("Upload library file", mime_type="application/json")
        upload.on_upload(lambda _: self.enqueue("upload", filename=upload.value.name, content=upload.value.content))
        self.demo_path = gui.add_text("Demonstration file", "", hint="a recorded demonstration, e.g. demos/ball-servo.json")
        self._button("Watch this demonstration", "watch", None, note="library_note", path=lambda: self.demo_path.value)
        self.library_note = gui.add_markdown("")
        self.library_md = gui.add_markdown("")

    def _new_automaton(self, behaviours: list[str], features: list[str], first: dict[str, Any]) -> None:
        gui = self.gui
        self.name = gui.add_text("Name", first["name"])
        self.states = gui.add_text("States (name=behaviour, one per line or comma-separated)", first["states"].replace(", ", ",\n"),
                                   multiline=True)
        self.behaviour = gui.add_dropdown("Behaviour", behaviours, initial_value=behaviours[0])
        self.behaviour_md = gui.add_markdown("")
        self.behaviour.on_update(lambda _: self.enqueue("describe", behaviour=self.behaviour.value))
        self.state_name = gui.add_text("State name", "", hint="empty: the behaviour's name")
        self.bindings = gui.add_text("Bindings (parameter=target)", "", hint="for an automaton with parameters, e.g. target=key")
        gui.add_button("Add this state").on_click(lambda _: self.enqueue(
            "add_state", text=self.states.value, name=self.state_name.value, behaviour=self.behaviour.value,
            bindings=self.bindings.value))
        self.features = {f: gui.add_checkbox(f, f in first["features"]) for f in features}
        self.learner_md = gui.add_markdown(LEARNER_HELP)
        self.stateless = gui.add_checkbox("Stateless (one classifier for all states)", False)
        self.min_leaf = gui.add_number("Pruning: examples per leaf at least", 1, min=1, step=1)
        self.ccp_alpha = gui.add_number("Pruning: cost-complexity α", 0.0, min=0.0, step=0.01)
        self.decision = gui.add_dropdown("Decision", ["argmax", "sample"], initial_value="argmax")
        gui.add_button("Create", color="green").on_click(lambda _: self.enqueue("create", **self.form(), confirmed=False))
        self.confirm = gui.add_button("Yes: close this session and create", color="orange", visible=False)
        self.confirm.on_click(lambda _: self.enqueue("create", **self.form(), confirmed=True))
        self.form_note = gui.add_markdown("")

    def form(self) -> dict[str, Any]:
        """What the New-automaton form says, as ``create`` takes it (read on the worker thread, checked in the loop)."""
        return {"name": self.name.value, "states": self.states.value,
                "features": [f for f, box in self.features.items() if box.value],
                "learner": {"stateless": self.stateless.value, "min_samples_leaf": self.min_leaf.value,
                            "ccp_alpha": self.ccp_alpha.value, "decision": self.decision.value}}

    def _button(self, label: str, op: str, hotkey: str | None, *, color: str | None = None, client: bool = False,
                note: str | None = None, **args):
        """A button (and a hotkey command) that enqueues ``op``; callable ``args`` are read on click.

        With ``note``, the note of that name says at once that the press was taken (the loop writes the answer).
        """

        def fire(event) -> None:
            values = {k: v() if callable(v) else v for k, v in args.items()}
            if client:
                values["client"] = event.client
            if note is not None:
                getattr(self, note).content = f"{label}…"
            self.enqueue(op, **values)

        button = self.gui.add_button(label, color=color)
        button.on_click(fire)
        if hotkey is not None:
            self.gui.add_command(label, hotkey=hotkey).on_trigger(fire)
        return button

    def set_states(self, states: tuple[str, ...]) -> None:
        """One button per state and a row for the flag states, with hotkeys (rebuilt for a new automaton)."""
        for handle in self._state_buttons:
            handle.remove()
        user = [s for s in states if s not in FLAG_KEYS]
        keys = {s: str(i + 1) for i, s in enumerate(user[:9])} | FLAG_KEYS
        with self.drive:
            self._state_buttons = [self.gui.add_button(f"{s} ({keys[s]})" if s in keys else s) for s in user]
            flags = self.gui.add_button_group("Flags", [f"{s} ({k})" for s, k in FLAG_KEYS.items()])
        for button, s in zip(self._state_buttons, user):
            button.on_click(lambda _, s=s: self.enqueue("direct", state=s))
        flags.on_click(lambda e: self.enqueue("direct", state=e.target.value.split(" ")[0]))
        self._state_buttons.append(flags)
        for s, key in keys.items():
            command = self.gui.add_command(f"Go to {s}", hotkey=key)
            command.on_trigger(lambda _, s=s: self.enqueue("direct", state=s))
            self._state_buttons.append(command)
