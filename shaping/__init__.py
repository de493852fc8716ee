"""The learning classifier system of Dorigo & Colombetti's *Robot Shaping* (ALECSYS / ICS).

API:

- :class:`ClassifierSystem` — one behavioural module (an ICS by default, ``ClassifierSystem.lcs0()``
  for the basic LCS0). sklearn-style: keyword-only constructor that only stores, ``random_state``,
  parameters validated by :meth:`~ClassifierSystem.reset`, learned population in ``care_``,
  ``value_``, ``action_``, ``strength_``.
- ``to_dict()`` / ``ClassifierSystem.from_dict(data)`` save and restore rules and strengths as JSON-ready data.
- One cycle is ``action = lcs.act(messages)`` then ``lcs.learn(reinforcement)``, or
  ``lcs.step(messages, execute)`` where ``execute(action) -> reinforcement`` performs the action.
  ``learn(None)`` (or ``step(..., learning=False)``) runs a frozen cycle: the module performs but
  does not learn.
- Messages are ``message_length``-bit ints whose first ``tag_length`` bits are the tag;
  :func:`encode_message` builds them. Actions returned by ``act`` are the ``effector_length``-bit
  motor command after the effector tag.
- The book's procedures are methods: ``inhibition``, ``match`` (-> :class:`MatchSet`),
  ``cover_detector``, ``resolve_conflict``, ``auction``, ``bucket_brigade``, ``reinforce``, ``tax``,
  ``energy_steady_state``, ``ga``, ``cover_effector``, ``mutespec``. :class:`MessageList` holds
  MLENV, MLI and MLEFF. After each ``act``: ``match_set_``, ``message_list_``, ``winners_``.
- Worlds and trainers build on this interface: :mod:`shaping.chase` has the Chase task for one LCS
  (``ChaseTask.sense() -> message``, ``RPChase.cycle(task, action) -> reinforcement``);
  :mod:`shaping.experiments` reproduces Table 4.2 (``hfa shaping table-4.2``). Decisions on what
  the book leaves open, and measured figures, are in ``docs/shaping.md``.

Example:
    >>> from shaping import ClassifierSystem, encode_message
    >>> lcs = ClassifierSystem(random_state=0).reset()
    >>> stimulus = encode_message(0b00, "01", payload_length=2, message_length=6)
    >>> action, reward = lcs.step(stimulus, lambda a: 10.0 if a == 0b1010 else -15.0)
"""

from shaping.errors import Error, MessageError, NotInitialised, ParameterError
from shaping.messages import (EFFECTOR_TAG, ENVIRONMENT_TAG, INTERNAL_TAG, MEMORY_TAG, MessageList,
                              condition_string, encode_message, message_string, parse_action, parse_condition)
from shaping.system import ClassifierSystem, MatchSet, is_steady_state

__all__ = [
    "ClassifierSystem", "MatchSet", "MessageList", "is_steady_state", "encode_message", "message_string", "parse_condition",
    "condition_string", "parse_action", "ENVIRONMENT_TAG", "INTERNAL_TAG", "EFFECTOR_TAG", "MEMORY_TAG",
    "Error", "MessageError", "NotInitialised", "ParameterError",
]
