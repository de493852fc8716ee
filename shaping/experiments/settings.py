"""Classifier-system settings shared by the experiments of ``hfa shaping run``."""

LCS_PARAMS = {"effector_fraction": 1.0, "match_effector_messages": False, "life_tax": 0.0005}
"""ClassifierSystem settings of every architecture in these experiments, the same for all (see
docs/shaping-reproduction.md): the notes' p_# = 0.33 (the ClassifierSystem default); a life tax of
0.0005, not the notes' 0.005 (the book's value is lost, "a small percentage", L86): with covering
off in a frozen test, a test is only as good as the population's coverage at the freeze, and the
higher tax makes the weakest classifiers those of situations not met for a few hundred cycles, so
covers and GA offspring keep overwriting them; no internal classifiers, as S-R tasks need no
internal messages (L290); and rules that read their input only, not last cycle's effector message
(the switch architecture's rule lengths, L846 note 5, leave no room for tagging actions)."""
ARCH_PARAMS = {"lcs_params": LCS_PARAMS, "stimulus_response": True}
"""Every module is a stimulus-response LCS: no classifier posts internal messages (the same rule
lengths; see shaping.architectures.StimulusResponseLCS)."""
