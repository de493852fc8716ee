import pytest

from shaping import (ClassifierSystem, MessageError, condition_string, encode_message, message_string, parse_action,
                     parse_condition)


def test_encode_pads_on_the_right_after_the_tag():
    assert message_string(encode_message(0b00, "01", payload_length=2, message_length=6), 6) == "000100"
    assert message_string(encode_message(0b10, 0b1011, payload_length=4, message_length=6), 6) == "101011"


def test_condition_round_trip():
    care, value = parse_condition("1#0#11", 6)
    assert condition_string(care, value, 6) == "1#0#11"
    assert parse_action("101100", 6) == 0b101100


@pytest.mark.parametrize("text", ["10#", "1020", "1x#1"])
def test_bad_condition_names_the_string(text):
    with pytest.raises(MessageError, match=repr(text)):
        parse_condition(text, 4)


def test_actions_have_no_hash():
    with pytest.raises(MessageError, match="action"):
        parse_action("10#1", 4)


def test_payload_must_fit():
    with pytest.raises(MessageError, match="payload"):
        encode_message(0, 0b100, payload_length=2, message_length=6)
    with pytest.raises(MessageError, match="exceeds"):
        encode_message(0, 0b1, payload_length=5, message_length=6)


@pytest.mark.parametrize("action", ["000110", "010110", "110110"])
def test_internal_messages_carry_the_internal_tag_whatever_the_action_tag(action):
    # A GA-made internal classifier whose action starts with the environment tag 00 cannot forge a
    # sensor message: what it posts is tagged 01 (L361: the tag tells classifier-made messages apart).
    rules = [("00####", "00####", action), ("00####", "00####", "100101")]
    lcs = ClassifierSystem(n_classifiers=2, ga_n_replaced=1, internal_tag=0b01, random_state=0).reset(rules=rules)
    lcs.act(0b000100)
    lcs.learn(10.0)
    lcs.act(0b001000)
    assert message_string(lcs.message_list_.internal[0], 6) == "010110"
    assert lcs.message_list_.n_environment == 1 and len(lcs.message_list_.internal) == 1
