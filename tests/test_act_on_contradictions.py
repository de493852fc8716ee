"""The rule by which ``scripts/act_on_contradictions.py`` plays a person acting on the flags."""

import importlib.util
from pathlib import Path

from hfa import Automaton, continuous
from hfa.learners import Example, contradictions
from hfa.testing import ScriptedBehaviour

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "act_on_contradictions.py"
IDLE = {"done": False, "failed": False}


def _slips():
    spec = importlib.util.spec_from_file_location("act_on_contradictions", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.slips


def test_a_person_drops_the_outvoted_and_a_press_corrected_at_once_and_leaves_other_ties():
    auto = Automaton("c", {s: ScriptedBehaviour(s) for s in "abc"}, [continuous("x")])
    rows = [(0.1, "b", 1), (0.1, "b", 2), (0.1, "c", 3),  # a majority: c is outvoted
            (0.5, "b", 4), (0.5, "c", 5),                  # a tie of consecutive directives: 4 was corrected at once
            (0.9, "b", 6), (0.9, "c", 9)]                  # a tie of far-apart directives: nothing tells the slip
    auto.examples.examples = [Example("a", {"x": x, **IDLE}, label, 0.0, "directive", d) for x, label, d in rows]
    dropped = _slips()(contradictions(auto.examples.examples, auto.encoder))
    assert sorted(e.directive for e in dropped) == [3, 4]
