"""Binary messages, ternary condition strings and the message list of one cycle.

A message is a ``k``-bit string stored as a Python/NumPy integer whose most significant bit is the
string's first symbol. Its first ``tag_length`` bits are the tag that says where it comes from:
the environment (sensors), a classifier's internal message, or an effector (motor) message
(Robot Shaping L242, L361; the tag values are not in the book, so they are parameters).
Conditions are strings over ``{0, 1, #}`` stored as a *care mask* (1 where the symbol is 0 or 1)
and a *value* (the bits at those positions), so a condition matches message ``m`` iff
``m & care == value``.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from shaping.errors import MessageError

ENVIRONMENT_TAG = 0b00
"""Default tag of sensor messages (proposed in the notes, §2.1.1)."""
INTERNAL_TAG = 0b01
"""Default tag of messages posted by internal classifiers."""
EFFECTOR_TAG = 0b10
"""Default tag of motor messages (the actions of effector classifiers)."""
MEMORY_TAG = 0b11
"""Default tag left for special sensor messages, such as the sensor-memory word (§4.2.3)."""

_SYMBOLS = {"0": 0, "1": 1, "#": 2}


def encode_message(tag: int, payload: int | str, *, payload_length: int, message_length: int,
                   tag_length: int = 2) -> int:
    """The integer of a tagged message ``tag | payload``, right-padded with 0 to ``message_length``.

    ``payload`` is an integer of ``payload_length`` bits or a string of that many ``0``/``1``.
    Padding follows the notes' proposal (§2.1.2): shorter messages are padded on the right.
    """
    if isinstance(payload, str):
        if len(payload) != payload_length or set(payload) - {"0", "1"}:
            raise MessageError(f"payload {payload!r}: expected {payload_length} symbols 0/1")
        payload = int(payload, 2) if payload else 0
    if not 0 <= tag < (1 << tag_length):
        raise MessageError(f"tag {tag}: must fit in tag_length={tag_length} bits")
    if not 0 <= payload < (1 << payload_length):
        raise MessageError(f"payload {payload}: must fit in payload_length={payload_length} bits")
    if tag_length + payload_length > message_length:
        raise MessageError(
            f"tag_length + payload_length = {tag_length + payload_length} exceeds message_length={message_length}")
    padding = message_length - tag_length - payload_length
    return ((tag << payload_length) | payload) << padding


def message_string(message: int, message_length: int) -> str:
    """The ``0``/``1`` string of a message integer (first symbol = most significant bit)."""
    return format(int(message), f"0{message_length}b")


def parse_condition(text: str, length: int) -> tuple[int, int]:
    """``(care, value)`` of a condition string over ``{0, 1, #}`` of exactly ``length`` symbols."""
    if len(text) != length or set(text) - set(_SYMBOLS):
        raise MessageError(f"condition {text!r}: expected {length} symbols over 0, 1, #")
    care = int("".join("0" if s == "#" else "1" for s in text), 2)
    value = int(text.replace("#", "0"), 2)
    return care, value


def condition_string(care: int, value: int, length: int) -> str:
    """The ``{0, 1, #}`` string of a condition given as care mask and value."""
    care_bits, value_bits = format(int(care), f"0{length}b"), format(int(value), f"0{length}b")
    return "".join("#" if c == "0" else v for c, v in zip(care_bits, value_bits))


def parse_action(text: str, length: int) -> int:
    """The integer of an action string over ``{0, 1}`` (actions have no ``#``, L351)."""
    if len(text) != length or set(text) - {"0", "1"}:
        raise MessageError(f"action {text!r}: expected {length} symbols over 0, 1")
    return int(text, 2)


class MessageList:
    """The message list ML matched at one cycle, with its three sublists (L80).

    The messages posted at the previous cycle are kept once per distinct value, each with the
    classifiers that posted it: matching needs each value once, the bucket brigade needs the posters.

    Args:
        environment: MLENV, the sensor messages of this cycle.
        posted: The distinct messages posted at the previous cycle; the first ``n_internal`` form
            MLI (internal messages), the rest MLEFF (the messages that selected the last action).
        posters: ``posters[j]`` lists the classifiers that posted ``posted[j]``.
        n_internal: How many of ``posted`` belong to MLI.

    Attributes:
        messages: Every message to match, as a list of ints: MLENV, then MLI, then MLEFF.
    """

    __slots__ = ("messages", "n_environment", "posters", "n_internal")

    def __init__(self, environment: Sequence[int], posted: Sequence[int], posters: list[list[int]],
                 n_internal: int) -> None:
        self.messages = [*map(int, environment), *map(int, posted)]
        self.n_environment = len(environment)
        self.posters = posters
        self.n_internal = n_internal

    @property
    def values(self) -> np.ndarray:
        """Every message to match, as one int64 array: MLENV, then MLI, then MLEFF."""
        return np.array(self.messages, dtype=np.int64)

    @property
    def environment(self) -> np.ndarray:
        """MLENV: the sensor messages of this cycle."""
        return self.values[: self.n_environment]

    @property
    def posted(self) -> np.ndarray:
        """The distinct messages posted at the previous cycle (MLI, then MLEFF)."""
        return self.values[self.n_environment:]

    @property
    def internal(self) -> np.ndarray:
        """MLI: the distinct internal messages posted at the previous cycle."""
        return self.values[self.n_environment : self.n_environment + self.n_internal]

    @property
    def effector(self) -> np.ndarray:
        """MLEFF: the distinct messages that selected the previous action."""
        return self.values[self.n_environment + self.n_internal:]

    def __len__(self) -> int:
        return len(self.messages)
