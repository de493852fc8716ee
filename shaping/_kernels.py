"""Compiled kernels of the classifier system's per-cycle work (numba).

A cycle works on a match set of a few dozen of 300 classifiers: as NumPy it was ~30 calls of ~1 us
overhead each whatever their size, as Python ~30 ns per bytecode. Each kernel does one procedure
of :mod:`shaping.system` in one call. They perform the same floating-point operations in the same
order as the Python/NumPy code they replaced (sums included: :func:`total` is NumPy's pairwise
sum), so fixed-seed runs are the same bit for bit (``tests/shaping/test_lcs_fingerprint.py``).
Random draws stay in Python, on the system's Generator, so the random stream is unchanged.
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
