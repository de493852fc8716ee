"""Fixed-seed results are the same whatever code the CPU makes NumPy, OpenBLAS or the C library run.

NumPy picks SIMD code at run time (baseline x86-64-v2, AVX2 = X86_V3, AVX-512 = X86_V4 and up),
OpenBLAS picks kernels by CPU model, and glibc's libm has FMA variants of sin, exp, pow and the
like. Each level below runs ``tests/portability_probe.py`` (the shaping fingerprints and short
experiment trials, the toy demo's fitted trees, a humanoid walk with servo noise, and the replay of
``demos/ball-servo.json``) in a subprocess that is told to use lower code than this CPU has, and
requires the same digests as the native run and as the pinned ones.

To check portability on a new machine: ``.venv/bin/python -m pytest tests/test_portability.py -v``.
A level the CPU lacks is skipped, and the skip reason says which feature is missing; on an AVX-512
machine every level runs. ``python tests/portability_probe.py`` prints the native digests; run it
with ``NPY_DISABLE_CPU_FEATURES=...``, ``OPENBLAS_CORETYPE=...`` or ``GLIBC_TUNABLES=...`` as in
``LEVELS`` to look at one level by hand. An intended change of results re-pins ``PINNED`` (and
``tests/shaping/test_lcs_fingerprint.py``) in a commit of its own that says why.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from numpy._core._multiarray_umath import __cpu_features__

sys.path.append(str(Path(__file__).parent / "shaping"))
from test_lcs_fingerprint import CONFIGS  # noqa: E402

PROBE = Path(__file__).with_name("portability_probe.py")
PINNED = {
    "shaping_fingerprints": {name: digest for name, (_, digest) in CONFIGS.items()},
    "shaping_experiments": "ae17469bde8c2f94",
    "hfa_trees": "bedf4b1fbc711afa",
    "humanoid_trajectory": {"features": "e4c4eeb6d7be0d37", "poses_um": "f931117ab8cfcf31"},
    "demo_replay": {"examples_match": True, "library": "293b7c6249fef7b4"},
}
_AVX512 = ("AVX512_ICL", "AVX512_SPR")
LEVELS = {
    # name: (the CPU feature that must be present for the level to mean anything, environment)
    "numpy-without-AVX512_SPR": ("AVX512_SPR", {"NPY_DISABLE_CPU_FEATURES": "AVX512_SPR"}),
    "numpy-without-AVX512_ICL": ("AVX512_ICL", {"NPY_DISABLE_CPU_FEATURES": " ".join(_AVX512)}),
    "numpy-x86-64-v3": ("X86_V4", {"NPY_DISABLE_CPU_FEATURES": " ".join(("X86_V4", *_AVX512))}),
    "numpy-x86-64-v2": ("X86_V3", {"NPY_DISABLE_CPU_FEATURES": " ".join(("X86_V3", "X86_V4", *_AVX512))}),
    "openblas-prescott": (None, {"OPENBLAS_CORETYPE": "Prescott"}),
    "libm-without-fma": ("FMA3", {"GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA"}),
    "x86-64-v2": ("X86_V3", {"NPY_DISABLE_CPU_FEATURES": " ".join(("X86_V3", "X86_V4", *_AVX512)),
                             "OPENBLAS_CORETYPE": "Nehalem", "GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA"}),
}
LIBM_LEVELS = {"libm-without-fma", "x86-64-v2"}
"""Levels under which glibc's libm rounds a few results differently (about 1 call in 1,600 by one
ulp): the humanoid's poses then differ in their last bits (by under 1e-14 m), so they are compared
in micrometres; everything else, the features included, stays bit for bit the same."""


def probe(env: dict[str, str] | None = None) -> dict:
    done = subprocess.run([sys.executable, str(PROBE)], capture_output=True, text=True, timeout=900,
                          env={**os.environ, **(env or {})})
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout)


def comparable(digests: dict, level: str | None = None) -> dict:
    """The digests that must agree: all of them, less the poses' exact bits under a libm level."""
    out = json.loads(json.dumps(digests))
    if level in LIBM_LEVELS:
        out["humanoid_trajectory"].pop("poses_bits")
    return out


@pytest.fixture(scope="module")
def native() -> dict:
    return probe()


def test_native_run_gives_the_pinned_digests(native):
    got = comparable(native, "libm-without-fma")  # the pins hold micrometres, not a pose's last bits
    assert got == PINNED


@pytest.mark.parametrize("level", LEVELS)
def test_lower_cpu_levels_give_the_same_digests(level, native):
    feature, env = LEVELS[level]
    if feature is not None and not __cpu_features__.get(feature):
        pytest.skip(f"this CPU lacks {feature}: there is no {feature} code to turn off")
    got = probe(env)
    assert comparable(got, level) == comparable(native, level)
    assert comparable(got, "libm-without-fma") == PINNED
