"""The paper's studies as commands (``hfa study novices``, ``hfa study hierarchy``).

:mod:`teleop.studies.novices` has N simulated people teach ball servoing within a training budget
and evaluates what each taught against the PRIVILEGED ground-truth controller and against
behaviour cloning on the same examples; :mod:`teleop.studies.hierarchy` compares approach-and-stop
taught as a hierarchy with the same task taught as one automaton. Both run their trials through
:func:`hfa.runner.run_trials`, locally or on a Dask cluster.
"""
