"""Benchmarks behind ``hfa bench NAME``: each module's ``run(*, repeats, progress)`` returns its figures."""
