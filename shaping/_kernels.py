"""Compiled kernels of the classifier system's per-cycle work (numba).

A cycle works on a match set of a few dozen of 300 classifiers: as NumPy it was ~30 calls of ~1 us
overhead each whatever their size, as Python ~30 ns per bytecode. Each kernel does one procedure
of :mod:`shaping.system` in one call. They perform the same floating-point operations in the same
order as the Python/NumPy code they replaced (sums included: :func:`total` is NumPy's pairwise
sum), so fixed-seed runs are the same bit for bit (``tests/shaping/test_lcs_fingerprint.py``).
Random draws stay on the system's Generator, drawn in Python at the same moments as before
(see "the cycle" below), so the random stream is unchanged. No kernel uses fast-math, parallel
loops or a transcendental function other than the C library's ``log`` (portability).
``cache=True`` keeps the compiled code in ``__pycache__``: only the first use on a machine (or
after this file changes) compiles, ~4 s.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_PAIRWISE_BLOCK = 128  # NumPy's PW_BLOCKSIZE


@njit(cache=True)
def _block_sum(a: np.ndarray, lo: int, n: int) -> float:
    """NumPy's sum of a block of at most 128 values: eight interleaved partial sums."""
    if n < 8:
        res = 0.0
        for i in range(lo, lo + n):
            res += a[i]
        return res
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    i = lo + 8
    end = lo + n - n % 8
    while i < end:
        r0 += a[i]
        r1 += a[i + 1]
        r2 += a[i + 2]
        r3 += a[i + 3]
        r4 += a[i + 4]
        r5 += a[i + 5]
        r6 += a[i + 6]
        r7 += a[i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    for j in range(i, lo + n):
        res += a[j]
    return res


@njit(cache=True)
def total(a: np.ndarray) -> float:
    """``np.add.reduce(a)`` of a 1-d float64 array, bit for bit, without NumPy's call overhead.

    NumPy's pairwise summation (numpy/_core/src/umath/loops_utils.h.src): blocks of up to 128
    values, halves (cut at a multiple of 8) added recursively. The recursion is unrolled onto a
    stack because numba's cache cannot reload self-recursive functions (they crash).
    """
    if a.size <= _PAIRWISE_BLOCK:
        return _block_sum(a, 0, a.size)
    # post-order walk: (lo, n, halves done); partial sums wait on `sums`
    todo = np.empty((128, 3), dtype=np.int64)
    sums = np.empty(128)
    todo[0, 0], todo[0, 1], todo[0, 2] = 0, a.size, 0
    n_todo, n_sums = 1, 0
    while n_todo:
        n_todo -= 1
        lo, n, done = todo[n_todo, 0], todo[n_todo, 1], todo[n_todo, 2]
        if done:
            sums[n_sums - 2] += sums[n_sums - 1]
            n_sums -= 1
        elif n <= _PAIRWISE_BLOCK:
            sums[n_sums] = _block_sum(a, lo, n)
            n_sums += 1
        else:
            half = n // 2
            half -= half % 8
            todo[n_todo, 2] = 1
            todo[n_todo + 1, 0], todo[n_todo + 1, 1], todo[n_todo + 1, 2] = lo + half, n - half, 0
            todo[n_todo + 2, 0], todo[n_todo + 2, 1], todo[n_todo + 2, 2] = lo, half, 0
            n_todo += 3
    return sums[0]


@njit(cache=True)
def _inhibition_bound(strength: np.ndarray, threshold: float) -> float:
    """The ICS inhibition bound: threshold * mean Str (the mean as ``total(strength) / n``)."""
    return threshold * total(strength) / strength.size


@njit(cache=True)
def active(strength: np.ndarray, threshold: float) -> np.ndarray:
    """ICS inhibition mask: Str >= threshold * mean Str (the mean as ``total(strength) / n``)."""
    return strength >= _inhibition_bound(strength, threshold)


@njit(cache=True)
def match(messages: np.ndarray, n_environment: int, care: np.ndarray, value: np.ndarray,
          is_effector: np.ndarray, active: np.ndarray, strength: np.ndarray, inhibit: bool,
          threshold: float, hits: np.ndarray):
    """Match the active classifiers against the message list.

    Args:
        messages: The message list, MLENV first (``n_environment`` of them).
        care, value: Flat ``(2n,)`` condition masks and values, condition c of classifier i at c*n+i.
        active: Boolean mask of the classifiers that may match.
        strength, inhibit, threshold: With ``inhibit``, a classifier must also pass ICS inhibition
            (the test of :func:`active`, applied here to save a call and a mask per cycle).
        hits: Filled with ``hits[j, c*n+i]`` = message j matches condition c of classifier i; a
            ``(len(messages), 2n)`` bool array given by the caller (cheaper than returning one).

    Returns:
        ``(matched, n_effector, by_environment)``: the sorted indices of the matched effector
        classifiers, then those of the matched internal ones (both conditions matched by some
        message, and active), in one array (one boxing, not two); how many are effectors; whether
        some active classifier has both conditions matched by MLENV alone (else the cover
        detector runs).
    """
    n = is_effector.size
    seen = np.zeros(2 * n, dtype=np.bool_)  # condition c matched by some message so far
    by_sensors = seen  # ... by some environment message (a copy once MLENV is done)
    for j in range(messages.size):
        m = messages[j]
        for c in range(2 * n):
            hit = m & care[c] == value[c]
            hits[j, c] = hit
            seen[c] |= hit
        if j + 1 == n_environment and j + 1 < messages.size:
            by_sensors = seen.copy()
    effector = np.empty(n, dtype=np.int64)
    internal = np.empty(n, dtype=np.int64)
    n_effector = n_internal = 0
    by_environment = False
    bound = _inhibition_bound(strength, threshold) if inhibit else 0.0
    for i in range(n):
        if not (seen[i] and seen[n + i]) or not active[i] or (inhibit and not strength[i] >= bound):
            continue
        by_environment |= by_sensors[i] and by_sensors[n + i]
        if is_effector[i]:
            effector[n_effector] = i
            n_effector += 1
        else:
            internal[n_internal] = i
            n_internal += 1
    matched = np.empty(n_effector + n_internal, dtype=np.int64)
    matched[:n_effector] = effector[:n_effector]
    matched[n_effector:] = internal[:n_internal]
    return matched, n_effector, by_environment


@njit(cache=True)
def missing_commands(is_effector: np.ndarray, effector_code: np.ndarray, strength: np.ndarray, inhibit: bool,
                     threshold: float, n_commands: int) -> np.ndarray:
    """The motor commands (ascending) that no effector classifier produces, counting with
    ``inhibit`` only those that pass ICS inhibition (the test of :func:`active`)."""
    produced = np.zeros(n_commands, dtype=np.bool_)
    bound = _inhibition_bound(strength, threshold) if inhibit else 0.0
    for i in range(is_effector.size):
        if is_effector[i] and (not inhibit or strength[i] >= bound):
            produced[effector_code[i]] = True
    return np.flatnonzero(~produced)


@njit(cache=True)
def roulette(classifiers: np.ndarray, strength: np.ndarray, bid_factor: np.ndarray, bid_coefficient: float,
             use_bid_factor: bool, floor: float, uniform: float) -> int:
    """Position in ``classifiers`` drawn with probability proportional to max(weight, floor).

    The weight is the strength (times spec^beta / c_bid with ``use_bid_factor``): only the ratios
    of bids matter. ``uniform`` is the draw in [0, 1); the position is that of the first running
    sum above ``uniform`` times the total (clipped to the last position should rounding reach it).
    """
    weights = np.empty(classifiers.size)
    for j in range(classifiers.size):
        w = strength[classifiers[j]]
        if use_bid_factor:
            w = w * bid_factor[classifiers[j]] / bid_coefficient
        weights[j] = w if w >= floor else floor
    running = 0.0
    for j in range(classifiers.size):
        running += weights[j]
        weights[j] = running
    target = uniform * running
    for j in range(classifiers.size):
        if weights[j] > target:
            return j
    return classifiers.size - 1


@njit(cache=True)
def auction(internal: np.ndarray, strength: np.ndarray, bid_factor: np.ndarray, bid_coefficient: float,
            use_bid_factor: bool, floor: float, uniforms: np.ndarray, capacity: int) -> np.ndarray:
    """The ``capacity`` winners of MS-int drawn without replacement in proportion to bid.

    Efraimidis-Spirakis: the largest keys log(u) / max(bid, floor), in decreasing order, ties
    to the earlier position. The log is the C library's, not NumPy's (whose code depends on the
    CPU's SIMD), and the selection is an explicit scan, not a partition whose order NumPy chooses.
    """
    keys = np.empty(internal.size)
    for j in range(internal.size):
        positive = max(strength[internal[j]], 0.0)
        bid = bid_factor[internal[j]] * positive if use_bid_factor else bid_coefficient * positive
        keys[j] = math.log(uniforms[j]) / (bid if bid >= floor else floor)
    taken = np.zeros(internal.size, dtype=np.bool_)
    winners = np.empty(capacity, dtype=np.int64)
    for q in range(capacity):
        best = -1
        for j in range(internal.size):
            if not taken[j] and (best < 0 or keys[j] > keys[best]):
                best = j
        taken[best] = True
        winners[q] = internal[best]
    return winners


@njit(cache=True)
def resolve(effector: np.ndarray, effector_code: np.ndarray, strength: np.ndarray, bid_factor: np.ndarray,
            bid_coefficient: float, use_bid_factor: bool, floor: float, uniform: float):
    """Conflict resolution over a non-empty MS-eff: ``(command, the classifiers proposing it)``.

    A single classifier wins without a draw (``uniform`` is then ignored).
    """
    if effector.size == 1:
        return effector_code[effector[0]], effector
    winner = roulette(effector, strength, bid_factor, bid_coefficient, use_bid_factor, floor, uniform)
    command = effector_code[effector[winner]]
    winners = np.empty(effector.size, dtype=np.int64)
    count = 0
    for i in effector:
        if effector_code[i] == command:
            winners[count] = i
            count += 1
    return command, winners[:count]


@njit(cache=True)
def bucket_brigade(strength: np.ndarray, winners: np.ndarray, bid_factor: np.ndarray, bid_coefficient: float,
                   use_bid_factor: bool, hits: np.ndarray, n_environment: int, posters: np.ndarray) -> None:
    """The (distinct) winners pay their bids to the posters of the messages that matched their
    conditions, in place on ``strength``.

    A bid is split equally among the messages matching a condition of its payer; a posted
    message's share is split among its posters (``posters[posters[j]:posters[j+1]]`` for posted
    message j: the table starts with the offsets), an environment message's share is lost.
    """
    n = strength.size
    if winners.size == 0:
        return
    bids = np.empty(winners.size)
    for k in range(winners.size):
        w = winners[k]
        s = strength[w]
        positive = s if s >= 0.0 else 0.0
        bids[k] = bid_factor[w] * positive if use_bid_factor else bid_coefficient * positive
    for k in range(winners.size):
        strength[winners[k]] -= bids[k]
    n_messages = hits.shape[0]
    if n_messages == n_environment:
        return
    for k in range(winners.size):
        w, n_matching = winners[k], 0
        for j in range(n_messages):
            n_matching += hits[j, w] or hits[j, n + w]
        bids[k] /= n_matching
    for j in range(n_environment, n_messages):
        lo, hi = posters[j - n_environment], posters[j - n_environment + 1]
        if hi == lo:
            continue
        payment = 0.0
        for k in range(winners.size):
            if hits[j, winners[k]] or hits[j, n + winners[k]]:
                payment += bids[k]
        if hi - lo > 1:
            payment /= hi - lo
        for p in posters[lo:hi]:
            strength[p] += payment


@njit(cache=True)
def credit(strength: np.ndarray, effector_winners: np.ndarray, internal_winners: np.ndarray,
           bid_factor: np.ndarray, bid_coefficient: float, use_bid_factor: bool, hits: np.ndarray,
           n_environment: int, posters: np.ndarray, reinforcement: float,
           share: bool, statistics: np.ndarray, has_hash: np.ndarray, min_samples: int, record: bool,
           tax_factor: float, taxed: bool) -> int:
    """One cycle's credit in one call: :func:`bucket_brigade` (effector then internal winners),
    :func:`reinforce` of the effector winners (``reinforcement`` split among them with ``share``)
    and, with ``taxed``, the life tax :func:`scale`. Returns :func:`reinforce`'s count."""
    winners = np.concatenate((effector_winners, internal_winners)) if internal_winners.size else effector_winners
    bucket_brigade(strength, winners, bid_factor, bid_coefficient, use_bid_factor, hits, n_environment,
                   posters)
    n_varied = 0
    if effector_winners.size:
        reward = reinforcement / effector_winners.size if share else reinforcement
        n_varied = reinforce(strength, effector_winners, reward, statistics, has_hash, min_samples, record)
    if taxed:
        scale(strength, tax_factor)
    return n_varied


@njit(cache=True)
def refresh(rows: np.ndarray, action: np.ndarray, care: np.ndarray, payload_shift: int, tag_mask: int,
            effector_tag: int, effector_shift: int, code_mask: int, full: int, is_effector: np.ndarray,
            effector_code: np.ndarray, has_hash: np.ndarray, statistics: np.ndarray) -> int:
    """Recompute the caches of rewritten classifiers ``rows`` (effector or not, motor command, has
    a ``#``) from their action and flat care masks, and clear their reward statistics. Returns how
    many of them had two or more rewards (they leave the mean variance of mutespec)."""
    n, n_varied = action.size, 0
    for r in rows:
        a = action[r]
        is_effector[r] = (a >> payload_shift) & tag_mask == effector_tag
        effector_code[r] = (a >> effector_shift) & code_mask
        has_hash[r] = care[r] & care[r + n] != full
        if statistics[0, r] >= 2.0:
            n_varied += 1
        statistics[:, r] = 0.0
    return n_varied


@njit(cache=True)
def write(rows: np.ndarray, new_care: np.ndarray, new_value: np.ndarray, new_action: np.ndarray,
          new_strength: np.ndarray, value: np.ndarray, strength: np.ndarray, action: np.ndarray,
          care: np.ndarray, payload_shift: int, tag_mask: int, effector_tag: int, effector_shift: int,
          code_mask: int, full: int, is_effector: np.ndarray, effector_code: np.ndarray, has_hash: np.ndarray,
          statistics: np.ndarray) -> int:
    """Overwrite classifiers ``rows`` with ``(2, m)`` conditions (values kept where care is 1),
    actions and strengths, then :func:`refresh` them; returns :func:`refresh`'s count."""
    n = action.size
    for j in range(rows.size):
        r = rows[j]
        for c in range(2):
            care[c * n + r] = new_care[c, j]
            value[c * n + r] = new_value[c, j] & new_care[c, j]
        action[r] = new_action[j]
        strength[r] = new_strength[j]
    return refresh(rows, action, care, payload_shift, tag_mask, effector_tag, effector_shift, code_mask, full,
                   is_effector, effector_code, has_hash, statistics)


@njit(cache=True)
def specialise(parent: int, uniform: float, rows: np.ndarray, length: int, value: np.ndarray,
               strength: np.ndarray, action: np.ndarray, care: np.ndarray, payload_shift: int, tag_mask: int,
               effector_tag: int, effector_shift: int, code_mask: int, full: int, is_effector: np.ndarray,
               effector_code: np.ndarray, has_hash: np.ndarray, statistics: np.ndarray) -> int:
    """Mutespec's rewrite: the ``#`` of ``parent`` at position ``int(uniform * number of #s)``
    (condition 1 then 2, lowest bit first) becomes 0 in the offspring at ``rows[0]`` and 1 in the
    one at ``rows[1]``, which :func:`write` gives the parent's action and strength; the parent's
    reward statistics restart (:func:`refresh`). Returns the two calls' counts."""
    n = action.size
    n_hashes = 0
    for c in range(2):
        for b in range(length):
            n_hashes += not (care[c * n + parent] >> b) & 1
    chosen, k = int(uniform * n_hashes), 0
    new_care = np.empty((2, 2), dtype=np.int64)
    new_value = np.empty((2, 2), dtype=np.int64)
    for c in range(2):
        new_care[c, 0] = new_care[c, 1] = care[c * n + parent]
        new_value[c, 0] = new_value[c, 1] = value[c * n + parent]
        for b in range(length):
            if not (care[c * n + parent] >> b) & 1:
                if k == chosen:
                    new_care[c, 0] |= 1 << b
                    new_care[c, 1] |= 1 << b
                    new_value[c, 1] |= 1 << b
                k += 1
    new_action = np.full(2, action[parent])
    new_strength = np.full(2, strength[parent])
    n_varied = write(rows, new_care, new_value, new_action, new_strength, value, strength, action, care,
                     payload_shift, tag_mask, effector_tag, effector_shift, code_mask, full, is_effector,
                     effector_code, has_hash, statistics)
    return n_varied + refresh(np.full(1, parent), action, care, payload_shift, tag_mask, effector_tag,
                              effector_shift, code_mask, full, is_effector, effector_code, has_hash, statistics)


@njit(cache=True)
def scale(strength: np.ndarray, factor: float) -> None:
    """``strength *= factor`` in place (the life tax), without NumPy's call overhead."""
    for i in range(strength.size):
        strength[i] *= factor


@njit(cache=True)
def reinforce(strength: np.ndarray, classifiers: np.ndarray, reward: float, statistics: np.ndarray,
              has_hash: np.ndarray, min_samples: int, record: bool) -> int:
    """Add ``reward`` to the classifiers' strengths and, with ``record``, to their reward statistics.

    ``statistics`` rows: count, sum, sum of squares, var(R_C) = E[R^2] - E[R]^2, and the variance
    mutespec ranks by (0 below ``min_samples`` rewards or without a ``#``). Returns how many
    classifiers reached two rewards (the mean variance is over those).
    """
    for r in classifiers:
        strength[r] += reward
    if not record:
        return 0
    count, sums, squares, variance, ranked = statistics[0], statistics[1], statistics[2], statistics[3], statistics[4]
    square, n_varied = reward * reward, 0
    for r in classifiers:
        n = count[r] = count[r] + 1.0
        t = sums[r] = sums[r] + reward
        q = squares[r] = squares[r] + square
        mean = t / n
        v = variance[r] = q / n - mean * mean  # rounding may leave -1e-15 for constant rewards
        ranked[r] = v if n >= min_samples and has_hash[r] else v * 0.0
        if n == 2.0:
            n_varied += 1
    return n_varied


@njit(cache=True)
def _monotonic_push(values: np.ndarray, times: np.ndarray, ends: np.ndarray, value: float, t: int,
                    expired: int, keep_higher: bool) -> int:
    """Push ``(value, t)`` on a monotonic queue (a ring: ``ends`` = head, length) of the running
    max (``keep_higher``) or min, dropping its head if its time is ``expired`` or older; returns
    the time of the head, the first extremum (ties keep the older)."""
    cap, head, length = values.size, ends[0], ends[1]
    while length:
        last = values[(head + length - 1) % cap]
        if not (last < value if keep_higher else last > value):
            break
        length -= 1
    values[(head + length) % cap], times[(head + length) % cap] = value, t
    length += 1
    if times[head] <= expired:
        head, length = (head + 1) % cap, length - 1
    ends[0], ends[1] = head, length
    return times[head]


@njit(cache=True)
def energy_steady_state(strength: np.ndarray, window: int, values: np.ndarray, times: np.ndarray,
                        state: np.ndarray) -> bool:
    """Record the energy ``total(strength)`` and test the ICS steady state, in one call.

    The running max and min of the last ``2 * window`` energies are monotonic queues (rows 0 and
    1 of ``values``/``times``, ``2 * window + 2`` slots each); ``state`` holds the number of
    energies recorded and each queue's head and length (all 0 to restart). The last ``window``
    energies lie within [min, max] of the ``window`` before them iff the first maximum and the
    first minimum of the ``2 * window`` both fall among the older half.
    """
    energy, t = total(strength), state[0]
    state[0] = t + 1
    high = _monotonic_push(values[0], times[0], state[1:3], energy, t, t - 2 * window, True)
    low = _monotonic_push(values[1], times[1], state[3:5], energy, t, t - 2 * window, False)
    return t + 1 >= 2 * window and high <= t - window and low <= t - window


@njit(cache=True)
def oscillator(ranked: np.ndarray, variance: np.ndarray):
    """``(index, value)`` of the first maximum of ``ranked`` and ``total(variance)``, for mutespec."""
    best = 0
    for i in range(1, ranked.size):
        if ranked[i] > ranked[best]:
            best = i
    return best, ranked[best], total(variance)


# ---------------------------------------------------------------------------------------- the cycle
# ClassifierSystem.act and .learn run a cycle in two calls, :func:`perform` and :func:`close`, which
# call the kernels above in the order the Python methods do. Their state is in a few flat arrays:
#   ints: int64, ``_INT_ROWS`` rows of n: conditions' care masks (2 rows) and values (2), actions,
#         motor commands, is-effector flags, has-a-# flags;
#   floats: float64 (7, n): strengths, bid factors, then the five reward-statistics rows;
#   work: int64: the parameters (W_*), the counters (S_*), then regions (offsets at O_*): the
#         messages posted for the next cycle and their poster table, this cycle's poster table,
#         the matched classifiers, the two winner lists, and this cycle's message list;
#   config: float64: the real parameters (C_*), then the spec^beta bid table;
#   uniforms: the buffer of ClassifierSystem._uniform, drawn 1,024 at a time and taken from the end
#         (S_N_UNIFORMS left). A kernel that needs a draw the buffer has not got returns, and
#         Python refills it and calls again from where it stopped: the Generator is drawn at the
#         same moments as by the Python methods, so the random stream is the same.
# A step that draws directly from the Generator (cover detector, cover effector's new rule, GA,
# auction with |MLI| > 1) is left to Python the same way.

(W_N, W_LENGTH, W_CAPACITY, W_USE_BID_FACTOR, W_INHIBIT, W_SHARE, W_MIN_SAMPLES, W_RECORD, W_TAXED,
 W_MATCH_EFFECTOR, W_EFFECTOR_SHIFT, W_PAYLOAD_SHIFT, W_PAYLOAD_MASK, W_INTERNAL_HEAD, W_TAG_MASK,
 W_EFFECTOR_TAG, W_CODE_MASK, W_FULL, W_PERIOD_TRIGGER, W_GA_PERIOD, W_ENERGY_WINDOW, W_GA_MAX_PERIOD,
 W_N_COMMANDS, W_TABLE_SIZE,
 S_N_POSTED, S_N_POSTED_INTERNAL, S_N_CURRENT_INTERNAL, S_N_VARIED, S_SINCE_GA, S_N_CYCLES, S_N_UNIFORMS,
 S_N_ENVIRONMENT, S_N_MESSAGES, S_N_EFFECTOR, S_N_INTERNAL, S_N_EFFECTOR_WINNERS, S_N_INTERNAL_WINNERS,
 S_N_MUTESPEC,
 O_NEXT_VALUES, O_NEXT_TABLE, O_CURRENT_TABLE, O_MATCHED, O_EFFECTOR_WINNERS, O_INTERNAL_WINNERS, O_MESSAGES,
 WORK_HEADER) = range(46)
(C_BID_COEFFICIENT, C_FLOOR_WEIGHT, C_FLOOR, C_INHIBITION, C_TAX_FACTOR, C_MUTESPEC, C_COVER_PROBABILITY,
 C_BID_TABLE) = range(8)
I_CARE, I_VALUE, I_ACTION, I_CODE, I_EFFECTOR, I_HASH, INT_ROWS = 0, 2, 4, 5, 6, 7, 8
# what perform and close return when Python must act before the cycle can go on
DONE, REFILL, COVER_DETECTOR, DRAW_AUCTION, COVER_EFFECTOR, RUN_GA = range(6)
# where close resumes
STAGE_CREDIT, STAGE_COVER_EFFECTOR, STAGE_GA, STAGE_MUTESPEC = range(4)


@njit(cache=True)
def _take_uniform(work: np.ndarray, uniforms: np.ndarray) -> float:
    """The next buffered uniform (the caller has checked that one is left)."""
    left = work[S_N_UNIFORMS] - 1
    work[S_N_UNIFORMS] = left
    return uniforms[left]


@njit(cache=True)
def perform(stage: int, learning: bool, compiled: bool, environment: int, ints: np.ndarray, floats: np.ndarray, work: np.ndarray,
            config: np.ndarray, uniforms: np.ndarray, hits: np.ndarray):
    """ClassifierSystem.act after the environment messages are in place: ``(status, command)``.

    Stage 0 builds the message list (MLENV: ``environment``, or when it is -1 the messages
    already in place; then what the last cycle posted) and matches it
    (:func:`match`, again without inhibition when no effector classifier is left); it returns
    COVER_DETECTOR when the cover detector must run (Python, then stage 1). Stage 1 resolves the
    conflict (:func:`resolve`) and runs the auction (:func:`roulette` for |MLI| = 1), returning
    REFILL before a draw the buffer lacks and DRAW_AUCTION when |MLI| > 1 needs fresh draws
    (Python runs :func:`auction`). Without ``compiled``, the cycle stops after matching (and the
    cover detector). ``command`` is -1 while none is chosen or none matched.
    """
    n = work[W_N]
    care, value = ints[I_CARE * n : (I_CARE + 2) * n], ints[I_VALUE * n : (I_VALUE + 2) * n]
    code, is_effector = ints[I_CODE * n : (I_CODE + 1) * n], ints[I_EFFECTOR * n : (I_EFFECTOR + 1) * n]
    strength, bid_factor = floats[0], floats[1]
    matched = work[work[O_MATCHED] : work[O_MATCHED] + n]
    if stage == 0:
        messages = work[work[O_MESSAGES] :]
        if environment >= 0:  # one sensor message, else they are in place
            messages[0], work[S_N_ENVIRONMENT] = environment, 1
        n_environment, n_posted = work[S_N_ENVIRONMENT], work[S_N_POSTED]
        messages[n_environment : n_environment + n_posted] = work[work[O_NEXT_VALUES] : work[O_NEXT_VALUES] + n_posted]
        n_messages = n_environment + n_posted
        work[S_N_MESSAGES] = n_messages
        work[S_N_CURRENT_INTERNAL] = work[S_N_POSTED_INTERNAL]
        size = work[W_TABLE_SIZE]
        work[work[O_CURRENT_TABLE] : work[O_CURRENT_TABLE] + size] = work[work[O_NEXT_TABLE] : work[O_NEXT_TABLE] + size]
        inhibit = work[W_INHIBIT] != 0
        found, n_effector, by_environment = match(messages[:n_messages], n_environment, care, value, is_effector,
                                                  is_effector >= 0, strength, inhibit, config[C_INHIBITION],
                                                  hits[:n_messages])
        if inhibit and n_effector == 0:
            found, n_effector, by_environment = match(messages[:n_messages], n_environment, care, value,
                                                      is_effector, is_effector >= 0, strength, False, 0.0,
                                                      hits[:n_messages])
        matched[: found.size] = found
        work[S_N_EFFECTOR], work[S_N_INTERNAL] = n_effector, found.size - n_effector
        work[S_N_EFFECTOR_WINNERS] = work[S_N_INTERNAL_WINNERS] = 0
        if learning and not by_environment:
            return COVER_DETECTOR, -1
    if not compiled:  # a subclass resolves the conflict or runs the auction its own way
        return DONE, -1
    n_effector, n_internal = work[S_N_EFFECTOR], work[S_N_INTERNAL]
    capacity = work[W_CAPACITY]
    draws = (n_effector > 1) + (capacity == 1 and n_internal > 1)
    if work[S_N_UNIFORMS] < draws:
        return REFILL, -1
    use_bid_factor, floor = work[W_USE_BID_FACTOR] != 0, config[C_FLOOR_WEIGHT]
    command = -1
    effector_winners = work[work[O_EFFECTOR_WINNERS] : work[O_EFFECTOR_WINNERS] + n]
    if n_effector:
        uniform = _take_uniform(work, uniforms) if n_effector > 1 else 0.0
        command, winners = resolve(matched[:n_effector], code, strength, bid_factor, config[C_BID_COEFFICIENT],
                                   use_bid_factor, floor, uniform)
        effector_winners[: winners.size] = winners
        work[S_N_EFFECTOR_WINNERS] = winners.size
    internal = matched[n_effector : n_effector + n_internal]
    internal_winners = work[work[O_INTERNAL_WINNERS] : work[O_INTERNAL_WINNERS] + n]
    if n_internal <= capacity:
        internal_winners[:n_internal] = internal
        work[S_N_INTERNAL_WINNERS] = n_internal
    elif capacity == 0:  # a class whose internal classifiers never post
        work[S_N_INTERNAL_WINNERS] = 0
    elif capacity == 1:
        internal_winners[0] = internal[roulette(internal, strength, bid_factor, config[C_BID_COEFFICIENT],
                                                use_bid_factor, floor, _take_uniform(work, uniforms))]
        work[S_N_INTERNAL_WINNERS] = 1
    else:
        return DRAW_AUCTION, command
    return DONE, command


@njit(cache=True)
def _post(work: np.ndarray, action: np.ndarray, winners: np.ndarray, internal: bool, n_values: int,
          n_table: int) -> tuple:
    """Append the distinct messages of ``winners`` (ascending, as ``np.unique``) and their posters
    (in the winners' order) to the next cycle's values and poster table; ``(n_values, n_table)``."""
    values, table = work[work[O_NEXT_VALUES] :], work[work[O_NEXT_TABLE] :]
    mask, head = work[W_PAYLOAD_MASK], work[W_INTERNAL_HEAD]
    one = winners.size == 1 or (not internal and work[W_EFFECTOR_SHIFT] == 0)
    last = -1
    while True:  # the smallest message above ``last``, then its posters
        message = -1
        for w in winners:
            m = (action[w] & mask) | head if internal else action[w]
            if m > last and (message < 0 or m < message):
                message = m
            if one:
                break
        if message < 0:
            return n_values, n_table
        values[n_values] = message
        n_values += 1
        for w in winners:
            m = (action[w] & mask) | head if internal else action[w]
            if one or m == message:
                table[n_table] = w
                n_table += 1
        table[n_values] = n_table  # offsets are rewritten below once the number of messages is known
        last = message
        if one:
            return n_values, n_table


@njit(cache=True)
def post(work: np.ndarray, action: np.ndarray) -> None:
    """The next cycle's MLI (this cycle's internal winners) and MLEFF (its effector winners, when
    they are matched), each message once with its posters: ClassifierSystem._post in the table
    format of :func:`bucket_brigade` (offsets first, relative to the table's start)."""
    n_internal_winners, n_effector_winners = work[S_N_INTERNAL_WINNERS], work[S_N_EFFECTOR_WINNERS]
    internal = work[work[O_INTERNAL_WINNERS] : work[O_INTERNAL_WINNERS] + n_internal_winners]
    effector = work[work[O_EFFECTOR_WINNERS] : work[O_EFFECTOR_WINNERS] + n_effector_winners]
    if work[W_MATCH_EFFECTOR] == 0:
        effector = effector[:0]
    # posters go to a scratch area after the offsets' room, then the table is laid out in place
    n_max = internal.size + effector.size
    base = n_max + 1
    n_values, n_table = _post(work, action, internal, True, 0, base)
    work[S_N_POSTED_INTERNAL] = n_values
    n_values, n_table = _post(work, action, effector, False, n_values, n_table)
    work[S_N_POSTED] = n_values
    table = work[work[O_NEXT_TABLE] :]
    # table[1 .. n_values] hold each message's end in the scratch layout: shift to n_values + 1
    shift = base - (n_values + 1)
    for j in range(n_values + 1, n_table - shift):
        table[j] = table[j + shift]
    for j in range(n_values, 0, -1):
        table[j] = table[j] - shift
    table[0] = n_values + 1


@njit(cache=True)
def drop_posters(table: np.ndarray, n_posted: int, rows: np.ndarray) -> None:
    """Remove the rewritten classifiers ``rows`` from a poster table in place (a replaced
    classifier can no longer be paid); a message whose posters are all gone keeps its place."""
    out = lo = table[0]
    for j in range(n_posted):
        hi = table[j + 1]
        for q in range(lo, hi):
            p = table[q]
            kept = True
            for r in rows:
                kept &= p != r
            if kept:
                table[out] = p
                out += 1
        table[j + 1] = out
        lo = hi


@njit(cache=True)
def _bit_count(x: int) -> int:
    count = 0
    while x:
        count += x & 1
        x >>= 1
    return count


@njit(cache=True)
def close(stage: int, reinforcement: float, reinforced: bool, discover: bool, ints: np.ndarray,
          floats: np.ndarray, work: np.ndarray, config: np.ndarray, uniforms: np.ndarray, hits: np.ndarray,
          energy_values: np.ndarray, energy_times: np.ndarray, energy_state: np.ndarray) -> int:
    """ClassifierSystem.learn from ``stage``: returns ``8 * stage to resume + status``.

    STAGE_CREDIT: :func:`credit` when ``reinforced``, then :func:`post`; the cycle is counted.
    With ``discover`` and reinforcement the rule discovery of ClassifierSystem._discover_rules
    follows. STAGE_COVER_EFFECTOR: the cover effector's draw; COVER_EFFECTOR when a command is
    missing (Python makes the rule). STAGE_GA: RUN_GA when the GA is due (Python runs it).
    STAGE_MUTESPEC: :func:`oscillator`, the three weakest (a stable argsort's first three) and
    :func:`specialise`. REFILL comes before a draw the buffer lacks.
    """
    n = work[W_N]
    care, value = ints[I_CARE * n : (I_CARE + 2) * n], ints[I_VALUE * n : (I_VALUE + 2) * n]
    action, code = ints[I_ACTION * n : (I_ACTION + 1) * n], ints[I_CODE * n : (I_CODE + 1) * n]
    is_effector, has_hash = ints[I_EFFECTOR * n : (I_EFFECTOR + 1) * n], ints[I_HASH * n : (I_HASH + 1) * n]
    strength, bid_factor, statistics = floats[0], floats[1], floats[2:]
    use_bid_factor = work[W_USE_BID_FACTOR] != 0
    if stage == STAGE_CREDIT:
        if reinforced:
            effector_winners = work[work[O_EFFECTOR_WINNERS] : work[O_EFFECTOR_WINNERS] + work[S_N_EFFECTOR_WINNERS]]
            internal_winners = work[work[O_INTERNAL_WINNERS] : work[O_INTERNAL_WINNERS] + work[S_N_INTERNAL_WINNERS]]
            table = work[work[O_CURRENT_TABLE] : work[O_CURRENT_TABLE] + work[W_TABLE_SIZE]]
            work[S_N_VARIED] += credit(strength, effector_winners, internal_winners, bid_factor,
                                       config[C_BID_COEFFICIENT], use_bid_factor, hits[: work[S_N_MESSAGES]],
                                       work[S_N_ENVIRONMENT], table, reinforcement, work[W_SHARE] != 0,
                                       statistics, has_hash, work[W_MIN_SAMPLES], work[W_RECORD] != 0,
                                       config[C_TAX_FACTOR], work[W_TAXED] != 0)
        post(work, action)
        work[S_N_CYCLES] += 1
        if not (reinforced and discover):
            return DONE
        stage = STAGE_COVER_EFFECTOR
    if stage == STAGE_COVER_EFFECTOR:
        if work[S_N_UNIFORMS] == 0:
            return 8 * stage + REFILL
        if _take_uniform(work, uniforms) < config[C_COVER_PROBABILITY]:
            inhibit = work[W_INHIBIT] != 0
            missing = missing_commands(is_effector, code, strength, inhibit,
                                       config[C_INHIBITION] if inhibit else 0.0, work[W_N_COMMANDS])
            if missing.size:
                return 8 * STAGE_GA + COVER_EFFECTOR
        stage = STAGE_GA
    if stage == STAGE_GA:
        since = work[S_SINCE_GA] = work[S_SINCE_GA] + 1
        if work[W_PERIOD_TRIGGER]:
            due = since >= work[W_GA_PERIOD]
        else:
            due = energy_steady_state(strength, work[W_ENERGY_WINDOW], energy_values, energy_times, energy_state)
            due = due or (work[W_GA_MAX_PERIOD] >= 0 and since >= work[W_GA_MAX_PERIOD])
        if due:
            return 8 * STAGE_MUTESPEC + RUN_GA
    if work[W_RECORD] == 0:
        return DONE
    parent, variance, total_variance = oscillator(statistics[4], statistics[3])
    if variance <= 0.0 or variance < config[C_MUTESPEC] * total_variance / work[S_N_VARIED]:
        return DONE
    if work[S_N_UNIFORMS] == 0:
        return 8 * STAGE_MUTESPEC + REFILL
    weakest = np.full(3, -1)  # the first three of a stable argsort: ties go to the lower index
    for i in range(n):
        s = strength[i]
        for q in range(3):
            if weakest[q] < 0 or s < strength[weakest[q]]:
                for p in range(2, q, -1):
                    weakest[p] = weakest[p - 1]
                weakest[q] = i
                break
    rows = np.empty(2, dtype=np.int64)
    n_rows = 0
    for q in range(3):
        if n_rows < 2 and weakest[q] >= 0 and weakest[q] != parent:
            rows[n_rows] = weakest[q]
            n_rows += 1
    rows = rows[:n_rows]
    work[S_N_VARIED] -= specialise(parent, _take_uniform(work, uniforms), rows, work[W_LENGTH], value, strength,
                                   action, care, work[W_PAYLOAD_SHIFT], work[W_TAG_MASK], work[W_EFFECTOR_TAG],
                                   work[W_EFFECTOR_SHIFT], work[W_CODE_MASK], work[W_FULL], is_effector, code,
                                   has_hash, statistics)
    if use_bid_factor:
        for r in rows:
            bid_factor[r] = config[C_BID_TABLE + _bit_count(care[r]) + _bit_count(care[r + n])]
    drop_posters(work[work[O_NEXT_TABLE] :], work[S_N_POSTED], rows)
    work[S_N_MUTESPEC] += 1
    return DONE
