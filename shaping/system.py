"""The learning classifier system of *Robot Shaping*: LCS0 and its improvement ICS (Ch. 2).

One :class:`ClassifierSystem` is one behavioural module of ALECSYS. Every cycle it reads tagged
environment messages, matches its classifiers against the message list, lets the effector
classifiers resolve which action is executed and the internal ones auction the internal message
list, receives the trainer's reinforcement and apportions credit with the bucket brigade. Rule
discovery is the panmictic GA (the m strongest breed, the m weakest are replaced) plus the cover
detector and cover effector; ICS calls the GA when the strength "energy" reaches a steady state,
adds mutespec and inhibits weak classifiers. Names follow the book's procedures; the notes'
section numbers (§) refer to ``shared/spec/robot-shaping-ch1_3.md``, and every value the OCR lost
is a parameter whose default is the notes' proposal (see ``docs/shaping.md``).

The population is held as packed integers: each condition is a care mask and a value, each action
an integer. A cycle is two compiled calls, :func:`shaping._kernels.perform` (matching with
inhibition, conflict resolution, the auction) and :func:`shaping._kernels.close` (bucket brigade,
reinforcement, tax, posting, the cover effector's test, the GA trigger, mutespec), over a few flat
arrays that hold the population, the message lists and the counters: a numba call costs ~0.3 us
plus ~0.1 us per argument, and the Python glue between ~30 smaller kernel calls had become most of
a cycle. Both call the kernels the public methods call, in the same order. Random draws stay on
the system's Generator and happen at the same moments: uniforms come from the buffer of
:meth:`ClassifierSystem._uniform`, which the kernels read, and where a step draws from the
Generator itself (cover detector, the cover effector's new rule, the GA, an auction for more
than one internal message) or the buffer is empty, the kernel returns and Python does that step
and calls it again from there. A subclass that overrides a procedure of the cycle
(``_CYCLE_METHODS``) runs the cycle method by method, with the same results.
"""

from __future__ import annotations

import decimal
import math
from itertools import accumulate, chain
from typing import Any, Callable, Sequence

import numpy as np
from sklearn.base import BaseEstimator

from shaping import _kernels
from shaping._params import Interval, Options, RandomState, validate
from shaping.errors import MessageError, NotInitialised, ParameterError
from shaping.messages import EFFECTOR_TAG, INTERNAL_TAG, MessageList, condition_string, parse_action, parse_condition

_EMPTY = np.zeros(0, dtype=np.int64)
FORMAT_VERSION = 1
"""Version of the data written by :meth:`ClassifierSystem.to_dict`."""
_WEIGHT_FLOOR = 1e-6  # selection weight of a classifier whose bid is <= 0 (§2.3, proposed)
_UNIFORM_BLOCK = 1024  # uniforms drawn at a time for _uniform: one Generator call costs ~1 us
_CYCLE_METHODS = ("cover_detector", "resolve_conflict", "auction", "cover_effector", "energy_steady_state", "ga",
                  "mutespec", "_discover_rules")
"""Procedures the compiled cycle runs itself unless a subclass overrides them."""


def specificity_powers(n_bits: int, coefficient: float, exponent: float) -> np.ndarray:
    """``coefficient * spec ** exponent`` for spec = c / n_bits, c = 0 .. n_bits.

    The power is correctly rounded by decimal arithmetic rather than taken from ``np.power`` or
    the C library: NumPy's power runs other code on AVX-512 CPUs, and these factors enter every
    strength, so a bid must not depend on the CPU (docs/decisions.md, "Portability").
    """
    def power(spec: float) -> float:
        if spec == 0.0:
            return 0.0 if exponent else 1.0
        with decimal.localcontext(prec=40):
            return float(decimal.Decimal(spec) ** decimal.Decimal(float(exponent)))

    return np.array([coefficient * power(c / n_bits) for c in range(n_bits + 1)])


def is_steady_state(energies: Sequence[float], window: int) -> bool:
    """The ICS steady-state test on the last ``2 * window`` energies (L99-L101).

    True iff every one of the last ``window`` values lies within [min, max] of the ``window``
    values before them; False while fewer than ``2 * window`` values exist.
    """
    if len(energies) < 2 * window:
        return False
    older = energies[len(energies) - 2 * window : len(energies) - window]
    recent = energies[len(energies) - window :]
    return min(recent) >= min(older) and max(recent) <= max(older)


class MatchSet:
    """MS: the classifiers whose two conditions are each matched by at least one message (L80).

    Attributes:
        message_list: The message list that was matched.
        hits: Boolean array ``(len(message_list), 2 * n_classifiers)``: message j matches
            condition c of classifier i at column ``c * n_classifiers + i``.
        effector: MS-eff, the matched classifiers whose action is a motor message.
        internal: MS-int, the matched classifiers whose action is an internal message.
        n_classifiers: |CS|.
    """

    __slots__ = ("message_list", "hits", "effector", "internal", "n_classifiers")

    def __init__(self, message_list: MessageList, hits: np.ndarray, effector: np.ndarray,
                 internal: np.ndarray) -> None:
        self.message_list = message_list
        self.hits = hits
        self.effector = effector
        self.internal = internal
        self.n_classifiers = hits.shape[1] // 2

    @property
    def classifiers(self) -> np.ndarray:
        """Indices of every matched classifier (copies of a rule are separate classifiers, so MS
        is a multiset of rules)."""
        return np.sort(np.concatenate((self.effector, self.internal)))

    def __len__(self) -> int:
        return len(self.effector) + len(self.internal)


class ClassifierSystem(BaseEstimator):
    """A learning classifier system: LCS0 or ICS, trained online by a reinforcement program.

    Defaults give ICS with the Chase interface (6-bit messages: 2 tag bits and a 4-bit motor
    command); :meth:`lcs0` gives the basic system. The constructor only stores its arguments;
    :meth:`reset` (or the first :meth:`step`) validates them and draws the random population.

    Parameters:
        n_classifiers: |CS|, the population size. Book: 300 on three transputers (L290, L465).
            Integer >= 2.
        message_length: k, the length of messages, conditions and actions, "the longest among
            sensor and motor messages" (L351); a classifier is 3k symbols. Default 6. 2..62.
        tag_length: Tag bits at the head of every message (2 in every experiment, L242). 1..k-1.
        effector_length: Motor-command bits after the tag of an effector action; the action
            returned by :meth:`act` is this field (Chase: 2 bits per motor, 4). Bits after it are
            unused, as in L846. 1..k - tag_length.
        internal_tag: Tag of messages posted to MLI. The book gives no codes; default ``0b01``.
        effector_tag: Tag of motor messages; a classifier is an effector classifier iff its action
            starts with it. Default ``0b10``. Must differ from ``internal_tag``.
        message_list_length: |MLI|, how many internal messages may be posted per cycle ("message
            list length", ML; 1 is best, L277). Integer >= 1.
        initial_strength: S0, the equal starting strength (L83; value lost, proposed 100). > 0.
        bid_coefficient: c_bid in ``bid = c_bid * spec^beta * Str`` (box 2.2 lost, proposed 0.1).
            In (0, 1].
        bid_specificity_exponent: beta, weight of specificity in the bid; 0 (default) ignores it.
            Non-canonical option for default hierarchies (§2.7). >= 0.
        life_tax: c_life, the "small percentage" of strength every classifier loses per cycle
            (L86; proposed 0.005). In [0, 1).
        share_reinforcement: True (default) splits the reinforcement among the classifiers whose
            messages selected the action; False gives each the whole amount (C.2 #2).
        ga_trigger: ``"energy"`` (ICS: GA at energy steady state, L98-L102) or ``"period"``
            (LCS0: every ``ga_period`` cycles).
        ga_period: q, cycles between GA calls in LCS0 (500 in Ch. 4, L293). Integer >= 1.
        energy_window: k of the steady-state test, in cycles (50; 20-100 robust, L102). >= 1.
        ga_max_period: Non-canonical safety cap: with the energy trigger, call the GA anyway after
            this many cycles. None (default) = no cap.
        ga_n_replaced: m (NC in Table 4.3), the number of strongest parents and of weakest
            classifiers replaced per GA call (value lost; proposed 10% of |CS|, 30).
            1..n_classifiers // 2.
        crossover_probability: Pc, chance that a mated pair is crossed at one point (lost; 1.0).
        mutation_probability: Pm, per-symbol mutation chance (lost; 0.01). A condition symbol
            becomes one of the other two of {0, 1, #}; an action bit flips.
        hash_probability: p_#, chance that a symbol of a random or covering condition is ``#``
            ("a random number of #s", L95; proposed 0.33).
        effector_fraction: Chance that a random classifier (initial population, cover detector) is
            an effector classifier rather than an internal one. Not in the book; 0.9 (tuned on
            Chase: 0.5 lets never-punished internal classifiers crowd out the effectors).
        cover_effector_probability: P_ce, chance per cycle of covering an action no active
            classifier can produce (0.1, L95).
        mutespec_threshold: r, a classifier oscillates when the variance of its rewards is at least
            r times the population's mean variance (1.25, L108). None disables mutespec (LCS0).
        mutespec_min_samples: Rewards a classifier must have received before it can oscillate
            (proposed 10). Integer >= 2.
        inhibition_threshold: h, a classifier is not matched while its strength is below h times
            the mean strength (0.25-0.35, L111; default 0.3). None disables inhibition (LCS0).
        random_state: Seed or Generator; the same seed and inputs give the same run.
        match_effector_messages: True (default, L80): the effector messages that chose the last
            action (MLEFF) are matched next cycle with MLENV and MLI. False: they are not, so a
            stimulus-response module answers its input only; the book's switch-architecture rules
            (L846 note 5: 15, 18 and 6 bits) leave no room for tagging actions.

    Attributes:
        care_: ``(2, n_classifiers)`` int64, care masks of the two conditions (1 = symbol 0/1).
        value_: ``(2, n_classifiers)`` int64, the condition bits where the mask is 1.
        action_: ``(n_classifiers,)`` int64, the action messages.
        strength_: ``(n_classifiers,)`` float64, Str(C).
        message_list_: The message list matched by the last :meth:`act`.
        winners_: ``(effector, internal)``: the classifiers that won the last cycle, i.e. post to
            MLEFF (they proposed the executed action) and to MLI (they won the auction).
        match_set_: The match set of the last :meth:`act`.
        n_cycles_: Cycles completed. ``ga_cycles_``: the cycles at which the GA ran.
        n_covered_: Classifiers created by the cover detector and cover effector.
        n_mutespec_: Mutespec applications.
    """

    _parameter_constraints: dict[str, tuple] = {
        "n_classifiers": (Interval(2, None, integer=True),),
        "message_length": (Interval(2, 62, integer=True),),
        "tag_length": (Interval(1, 61, integer=True),),
        "effector_length": (Interval(1, 61, integer=True),),
        "internal_tag": (Interval(0, None, integer=True),),
        "effector_tag": (Interval(0, None, integer=True),),
        "message_list_length": (Interval(1, None, integer=True),),
        "initial_strength": (Interval(0, None, low_open=True),),
        "bid_coefficient": (Interval(0, 1, low_open=True),),
        "bid_specificity_exponent": (Interval(0, None),),
        "life_tax": (Interval(0, 1, high_open=True),),
        "share_reinforcement": (Options((True, False)),),
        "ga_trigger": (Options(("energy", "period")),),
        "ga_period": (Interval(1, None, integer=True),),
        "energy_window": (Interval(1, None, integer=True),),
        "ga_max_period": (Options((None,)), Interval(1, None, integer=True)),
        "ga_n_replaced": (Interval(1, None, integer=True),),
        "crossover_probability": (Interval(0, 1),),
        "mutation_probability": (Interval(0, 1),),
        "hash_probability": (Interval(0, 1),),
        "effector_fraction": (Interval(0, 1),),
        "cover_effector_probability": (Interval(0, 1),),
        "mutespec_threshold": (Options((None,)), Interval(0, None, low_open=True)),
        "mutespec_min_samples": (Interval(2, None, integer=True),),
        "inhibition_threshold": (Options((None,)), Interval(0, 1, high_open=True)),
        "random_state": (RandomState(),),
        "match_effector_messages": (Options((True, False)),),
    }

    posts_internal = True
    """False in a subclass whose internal classifiers never post (:class:`shaping.architectures.StimulusResponseLCS`)."""

    def __init__(self, *, n_classifiers: int = 300, message_length: int = 6, tag_length: int = 2,
                 effector_length: int = 4, internal_tag: int = INTERNAL_TAG, effector_tag: int = EFFECTOR_TAG,
                 message_list_length: int = 1, initial_strength: float = 100.0, bid_coefficient: float = 0.1,
                 bid_specificity_exponent: float = 0.0, life_tax: float = 0.005, share_reinforcement: bool = True,
                 ga_trigger: str = "energy", ga_period: int = 500, energy_window: int = 50,
                 ga_max_period: int | None = None, ga_n_replaced: int = 30, crossover_probability: float = 1.0,
                 mutation_probability: float = 0.01, hash_probability: float = 0.33, effector_fraction: float = 0.9,
                 cover_effector_probability: float = 0.1, mutespec_threshold: float | None = 1.25,
                 mutespec_min_samples: int = 10, inhibition_threshold: float | None = 0.3,
                 random_state: int | np.random.Generator | None = None,
                 match_effector_messages: bool = True) -> None:
        self.n_classifiers = n_classifiers
        self.message_length = message_length
        self.tag_length = tag_length
        self.effector_length = effector_length
        self.internal_tag = internal_tag
        self.effector_tag = effector_tag
        self.message_list_length = message_list_length
        self.initial_strength = initial_strength
        self.bid_coefficient = bid_coefficient
        self.bid_specificity_exponent = bid_specificity_exponent
        self.life_tax = life_tax
        self.share_reinforcement = share_reinforcement
        self.ga_trigger = ga_trigger
        self.ga_period = ga_period
        self.energy_window = energy_window
        self.ga_max_period = ga_max_period
        self.ga_n_replaced = ga_n_replaced
        self.crossover_probability = crossover_probability
        self.mutation_probability = mutation_probability
        self.hash_probability = hash_probability
        self.effector_fraction = effector_fraction
        self.cover_effector_probability = cover_effector_probability
        self.mutespec_threshold = mutespec_threshold
        self.mutespec_min_samples = mutespec_min_samples
        self.inhibition_threshold = inhibition_threshold
        self.random_state = random_state
        self.match_effector_messages = match_effector_messages

    @classmethod
    def lcs0(cls, **params: Any) -> "ClassifierSystem":
        """The basic LCS0: GA every ``ga_period`` cycles, no mutespec, no inhibition (§2)."""
        return cls(**{"ga_trigger": "period", "mutespec_threshold": None, "inhibition_threshold": None, **params})

    # ------------------------------------------------------------------ set-up

    def reset(self, *, rules: Sequence[tuple[str, str, str]] | None = None) -> "ClassifierSystem":
        """Validate the parameters, draw a random population (or load ``rules``) and empty ML.

        Args:
            rules: Optional ``(condition1, condition2, action)`` strings, one per classifier, all
                given the initial strength; without it the population is random (L80).

        Returns:
            self.
        """
        self._validate()
        k, n = self.message_length, self.n_classifiers
        self.rng_ = np.random.default_rng(self.random_state)
        self._full = (1 << k) - 1
        self._payload_shift = k - self.tag_length
        self._payload_mask = (1 << self._payload_shift) - 1
        self._internal_head = self.internal_tag << self._payload_shift  # the tag of every posted internal message
        self._effector_shift = k - self.tag_length - self.effector_length
        self._bit_weights = (1 << np.arange(k - 1, -1, -1)).astype(np.int64)
        self._use_bid_factor = bool(self.bid_specificity_exponent)  # bids weighted by spec^beta
        self._floor_weight = _WEIGHT_FLOOR / self.bid_coefficient  # the bid floor as a roulette weight
        if rules is None:
            care = self._random_masks(2 * n, 1.0 - self.hash_probability).reshape(2, n)
            value = self.rng_.integers(0, 1 << k, size=(2, n), dtype=np.int64) & care
            action = self._random_actions(n)
        else:
            if len(rules) != n:
                raise MessageError(f"reset: {len(rules)} rules given for n_classifiers={n}")
            parsed = [(parse_condition(c1, k), parse_condition(c2, k), parse_action(a, k)) for c1, c2, a in rules]
            care = np.array([[p[0][0] for p in parsed], [p[1][0] for p in parsed]], dtype=np.int64)
            value = np.array([[p[0][1] for p in parsed], [p[1][1] for p in parsed]], dtype=np.int64)
            action = np.array([p[2] for p in parsed], dtype=np.int64)
        # the population in two arrays the cycle's kernels take whole (layout in shaping._kernels)
        K = _kernels
        self._ints = np.zeros(K.INT_ROWS * n, dtype=np.int64)
        self._care = self._ints[K.I_CARE * n : (K.I_CARE + 2) * n]  # flat: condition c of classifier i at c * n + i
        self._value = self._ints[K.I_VALUE * n : (K.I_VALUE + 2) * n]
        self.care_ = self._care.reshape(2, n)
        self.value_ = self._value.reshape(2, n)
        self.care_[:], self.value_[:] = care, value
        self.action_ = self._ints[K.I_ACTION * n : (K.I_ACTION + 1) * n]
        self.action_[:] = action
        self._effector_code = self._ints[K.I_CODE * n : (K.I_CODE + 1) * n]
        self._is_effector = self._ints[K.I_EFFECTOR * n : (K.I_EFFECTOR + 1) * n]
        self._has_hash = self._ints[K.I_HASH * n : (K.I_HASH + 1) * n]
        self._everyone = np.ones(n, dtype=bool)  # the mask of matching without inhibition
        self._floats = np.zeros((7, n))
        self.strength_, self._bid_factor = self._floats[0], self._floats[1]
        self.strength_[:] = float(self.initial_strength)
        self._bid_factor[:] = float(self.bid_coefficient)
        self._bid_table = specificity_powers(2 * k, self.bid_coefficient, self.bid_specificity_exponent)
        # per classifier: rewards received, their sum, sum of squares, variance, variance ranked by mutespec
        self._reward_statistics = self._floats[2:]
        self._reward_count, _, _, self._reward_var, self._mutespec_var = self._reward_statistics  # row views
        self._work = np.zeros(0, dtype=np.int64)
        self._layout(n_environment=4)
        self._config = np.zeros(K.C_BID_TABLE + self._bid_table.size)
        self._config[K.C_BID_TABLE :] = self._bid_table
        self._configure()
        self._uniforms = np.zeros(_UNIFORM_BLOCK + 8)  # the buffer of _uniform (see _refill)
        self._refresh(np.arange(n))
        self._lazy = False  # message_list_, match_set_ and winners_ are built when read (see act)
        self._message_list: MessageList | None = None
        self._match_set: MatchSet | None = None
        self._winners: tuple[np.ndarray, np.ndarray] | None = None
        self._pending = False
        self._restart_energy_window()  # and _bind()
        self.ga_cycles_: list[int] = []
        self.n_covered_ = 0
        return self

    def _validate(self) -> None:
        params = self.get_params()
        validate(type(self).__name__, params, self._parameter_constraints)
        k, tag = self.message_length, self.tag_length
        name = type(self).__name__
        if tag >= k:
            raise ParameterError(f"{name}: tag_length={tag} must be below message_length={k}")
        if tag + self.effector_length > k:
            raise ParameterError(f"{name}: tag_length + effector_length = {tag + self.effector_length} "
                               f"exceeds message_length={k}")
        for field in ("internal_tag", "effector_tag"):
            if params[field] >= 1 << tag:
                raise ParameterError(f"{name}: {field}={params[field]} does not fit in tag_length={tag} bits")
        if self.internal_tag == self.effector_tag:
            raise ParameterError(f"{name}: internal_tag and effector_tag are both {self.effector_tag}")
        if 2 * self.ga_n_replaced > self.n_classifiers:
            raise ParameterError(f"{name}: ga_n_replaced={self.ga_n_replaced} must be at most "
                               f"n_classifiers // 2 = {self.n_classifiers // 2}")

    def _random_masks(self, count: int, p_one: float) -> np.ndarray:
        """``count`` k-bit integers whose bits are 1 with probability ``p_one``."""
        bits = self.rng_.random((count, self.message_length)) < p_one
        return bits.astype(np.int64) @ self._bit_weights

    def _random_actions(self, count: int) -> np.ndarray:
        """Random action messages: effector tag with probability ``effector_fraction``, else internal."""
        tags = np.where(self.rng_.random(count) < self.effector_fraction, self.effector_tag, self.internal_tag)
        rest = self.rng_.integers(0, 1 << self._payload_shift, size=count, dtype=np.int64)
        return (tags.astype(np.int64) << self._payload_shift) | rest

    def _refresh(self, rows: np.ndarray) -> None:
        """Recompute the per-classifier caches of ``rows`` and clear their reward statistics."""
        self._n_varied -= _kernels.refresh(rows, *self._cache_arguments())
        self._refresh_bid_factors(rows)

    def _cache_arguments(self) -> tuple:
        """The arguments of :func:`shaping._kernels.refresh` after ``rows``."""
        return (self.action_, self._care, self._payload_shift, (1 << self.tag_length) - 1, self.effector_tag,
                self._effector_shift, (1 << self.effector_length) - 1, self._full, self._is_effector,
                self._effector_code, self._has_hash, self._reward_statistics)

    def _refresh_bid_factors(self, rows: np.ndarray) -> None:
        """c_bid * spec^beta of rewritten ``rows`` (nothing to do when beta = 0), from the table of
        :func:`specificity_powers` indexed by the number of non-``#`` bits."""
        if not self.bid_specificity_exponent:
            return
        n = self.n_classifiers
        if rows.size <= 2:  # covers and mutespec: Python ints beat NumPy's per-call overhead
            for r in rows.tolist():
                self._bid_factor[r] = self._bid_table[int(self._care[r]).bit_count() + int(self._care[r + n]).bit_count()]
        else:
            care = self.care_[:, rows]
            self._bid_factor[rows] = self._bid_table[np.bitwise_count(care[0]) + np.bitwise_count(care[1])]

    def _write(self, rows: np.ndarray, care: np.ndarray, value: np.ndarray, action: np.ndarray,
               strength: np.ndarray | float) -> None:
        """Overwrite the classifiers at ``rows`` (the population size stays |CS|).

        ``care`` and ``value`` are int64 ``(2, len(rows))``; ``strength`` is one value or one per row.
        """
        strength = strength if isinstance(strength, np.ndarray) else np.full(rows.size, float(strength))
        self._n_varied -= _kernels.write(rows, care, value, action, strength, self._value, self.strength_,
                                         *self._cache_arguments())
        self._rewritten(rows)

    def _rewritten(self, rows: np.ndarray) -> None:
        """After :func:`shaping._kernels.write`: bid factors, and replaced classifiers leave the posters
        (of this cycle's message list while a cycle is open, else of the next cycle's)."""
        self._refresh_bid_factors(rows)
        K, work = _kernels, self._work
        if self._pending:
            _kernels.drop_posters(work[work[K.O_CURRENT_TABLE] :], work[K.S_N_MESSAGES] - work[K.S_N_ENVIRONMENT], rows)
            if self._message_list is not None:  # keep a message list already read in step
                gone = set(rows.tolist())
                self._message_list.posters[:] = [[i for i in p if i not in gone] for p in self._message_list.posters]
        else:
            _kernels.drop_posters(work[work[K.O_NEXT_TABLE] :], work[K.S_N_POSTED], rows)

    def _layout(self, n_environment: int) -> None:
        """Lay out the work array (see :mod:`shaping._kernels`) with room for ``n_environment``
        sensor messages, keeping its content, and the ``hits`` buffer of matching to fit."""
        K, n = _kernels, self.n_classifiers
        sizes = (n, 2 * n + 2, 2 * n + 2, n, n, n, n_environment + n)
        offsets = np.cumsum((K.WORK_HEADER, *sizes[:-1]))
        work = np.zeros(offsets[-1] + sizes[-1], dtype=np.int64)
        work[: self._work.size] = self._work
        (work[K.O_NEXT_VALUES], work[K.O_NEXT_TABLE], work[K.O_CURRENT_TABLE], work[K.O_MATCHED],
         work[K.O_EFFECTOR_WINNERS], work[K.O_INTERNAL_WINNERS], work[K.O_MESSAGES]) = offsets
        work[K.W_N], work[K.W_TABLE_SIZE] = n, 2 * n + 2
        if not self._work.size:
            work[work[K.O_NEXT_TABLE]] = work[work[K.O_CURRENT_TABLE]] = 1  # no messages posted yet
        self._work, self._n_environment_room = work, n_environment
        self._hits = np.zeros((n_environment + n, 2 * n), dtype=bool)

    def _configure(self) -> None:
        """Copy the parameters the cycle reads into the work and config arrays (see :meth:`set_params`)."""
        K, work, config = _kernels, self._work, self._config
        work[K.W_LENGTH] = self.message_length
        work[K.W_CAPACITY] = self.message_list_length if self.posts_internal else 0
        work[K.W_USE_BID_FACTOR], work[K.W_INHIBIT] = self._use_bid_factor, self.inhibition_threshold is not None
        work[K.W_SHARE], work[K.W_MIN_SAMPLES] = self.share_reinforcement, self.mutespec_min_samples
        work[K.W_RECORD], work[K.W_TAXED] = self.mutespec_threshold is not None, bool(self.life_tax)
        work[K.W_MATCH_EFFECTOR], work[K.W_EFFECTOR_SHIFT] = self.match_effector_messages, self._effector_shift
        work[K.W_PAYLOAD_SHIFT], work[K.W_PAYLOAD_MASK] = self._payload_shift, self._payload_mask
        work[K.W_INTERNAL_HEAD], work[K.W_TAG_MASK] = self._internal_head, (1 << self.tag_length) - 1
        work[K.W_EFFECTOR_TAG], work[K.W_CODE_MASK] = self.effector_tag, (1 << self.effector_length) - 1
        work[K.W_FULL], work[K.W_PERIOD_TRIGGER] = self._full, self.ga_trigger == "period"
        work[K.W_GA_PERIOD], work[K.W_ENERGY_WINDOW] = self.ga_period, self.energy_window
        work[K.W_GA_MAX_PERIOD] = -1 if self.ga_max_period is None else self.ga_max_period
        work[K.W_N_COMMANDS] = 1 << self.effector_length
        config[K.C_BID_COEFFICIENT], config[K.C_FLOOR_WEIGHT] = self.bid_coefficient, self._floor_weight
        config[K.C_FLOOR], config[K.C_TAX_FACTOR] = _WEIGHT_FLOOR, 1.0 - self.life_tax
        config[K.C_INHIBITION] = 0.0 if self.inhibition_threshold is None else self.inhibition_threshold
        config[K.C_MUTESPEC] = 0.0 if self.mutespec_threshold is None else self.mutespec_threshold
        config[K.C_COVER_PROBABILITY] = self.cover_effector_probability
        if hasattr(self, "_energy_window") and self._energy_window[0].shape[1] < 2 * self.energy_window + 2:
            self._fit_energy_window()  # energy_window raised mid-run
        self._compiled = not any(getattr(type(self), name) is not getattr(ClassifierSystem, name)
                                 for name in _CYCLE_METHODS)

    def set_params(self, **params: Any) -> "ClassifierSystem":
        """Set parameters (scikit-learn's). On a reset system the next cycle uses them: the
        compiled cycle reads copies made here (a parameter assigned directly counts from
        :meth:`reset` on)."""
        super().set_params(**params)
        if hasattr(self, "_work"):
            self._configure()
        return self

    def _counter(index: int, doc: str) -> property:  # noqa: N805 (a helper of the class body)
        def get(self) -> int:
            if not hasattr(self, "_work"):
                raise AttributeError(doc)
            return int(self._work[index])

        def put(self, value: int) -> None:
            self._work[index] = value

        return property(get, put, doc=doc)

    n_cycles_ = _counter(_kernels.S_N_CYCLES, "Cycles completed.")
    n_mutespec_ = _counter(_kernels.S_N_MUTESPEC, "Mutespec applications.")
    _n_varied = _counter(_kernels.S_N_VARIED, "Classifiers with two or more rewards.")
    _since_ga = _counter(_kernels.S_SINCE_GA, "Cycles since the last GA call.")
    del _counter

    def _check_initialised(self) -> None:
        if not hasattr(self, "strength_"):
            raise NotInitialised(f"{type(self).__name__}: call reset() or step() first")

    # ------------------------------------------------------------------ performance system

    def act(self, messages: int | Sequence[int] | np.ndarray, *, learning: bool = True) -> int | None:
        """Perceive, match, resolve the conflict among effector classifiers and run the auction.

        Args:
            messages: The tagged environment messages of this cycle (MLENV), as ``k``-bit ints.
            learning: False for a frozen cycle (L207): the cover detector, a rule-discovery
                operator, does not run, so a frozen module's population does not change.

        Returns:
            The executed motor command (the ``effector_length`` bits after the tag), or None when
            no effector classifier matched (the effectors get no message this cycle).
        """
        if not hasattr(self, "strength_"):
            self.reset()
        if self._pending:
            raise MessageError(f"{type(self).__name__}.act: the previous cycle was not closed by learn()")
        if type(messages) is int and 0 <= messages <= self._full:
            environment = messages  # the kernel puts it in place
        else:
            environment = -1
            self._place_environment(self._environment_messages(messages))
        self._lazy, self._message_list, self._match_set, self._winners = True, None, None, None
        self._pending = True  # from here a rewritten classifier leaves this cycle's posters
        status, command = _kernels.perform(0, learning, self._compiled, environment, *self._perform_arrays)
        if status or not self._compiled:
            command = self._finish_act(status, command, learning)
        return None if command < 0 else command

    def _place_environment(self, values: list[int]) -> None:
        """Put the sensor messages where the match kernel reads them, with room made for them."""
        K = _kernels
        if len(values) > self._n_environment_room:
            self._layout(n_environment=len(values))
            self._bind()
        work = self._work
        work[work[K.O_MESSAGES] : work[K.O_MESSAGES] + len(values)] = values
        work[K.S_N_ENVIRONMENT] = len(values)

    def _finish_act(self, status: int, command: int, learning: bool) -> int:
        """The rest of :meth:`act` where Python draws, or where a subclass overrides a step."""
        K, work, compiled, arrays = _kernels, self._work, self._compiled, self._perform_arrays
        if status == K.COVER_DETECTOR:  # no active classifier is matched by MLENV alone
            self.cover_detector(self.match_set_)
            if compiled:
                matched = np.concatenate((self._match_set.effector, self._match_set.internal))
                work[work[K.O_MATCHED] : work[K.O_MATCHED] + matched.size] = matched
                work[K.S_N_EFFECTOR], work[K.S_N_INTERNAL] = self._match_set.effector.size, self._match_set.internal.size
                status, command = _kernels.perform(1, learning, compiled, -1, *arrays)
        if status == K.REFILL:
            self._refill()
            status, command = _kernels.perform(1, learning, compiled, -1, *arrays)
        if status == K.DRAW_AUCTION:  # |MLI| > 1 draws from the Generator itself
            self._post_winners(internal=self.auction(self.match_set_))
        if not compiled:
            action, effector_winners = self.resolve_conflict(self.match_set_)
            self._post_winners(effector_winners, self.auction(self._match_set))
            command = -1 if action is None else action
        return command

    def _post_winners(self, effector: np.ndarray | None = None, internal: np.ndarray | None = None) -> None:
        """Record winners chosen in Python where the compiled cycle keeps them."""
        K, work = _kernels, self._work
        for winners, offset, count in ((effector, K.O_EFFECTOR_WINNERS, K.S_N_EFFECTOR_WINNERS),
                                       (internal, K.O_INTERNAL_WINNERS, K.S_N_INTERNAL_WINNERS)):
            if winners is not None:
                work[work[offset] : work[offset] + winners.size] = winners
                work[count] = winners.size

    @property
    def message_list_(self) -> MessageList | None:
        """The message list matched by the last :meth:`act` (built when first read)."""
        if self._message_list is None and self._lazy:
            K, work = _kernels, self._work
            n_environment, n_messages = int(work[K.S_N_ENVIRONMENT]), int(work[K.S_N_MESSAGES])
            values = work[work[K.O_MESSAGES] : work[K.O_MESSAGES] + n_messages].tolist()
            table = work[work[K.O_CURRENT_TABLE] :]
            posters = [table[table[j] : table[j + 1]].tolist() for j in range(n_messages - n_environment)]
            self._message_list = MessageList(values[:n_environment], values[n_environment:], posters,
                                             int(work[K.S_N_CURRENT_INTERNAL]))
        return self._message_list

    @property
    def match_set_(self) -> MatchSet | None:
        """The match set of the last :meth:`act` (built when first read; the cover detector may
        change it before :meth:`learn`, which then uses its ``hits``)."""
        if self._match_set is None and self._lazy:
            K, work = _kernels, self._work
            message_list = self.message_list_
            start, n_effector, n_internal = work[K.O_MATCHED], work[K.S_N_EFFECTOR], work[K.S_N_INTERNAL]
            self._match_set = MatchSet(message_list, self._hits[: len(message_list)].copy(),
                                       work[start : start + n_effector].copy(),
                                       work[start + n_effector : start + n_effector + n_internal].copy())
        return self._match_set

    @property
    def winners_(self) -> tuple[np.ndarray, np.ndarray]:
        """``(effector, internal)`` winners of the last :meth:`act` (built when first read)."""
        if self._winners is None:
            if not self._lazy:
                raise AttributeError("winners_: no cycle has run")
            K, work = _kernels, self._work
            self._winners = tuple(work[work[offset] : work[offset] + work[count]].copy()
                                  for offset, count in ((K.O_EFFECTOR_WINNERS, K.S_N_EFFECTOR_WINNERS),
                                                        (K.O_INTERNAL_WINNERS, K.S_N_INTERNAL_WINNERS)))
        return self._winners

    def _environment_messages(self, messages: int | Sequence[int] | np.ndarray) -> list[int]:
        """The environment messages as a list of ints, checked to be k-bit integers."""
        if type(messages) is int:
            values = [messages]
        else:
            array = np.atleast_1d(np.asarray(messages))
            if array.ndim != 1 or array.size == 0 or array.dtype.kind not in "iu":
                raise MessageError(f"act: messages must be one or more integers, got {messages!r}")
            values = array.tolist()
        if min(values) < 0 or max(values) > self._full:
            raise MessageError(f"act: messages {values} must be {self.message_length}-bit integers")
        return values

    def inhibition(self) -> np.ndarray | None:
        """ICS dynamic inhibition (L111): the mask of classifiers with Str >= h * mean Str.

        Inhibited classifiers are not matched, except in a cycle where no active effector
        classifier matches: then :meth:`act` matches the whole population, so that a stimulus
        whose responders were all punished below the threshold is still answered (a proposal;
        without it such a stimulus can stay unanswered for good).

        Returns None when inhibition is off (every classifier takes part). :meth:`act` applies the
        same test inside the match kernel rather than calling this.
        """
        if self.inhibition_threshold is None:
            return None
        return _kernels.active(self.strength_, self.inhibition_threshold)

    def match(self, message_list: MessageList, active: np.ndarray | None = None) -> MatchSet:
        """Match every (active) classifier against every message.

        A condition matches a message iff ``message & care == value``; a classifier is in the
        match set iff each of its two conditions matches at least one message (L80, L351). One
        compiled pass over the population (:func:`shaping._kernels.match`).

        Args:
            active: Optional boolean mask of the classifiers that may match (see :meth:`inhibition`).
        """
        return self._match(message_list, active)[0]

    def _match(self, message_list: MessageList, active: np.ndarray | None,
               inhibit: bool = False) -> tuple[MatchSet, bool]:
        """The match set and whether some active classifier is matched by MLENV alone.

        ``inhibit`` applies :meth:`inhibition` in the kernel (the same test as
        :func:`shaping._kernels.active`, without a separate call).
        """
        hits = np.empty((len(message_list), 2 * self.n_classifiers), dtype=bool)
        matched, n_effector, by_environment = _kernels.match(
            message_list.values, message_list.n_environment, self._care, self._value, self._is_effector,
            self._everyone if active is None else active, self.strength_, inhibit,
            self.inhibition_threshold if inhibit else 0.0, hits)
        return MatchSet(message_list, hits, matched[:n_effector], matched[n_effector:]), by_environment

    def _mean_strength(self) -> float:
        """``strength_.mean()`` by NumPy's pairwise sum, compiled (:func:`shaping._kernels.total`):
        the same on every CPU."""
        return _kernels.total(self.strength_) / self.n_classifiers

    def _uniform(self) -> float:
        """A uniform draw in [0, 1) from ``rng_``, buffered because one Generator call costs ~1 us."""
        K, work = _kernels, self._work
        if not work[K.S_N_UNIFORMS]:
            self._refill()
        work[K.S_N_UNIFORMS] -= 1
        return float(self._uniforms[work[K.S_N_UNIFORMS]])

    def _refill(self) -> None:
        """Draw the next block of the uniform buffer, which is taken from the end: the block goes
        before the draws still left, so they come first (a kernel asks for it ahead of a pair of
        draws with no other use of the Generator between them: the stream is the same)."""
        left = int(self._work[_kernels.S_N_UNIFORMS])
        self._uniforms[_UNIFORM_BLOCK : _UNIFORM_BLOCK + left] = self._uniforms[:left].copy()
        self._uniforms[:_UNIFORM_BLOCK] = self.rng_.random(_UNIFORM_BLOCK)
        self._work[_kernels.S_N_UNIFORMS] = _UNIFORM_BLOCK + left

    def _roulette(self, classifiers: np.ndarray) -> int:
        """Position in ``classifiers`` drawn with probability proportional to max(bid, floor).

        Only the ratios of bids matter, so the weights are strengths (times spec^beta) floored at
        floor / c_bid (:func:`shaping._kernels.roulette`).
        """
        return _kernels.roulette(classifiers, self.strength_, self._bid_factor, self.bid_coefficient,
                                 self._use_bid_factor, self._floor_weight, self._uniform())

    def resolve_conflict(self, match_set: MatchSet) -> tuple[int | None, np.ndarray]:
        """Conflict resolution (L81): choose the action by a bid-proportional roulette over MS-eff.

        Every MS-eff classifier proposing the chosen motor command posts to MLEFF; the conflicting
        ones are discarded (box 2.4 step 7).

        Returns:
            ``(action, winners)``: the motor command (None if MS-eff is empty) and the MLEFF posters.
        """
        effector = match_set.effector
        if effector.size == 0:
            return None, _EMPTY
        action, winners = _kernels.resolve(effector, self._effector_code, self.strength_, self._bid_factor,
                                           self.bid_coefficient, self._use_bid_factor, self._floor_weight,
                                           self._uniform() if effector.size > 1 else 0.0)
        return int(action), winners

    def auction(self, match_set: MatchSet) -> np.ndarray:
        """The auction (L81): draw |MLI| classifiers of MS-int without replacement, in proportion to bid.

        If MS-int has no more classifiers than the message list holds, all of them post; none
        does in a class whose ``posts_internal`` is False.
        """
        internal = match_set.internal
        capacity = self.message_list_length if self.posts_internal else 0
        if internal.size <= capacity:
            return internal
        if capacity == 0:
            return internal[:0]
        if capacity == 1:
            winner = self._roulette(internal)
            return internal[winner : winner + 1]
        return _kernels.auction(internal, self.strength_, self._bid_factor, self.bid_coefficient,
                                self._use_bid_factor, _WEIGHT_FLOOR, self.rng_.random(internal.size), capacity)

    # ------------------------------------------------------------------ credit apportionment

    def learn(self, reinforcement: float | None) -> None:
        """Close the cycle opened by :meth:`act`: bucket brigade, reinforcement, tax, rule discovery.

        Args:
            reinforcement: The trainer's reinforcement for the executed action (reward > 0,
                punishment < 0). None means the module is frozen (L207): it posts its messages
                and keeps performing, but no strength, tax or rule changes.

        :meth:`bucket_brigade` (effector then internal winners), :meth:`reinforce` (effector
        winners), :meth:`tax`, the posting of the next cycle's messages and rule discovery run in
        :func:`shaping._kernels.close`, which calls the kernels those methods call and stops
        where Python must draw (see :meth:`act`).
        """
        if not self._pending:
            raise MessageError(f"{type(self).__name__}.learn: no cycle is open; call act() first")
        self._pending = False
        reinforced = reinforcement is not None
        if reinforced:
            reinforcement = float(reinforcement)
            if not math.isfinite(reinforcement):
                raise MessageError(f"learn: reinforcement must be finite, got {reinforcement}")
        arrays = self._close_arrays if self._match_set is None else self._read_hits()
        code = _kernels.close(_kernels.STAGE_CREDIT, reinforcement if reinforced else 0.0, reinforced,
                              self._compiled, *arrays)
        if code:
            self._finish_learn(code)
        if reinforced and not self._compiled:
            self._discover_rules()

    def _finish_learn(self, code: int) -> None:
        """The rest of :meth:`learn` from where :func:`shaping._kernels.close` stopped for Python."""
        K, arrays = _kernels, self._close_arrays if self._match_set is None else self._read_hits()
        while code != K.DONE:
            status = code & 7
            if status == K.REFILL:
                self._refill()
            elif status == K.COVER_EFFECTOR:
                self._cover_command()
            else:
                self.ga()  # lays out a new energy window
                arrays = self._close_arrays if self._match_set is None else self._read_hits()
            code = _kernels.close(code >> 3, 0.0, True, True, *arrays)

    def _read_hits(self) -> tuple:
        """The arguments of :func:`shaping._kernels.close` when ``match_set_`` was read in this
        cycle: its ``hits``, which the cover detector may have changed, stand for the buffer's."""
        return (*self._close_arrays[:5], self._match_set.hits, *self._energy_window)

    def step(self, messages: int | Sequence[int] | np.ndarray, execute: Callable[[int | None], float | None], *,
             learning: bool = True) -> tuple[int | None, float | None]:
        """One cycle: perceive ``messages`` -> match -> auction -> act -> reinforcement -> learning.

        Args:
            messages: This cycle's environment messages (see :meth:`act`).
            execute: Called with the chosen motor command (or None); it performs the action and
                returns the trainer's reinforcement (None = no trainer this cycle).
            learning: False runs the cycle frozen (performance only, L207).

        Returns:
            ``(action, reinforcement)``.
        """
        action = self.act(messages, learning=learning)
        reinforcement = execute(action)
        self.learn(reinforcement if learning else None)
        return action, reinforcement

    def bucket_brigade(self, match_set: MatchSet, winners: np.ndarray) -> None:
        """Winners pay their bids to the classifiers whose messages matched their conditions (L86).

        A winner's bid is split equally among the distinct messages matching its conditions; the
        share of a posted message is split among its posters, the share of an environment
        message is lost (§2.6.2, proposed).
        """
        _kernels.bucket_brigade(self.strength_, winners, self._bid_factor, self.bid_coefficient,
                                self._use_bid_factor, match_set.hits, match_set.message_list.n_environment,
                                self._poster_table(match_set.message_list))

    @staticmethod
    def _poster_table(message_list: MessageList) -> np.ndarray:
        """The posters of every posted message in one array, after the offsets where each
        message's posters start and the last one ends."""
        posters = message_list.posters
        return np.array([*accumulate(map(len, posters), initial=len(posters) + 1), *chain.from_iterable(posters)],
                        np.int64)

    def reinforce(self, reinforcement: float, classifiers: np.ndarray) -> None:
        """Give the trainer's reinforcement to the classifiers whose messages selected the action.

        Also records each one's reward R_C(t) for mutespec: the count, sum and sum of squares of
        its rewards, from which var(R_C) = E[R^2] - E[R]^2.
        """
        if classifiers.size == 0:
            return
        reward = reinforcement / classifiers.size if self.share_reinforcement else reinforcement
        self._n_varied += _kernels.reinforce(self.strength_, classifiers, reward, self._reward_statistics,
                                             self._has_hash, self.mutespec_min_samples,
                                             self.mutespec_threshold is not None)

    def tax(self) -> None:
        """Life tax (L86): every classifier loses ``life_tax`` of its strength each cycle."""
        if self.life_tax:
            _kernels.scale(self.strength_, 1.0 - self.life_tax)

    # ------------------------------------------------------------------ rule discovery

    def _discover_rules(self) -> None:
        self.cover_effector()
        self._since_ga += 1
        if self.ga_trigger == "period":
            due = self._since_ga >= self.ga_period
        else:
            due = self.energy_steady_state() or (
                self.ga_max_period is not None and self._since_ga >= self.ga_max_period)
        if due:
            self.ga()
        self.mutespec()

    def energy_steady_state(self) -> bool:
        """Record E_LCS(t) = sum of strengths and test the ICS steady state (L98-L102).

        Steady state: the last k energies all lie within [min, max] of the k energies before them
        (k = ``energy_window``); the window restarts after every GA call. One kernel call
        (:func:`shaping._kernels.energy_steady_state`), equal to :func:`is_steady_state` on the
        recorded energies.
        """
        if self._energy_window[0].shape[1] < 2 * self.energy_window + 2:
            self._fit_energy_window()
        return _kernels.energy_steady_state(self.strength_, self.energy_window, *self._energy_window)

    def _fit_energy_window(self) -> None:
        """Larger rings for an ``energy_window`` raised mid-run, the queues kept in order."""
        values, times, state = self._energy_window
        order = [(state[1 + 2 * q] + np.arange(state[2 + 2 * q])) % values.shape[1] for q in (0, 1)]
        self._restart_energy_window(n_energies=int(state[0]))
        for q in (0, 1):
            self._energy_window[0][q, : order[q].size] = values[q, order[q]]
            self._energy_window[1][q, : order[q].size] = times[q, order[q]]
            self._energy_window[2][2 + 2 * q] = order[q].size

    def _restart_energy_window(self, n_energies: int = 0) -> None:
        """Empty queues of the running max and min of the energy (see the kernel), in rings of
        ``2 * energy_window + 2`` slots, and ``n_energies`` recorded."""
        slots = 2 * self.energy_window + 2
        self._energy_window = (np.zeros((2, slots)), np.zeros((2, slots), dtype=np.int64),
                               np.array([n_energies, 0, 0, 0, 0], dtype=np.int64))
        self._bind()

    def _bind(self) -> None:
        """The arrays the cycle's two kernels take, kept together (rebuilt when one is replaced)."""
        self._perform_arrays = (self._ints, self._floats, self._work, self._config, self._uniforms, self._hits)
        self._close_arrays = (*self._perform_arrays, *self._energy_window)

    def ga(self) -> None:
        """The GA (L90-L95): the m strongest are mated at random, crossed at one point (Pc) and
        mutated (Pm); their m offspring replace the m weakest. Offspring start with the mean
        strength of their parents (proposed)."""
        m, k = self.ga_n_replaced, self.message_length
        order = np.argsort(self.strength_, kind="stable")
        weakest, strongest = order[:m], order[-m:]
        mothers = self.rng_.permutation(strongest)
        fathers = np.roll(mothers, 1) if m % 2 else mothers[np.arange(m) ^ 1]
        genome = self._genomes(mothers)
        partner = self._genomes(fathers)
        cut = self.rng_.integers(1, 3 * k, size=m)
        crossed = self.rng_.random(m) < self.crossover_probability
        pair_cut = np.where(crossed, cut, 3 * k)
        if m % 2 == 0:  # both children of a pair use the pair's cut point
            pair_cut[1::2] = pair_cut[0::2]
        take_partner = np.arange(3 * k) >= pair_cut[:, None]
        child = np.where(take_partner, partner, genome)
        self._mutate(child)
        care, value, action = self._pack(child)
        strength = (self.strength_[mothers] + self.strength_[fathers]) / 2.0
        self._write(weakest, care, value, action, strength)
        self.ga_cycles_.append(self.n_cycles_)
        self._since_ga = 0
        self._restart_energy_window()

    def _genomes(self, rows: np.ndarray) -> np.ndarray:
        """Symbol arrays ``(len(rows), 3k)``: conditions over {0, 1, 2=#}, then the action bits."""
        shifts = np.arange(self.message_length - 1, -1, -1)
        care = (self.care_[:, rows, None] >> shifts) & 1
        value = (self.value_[:, rows, None] >> shifts) & 1
        conditions = np.where(care == 1, value, 2)
        action = (self.action_[rows, None] >> shifts) & 1
        return np.concatenate((conditions[0], conditions[1], action), axis=1).astype(np.int8)

    def _pack(self, genome: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        k, w = self.message_length, self._bit_weights
        conditions = np.stack((genome[:, :k], genome[:, k : 2 * k]))
        care = (conditions != 2).astype(np.int64) @ w
        value = (conditions == 1).astype(np.int64) @ w
        return care, value, genome[:, 2 * k :].astype(np.int64) @ w

    def _mutate(self, genome: np.ndarray) -> None:
        """Mutation in place: a condition symbol becomes one of the other two, an action bit flips."""
        k = self.message_length
        flip = self.rng_.random(genome.shape) < self.mutation_probability
        shift = self.rng_.integers(1, 3, size=genome.shape).astype(np.int8)
        conditions = genome[:, : 2 * k]
        conditions[flip[:, : 2 * k]] = ((conditions + shift[:, : 2 * k]) % 3)[flip[:, : 2 * k]]
        actions = genome[:, 2 * k :]
        actions[flip[:, 2 * k :]] ^= 1

    def cover_detector(self, match_set: MatchSet) -> int:
        """Cover detector (L95): no classifier is matched by MLENV, so create one that is.

        Each condition copies a random environment message with each symbol turned into ``#``
        with probability p_#; the action is random. The newcomer replaces the weakest classifier
        outside the match set, gets the mean strength and joins this cycle's match set.

        Returns:
            The index of the new classifier.
        """
        environment = match_set.message_list.environment
        messages = environment[self.rng_.integers(0, environment.size, size=2)]
        care = self._random_masks(2, 1.0 - self.hash_probability)
        strength = self.strength_.copy()
        strength[match_set.effector] = np.inf
        strength[match_set.internal] = np.inf
        row = np.array([int(strength.argmin())])
        self._write(row, care[:, None], (messages & care)[:, None], self._random_actions(1), self._mean_strength())
        self.n_covered_ += 1
        r, n = int(row[0]), self.n_classifiers
        matched = match_set.message_list.values
        for c in (0, 1):
            match_set.hits[:, c * n + r] = matched & self._care[c * n + r] == self._value[c * n + r]
        if self._is_effector[r]:
            match_set.effector = np.append(match_set.effector, r)
        else:
            match_set.internal = np.append(match_set.internal, r)
        return r

    def cover_effector(self) -> int | None:
        """Cover effector (L95): with probability P_ce, if some motor command cannot be produced by
        any active classifier, create one that produces it, with random conditions. It replaces
        the weakest classifier and gets the mean strength.

        Returns:
            The index of the new classifier, or None.
        """
        if self._uniform() >= self.cover_effector_probability:
            return None
        return self._cover_command()

    def _cover_command(self) -> int | None:
        """The cover effector after its draw: a rule for a missing command, if there is one."""
        inhibit = self.inhibition_threshold is not None  # producers pass inhibition()
        missing = _kernels.missing_commands(self._is_effector, self._effector_code, self.strength_, inhibit,
                                            self.inhibition_threshold if inhibit else 0.0,
                                            1 << self.effector_length)
        if missing.size == 0:
            return None
        command = int(missing[self.rng_.integers(0, missing.size)])
        care = self._random_masks(2, 1.0 - self.hash_probability)
        value = self.rng_.integers(0, 1 << self.message_length, size=2, dtype=np.int64)
        padding = int(self.rng_.integers(0, 1 << self._effector_shift))
        action = (((self.effector_tag << self.effector_length) | command) << self._effector_shift) | padding
        row = np.array([int(self.strength_.argmin())])
        self._write(row, care[:, None], value[:, None], np.array([action]), self._mean_strength())
        self.n_covered_ += 1
        return int(row[0])

    def mutespec(self) -> int | None:
        """Mutespec (L105-L108): specialise the oscillating classifier with the highest variance.

        A classifier oscillates when the variance of the rewards it received is at least r times
        the mean variance over classifiers with two or more rewards. One ``#`` of its conditions,
        drawn uniformly, becomes 0 in one offspring and 1 in the other; the parent stays, the
        offspring replace the two weakest other classifiers and inherit the parent's strength.

        Returns:
            The parent's index, or None when no classifier oscillates.

        The rewrite (which ``#``, the two offspring, their caches) is one kernel call,
        :func:`shaping._kernels.specialise`, which writes through :func:`shaping._kernels.write`.
        """
        if self.mutespec_threshold is None:
            return None
        parent, variance, total_variance = _kernels.oscillator(self._mutespec_var, self._reward_var)
        if variance <= 0.0 or variance < self.mutespec_threshold * total_variance / self._n_varied:
            return None
        strength = self.strength_
        weakest = np.argsort(strength, kind="stable")[:3].tolist()  # ties by index, on every CPU
        rows = np.array([r for r in weakest if r != parent][:2])
        self._n_varied -= _kernels.specialise(parent, self._uniform(), rows, self.message_length, self._value,
                                              strength, *self._cache_arguments())
        self._rewritten(rows)
        self.n_mutespec_ += 1
        return parent

    # ------------------------------------------------------------------ inspection

    def classifiers(self) -> list[tuple[str, str, str, float]]:
        """The population as ``(condition1, condition2, action, strength)`` strings, for reading."""
        self._check_initialised()
        k = self.message_length
        return [(condition_string(self.care_[0, i], self.value_[0, i], k),
                 condition_string(self.care_[1, i], self.value_[1, i], k),
                 format(int(self.action_[i]), f"0{k}b"), float(self.strength_[i]))
                for i in range(self.n_classifiers)]

    def to_dict(self) -> dict:
        """The parameters and the population as JSON-ready data (``format_version`` 1).

        A Generator ``random_state`` cannot be written and is stored as None. Reinforcement
        statistics, the message list and the energy window are not kept: a module restored by
        :meth:`from_dict` starts a new run with the saved rules and strengths.
        """
        params = self.get_params()
        if not isinstance(params["random_state"], (int, type(None))):
            params["random_state"] = None
        return {"format_version": FORMAT_VERSION, "params": params,
                "classifiers": [list(c) for c in self.classifiers()]}

    @classmethod
    def from_dict(cls, data: dict) -> "ClassifierSystem":
        """Rebuild a classifier system saved by :meth:`to_dict`; errors name the bad key."""
        if not isinstance(data, dict):
            raise MessageError(f"ClassifierSystem.from_dict: expected a dict, got {type(data).__name__}")
        for key in ("format_version", "params", "classifiers"):
            if key not in data:
                raise MessageError(f"ClassifierSystem.from_dict: missing key {key!r}")
        if data["format_version"] != FORMAT_VERSION:
            raise MessageError(f"ClassifierSystem.from_dict: format_version={data['format_version']!r}, "
                               f"this version reads {FORMAT_VERSION}")
        params, rows = data["params"], data["classifiers"]
        unknown = set(params) - set(cls().get_params())
        if unknown:
            raise MessageError(f"ClassifierSystem.from_dict: unknown params {sorted(unknown)}")
        for i, row in enumerate(rows):
            if not (isinstance(row, (list, tuple)) and len(row) == 4 and isinstance(row[3], (int, float))):
                raise MessageError(f"ClassifierSystem.from_dict: classifiers[{i}] must be "
                                   f"[condition1, condition2, action, strength], got {row!r}")
        lcs = cls(**params).reset(rules=[tuple(row[:3]) for row in rows])
        lcs.strength_[:] = [float(row[3]) for row in rows]
        return lcs
