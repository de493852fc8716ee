"""Teleoperated training of hierarchical automata: sessions, journals, demonstrations, evaluation.

* :class:`teleop.session.Session` — the API a panel or a script drives (thread-safe).
* :class:`teleop.journal.Journal` and :func:`teleop.journal.resume` — crash-safe journaling.
* :mod:`teleop.demonstration` — demonstration files and their exact replay.
* :mod:`teleop.demonstrators` and :mod:`teleop.script` — scripted expert and novice demonstrators.
* :mod:`teleop.export` — ``hfa export``: a demonstration's episodes as a Minari dataset.
* :mod:`teleop.evaluation` — ``hfa eval``: success and time to reach from the paper's start poses.
* :class:`teleop.clock.RealtimeClock` — runs a session's clock at the world's pace for a person.
* :mod:`teleop.recording` — the shipped demonstrations' recipes (``hfa record-demo``).
* :mod:`teleop.worlds` — the world kinds files name (toy, humanoid), their starts and ground truth.
* :mod:`teleop.events` — the records journals and demonstrations hold, and their validation.
"""

from teleop.errors import DemoError, Error, ExportError, JournalError, ReplayDiverged, SessionError
from teleop.journal import Journal, resume
from teleop.session import Session

__all__ = ["DemoError", "Error", "ExportError", "Journal", "JournalError", "ReplayDiverged", "Session", "SessionError", "resume"]
