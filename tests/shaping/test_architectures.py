"""Architectures: validation of descriptions, levels, message layouts, wiring of switches, freezing."""

import json

import numpy as np
import pytest

from shaping.architectures import (Architecture, DescriptionError, StimulusResponseLCS, distributed_input, monolithic,
                                   three_level_switch, two_level_switch)
from shaping.worlds import ChaseEscapeWorld, ChaseFeedEscapeWorld

CE = ChaseEscapeWorld().sensor_widths
CFE = ChaseFeedEscapeWorld().sensor_widths
CHASE, ESCAPE = ["light_position", "light_far"], ["lair_position", "lair_far", "predator_heard"]
CFE_BASIC = {"chase": ["light_eyes"], "feed": ["food_eyes"], "escape": ["predator_eyes"]}


def build(description, sensors=CE, **kw):
    return Architecture(description, sensors=sensors, motor_bits=4, n_classifiers=20, random_state=0, **kw)


def test_monolithic_message_is_tag_then_fields_in_order():
    arch = build(monolithic(list(CE)))
    lcs = arch.modules["global"]
    assert lcs.message_length == 9  # 2 tag + 7 sensor bits, 27-bit classifiers (L351)
    sensors = {"light_position": 0b11, "light_far": 1, "lair_position": 0b01, "lair_far": 0, "predator_heard": 1}
    assert arch.messages("global", sensors) == [0b00_11_1_01_0_1]
    assert arch.levels == {"global": 1} and arch.root == "global"


def test_distributed_input_tags_each_message_with_its_source():
    arch = build(distributed_input([["light_eyes"], ["food_eyes"], ["predator_eyes"]]), sensors=CFE)
    assert arch.modules["global"].message_length == 8  # 2 tag + 2 source + 4 bits: 24-bit classifiers, vs 42 monolithic
    messages = arch.messages("global", {"light_eyes": 0b1000, "food_eyes": 0b0100, "predator_eyes": 0b0001})
    assert messages == [0b00_00_1000, 0b00_01_0100, 0b00_10_0001]
    # "up to 3" messages a cycle (L398): a source that senses nothing posts none, unless none senses anything
    assert arch.messages("global", {"light_eyes": 0b1000, "food_eyes": 0, "predator_eyes": 0b0001}) == [0b00_00_1000, 0b00_10_0001]
    assert arch.messages("global", dict.fromkeys(CFE, 0)) == [0b00_00_0000]
    assert build(monolithic(list(CFE)), sensors=CFE).messages("global", dict.fromkeys(CFE, 0)) == [0]
    assert build(monolithic(list(CFE)), sensors=CFE).modules["global"].message_length == 14


def test_switch_levels_and_module_sizes():
    arch = build(two_level_switch({"chase": CHASE, "escape": ESCAPE}))
    assert arch.levels == {"chase": 1, "escape": 1, "switch": 2}
    assert arch.basic == ("chase", "escape") and arch.switches == ("switch",)
    assert arch.modules["switch"].message_length == 4 and arch.modules["switch"].effector_length == 1
    assert arch.modules["chase"].effector_length == 5  # 4 motor bits + 1 bit to the switch
    natural = build(three_level_switch(CFE_BASIC, ("chase", "feed")), sensors=CFE)
    assert natural.levels["SW1"] == 2 and natural.levels["SW2"] == 3 and natural.root == "SW2"
    assert set(natural.behaviours_under("SW1")) == {"chase", "feed"}
    unnatural = build(three_level_switch(CFE_BASIC, ("chase", "escape")), sensors=CFE)
    assert set(unnatural.behaviours_under("SW1")) == {"chase", "escape"}
    assert unnatural.specs["SW2"]["selects"] == ["SW1", "feed"]


def _rules(n, condition, action):
    return [(condition, condition, action)] * n


def test_switch_passes_the_selected_module_command_to_the_motors():
    arch = build(two_level_switch({"chase": CHASE, "escape": ESCAPE}))
    arch.modules["chase"].reset(rules=_rules(20, "#" * 7, "10" + "1111" + "1"))  # fast forward, bit 1
    arch.modules["escape"].reset(rules=_rules(20, "#" * 7, "10" + "0101" + "0"))  # still, bit 0
    arch.modules["switch"].reset(rules=_rules(20, "0010", "10" + "1" + "0") + [])  # input 10 -> select escape
    sensors = dict.fromkeys(CE, 0)
    decision = arch.act(sensors)
    assert decision.selected == {"switch": "escape"} and decision.chain == ("switch", "escape")
    assert decision.command == 0b0101 and decision.actions["chase"] == 0b11111
    arch.learn({"switch": 10.0})
    arch.modules["switch"].reset(rules=_rules(20, "####", "10" + "0" + "0"))
    decision = arch.act(sensors)
    assert decision.chain == ("switch", "chase") and decision.command == 0b1111
    arch.learn({})


def test_frozen_modules_keep_their_strengths():
    arch = build(two_level_switch({"chase": CHASE, "escape": ESCAPE}))
    arch.freeze("chase", "switch")
    before = {n: m.strength_.copy() for n, m in arch.modules.items()}
    sensors = dict.fromkeys(CE, 1)
    for _ in range(30):
        arch.act(sensors)
        arch.learn({"chase": 10.0, "escape": -15.0, "switch": 10.0})
    assert np.array_equal(arch.modules["chase"].strength_, before["chase"])
    assert np.array_equal(arch.modules["switch"].strength_, before["switch"])
    assert not np.array_equal(arch.modules["escape"].strength_, before["escape"])
    arch.unfreeze("chase")
    assert arch.frozen == {"switch"}


def test_frozen_modules_run_no_cover_detector():
    arch = build(monolithic(CHASE))
    lcs = arch.modules["global"]
    lcs.reset(rules=_rules(lcs.n_classifiers, "11" + "#" * (lcs.message_length - 2), "10" + "0" * (lcs.message_length - 2)))
    arch.freeze("global")
    before = lcs.classifiers()
    assert arch.act(dict.fromkeys(CE, 0)).command is None  # nothing matches a 00-tagged message
    arch.learn({})
    assert lcs.classifiers() == before and lcs.n_covered_ == 0
    arch.unfreeze("global")
    arch.act(dict.fromkeys(CE, 0))
    assert lcs.n_covered_ == 1


def test_description_round_trips_through_json():
    description = three_level_switch(CFE_BASIC, ("chase", "feed"))
    description["modules"][0]["frozen"] = True
    arch = build(description, sensors=CFE)
    assert arch.frozen == {"chase"}
    again = build(json.loads(json.dumps(arch.to_dict())), sensors=CFE)
    assert again.levels == arch.levels and again.frozen == {"chase"}


@pytest.mark.parametrize("description, message", [
    ({"modules": []}, "non-empty list"),
    ({"modules": [{"name": "a", "inputs": [["nose"]]}]}, "unknown sensor field 'nose'"),
    ({"modules": [{"name": "a", "inputs": [["light_far"]]}, {"name": "s", "selects": ["a", "b"]}]}, "unknown module 'b'"),
    (two_level_switch({"chase": CHASE, "escape": ESCAPE}) | {"extra": 1}, "unknown keys"),
    ({"modules": [{"name": "a", "inputs": [["light_far"]]}, {"name": "b", "inputs": [["light_far"]], "upward_bits": 1},
                  {"name": "s", "selects": ["a", "b"]}]}, "needs upward_bits"),
    ({"modules": [{"name": "a", "inputs": [["light_far"]], "upward_bits": 1}, {"name": "b", "inputs": [["light_far"]], "upward_bits": 1},
                  {"name": "s", "selects": ["a", "b"], "upward_bits": 1}, {"name": "t", "selects": ["a", "s"]}]}, "selected by both"),
    ({"modules": [{"name": "a", "inputs": [["light_far"]]}, {"name": "b", "inputs": [["light_far"]]}]}, "exactly one top module"),
    ({"modules": [{"name": "a", "inputs": [["light_far"]], "selects": ["a"]}]}, "exactly one of"),
    ({"modules": [{"name": "a", "inputs": [["light_far"]], "upward_bits": 1}]}, "top module sends no upward bits"),
    ({"modules": [{"name": "a", "inputs": [["light_far"]], "upward_bits": 1},
                  {"name": "b", "inputs": [["light_position"]], "upward_bits": 1}, {"name": "s", "selects": ["a", "b"]}]},
     "module 'a': sends 1 upward bits to 's' from 1 input bits.*information compression"),
    ({"modules": [{"name": "a", "inputs": [CHASE], "upward_bits": 1}, {"name": "b", "inputs": [ESCAPE], "upward_bits": 1},
                  {"name": "s", "selects": ["a", "b"], "upward_bits": 2}, {"name": "c", "inputs": [CHASE], "upward_bits": 1},
                  {"name": "t", "selects": ["s", "c"]}]}, "module 's': sends 2 upward bits to 't' from 2 input bits"),
])
def test_bad_descriptions_are_refused_with_the_place(description, message):
    with pytest.raises(DescriptionError, match=message):
        build(description)


def test_unknown_module_in_freeze_and_learn():
    arch = build(monolithic(CHASE))
    with pytest.raises(DescriptionError, match="no module 'nope'"):
        arch.freeze("nope")
    arch.act(dict.fromkeys(CE, 0))
    with pytest.raises(DescriptionError, match="did not act"):
        arch.learn({"other": 1.0})


@pytest.mark.parametrize("stimulus_response, posted", [(False, [0b0110]), (True, [])])
def test_no_internal_message_reads_as_the_switch_input(stimulus_response, posted):
    # A GA-made internal classifier whose action carries the environment tag 00 ("select chase, bit
    # pattern 10") posts its message with the internal tag 01, so it is never read as the switch's
    # input 0010; a stimulus-response module posts nothing at all.
    arch = build(two_level_switch({"chase": CHASE, "escape": ESCAPE}), stimulus_response=stimulus_response,
                 lcs_params={"match_effector_messages": False})
    switch = arch.modules["switch"]
    switch.reset(rules=_rules(7, "0011", "10" + "1" + "0") + _rules(6, "0011", "0010") + _rules(7, "0010", "10" + "0" + "0"))
    arch.modules["chase"].reset(rules=_rules(20, "#" * 7, "10" + "1111" + "1"))
    arch.modules["escape"].reset(rules=_rules(20, "#" * 7, "10" + "0101" + "1"))  # both bits 1: input 0011
    selected = set()
    for _ in range(20):
        selected.add(arch.act(dict.fromkeys(CE, 0)).selected["switch"])
        arch.learn({})
    assert switch.message_list_.messages[switch.message_list_.n_environment:] == posted
    assert selected == {"escape"}  # input 0010 would select chase
    assert isinstance(switch, StimulusResponseLCS) == stimulus_response


def test_separate_upward_classifiers_post_the_bit_besides_the_command():
    arch = build(two_level_switch({"chase": CHASE, "escape": ESCAPE}), upward="separate", n_upward_classifiers=5)
    assert set(arch.upward_modules) == {"chase", "escape"}
    chase, chase_up = arch.modules["chase"], arch.upward_modules["chase"]
    assert (chase.effector_length, chase.n_classifiers) == (4, 15) and (chase_up.effector_length, chase_up.n_classifiers) == (1, 5)
    assert chase.message_length == chase_up.message_length == 6  # 2 tag + 4 motor bits; input 2 + 3
    chase.reset(rules=_rules(15, "11" + "#" * 4, "10" + "1111"))  # matches nothing: a hole
    chase_up.reset(rules=_rules(5, "#" * 6, "10" + "1" + "000"))  # bit 1 whatever the input
    arch.upward_modules["escape"].reset(rules=_rules(5, "#" * 6, "10" + "0" + "000"))
    arch.modules["switch"].reset(rules=_rules(20, "0010", "10" + "0" + "0"))  # input 10 -> select chase
    arch.freeze("chase", "escape", "switch")
    decision = arch.act(dict.fromkeys(CE, 0))
    assert decision.upward == {"chase": 1, "escape": 0, "switch": 0}  # sent without a command
    assert decision.chain == ("switch", "chase") and decision.command is None and decision.actions["chase"] is None
    arch.learn({})


def test_separate_upward_classifiers_are_credited_apart():
    def strengths(command_r, bit_r):
        arch = build(two_level_switch({"chase": CHASE, "escape": ESCAPE}), upward="separate", n_upward_classifiers=5)
        arch.modules["chase"].reset(rules=_rules(15, "#" * 6, "10" + "1111"))
        arch.upward_modules["chase"].reset(rules=_rules(5, "#" * 6, "10" + "1" + "000"))
        arch.act(dict.fromkeys(CE, 0))
        arch.learn({"chase": command_r}, {"chase": bit_r})
        return arch.modules["chase"].strength_.sum(), arch.upward_modules["chase"].strength_.sum(), arch
    rewarded_command = strengths(10.0, -15.0)
    rewarded_bit = strengths(-15.0, 10.0)
    assert rewarded_command[0] > rewarded_bit[0] and rewarded_command[1] < rewarded_bit[1]
    arch = rewarded_bit[2]
    arch.act(dict.fromkeys(CE, 0))
    with pytest.raises(DescriptionError, match=r"\['switch'\] have no upward classifiers"):
        arch.learn({}, {"switch": 1.0})


@pytest.mark.parametrize("kw, message", [({"upward": "bits"}, "upward='bits' must be 'action' or 'separate'"),
                                         ({"upward": "separate", "n_upward_classifiers": 19}, "module 'chase'.*2..18")])
def test_bad_upward_options_are_refused(kw, message):
    with pytest.raises(DescriptionError, match=message):
        build(two_level_switch({"chase": CHASE, "escape": ESCAPE}), **kw)
