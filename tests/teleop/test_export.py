"""``hfa export DEMO --format minari``: demonstrations as Minari datasets, read back with Minari's own reader."""

import json
import sys
from pathlib import Path

import minari
import numpy as np
import pytest

from hfa.cli import main
from humanoid.env import ACTIONS
from teleop import demonstration
from teleop.errors import ExportError
from teleop.export import export_minari
from teleop.recording import BALL_SERVO_FEATURES, BALL_SERVO_STATES
from teleop.session import Session
from teleop.worlds import make_world, reset

DEMOS = Path(__file__).parents[2] / "demos"
HUMANOID = {"id": "humanoid/BallField-v1", "params": {}}


def load(root, dataset_id, monkeypatch):
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(root))
    return minari.load_dataset(dataset_id)


def episode_meta(dataset):
    return list(dataset.storage.get_episode_metadata(range(dataset.total_episodes)))


def features_of(world):
    """The world's features in the dataset's encoding (parameterised ones per target), computed here from the world."""
    out, plain = {}, world.observe()
    for f in world.features:
        for target in world.targets if f.parameters else [None]:
            value = world.measure(f.name, {f.parameters[0]: target}) if target else plain[f.name]
            out[f"{f.name}({target})" if target else f.name] = f.values.index(value) if f.kind == "categorical" else value
    return out


def assert_features(observations, k, world):
    for key, value in features_of(world).items():
        assert np.ravel(observations["features"][key][k])[0] == value, (key, k)


def test_doorkey_exports_and_its_env_actions_replayed_in_a_fresh_world_give_its_observations_and_rewards(tmp_path, monkeypatch, capsys):
    code = main(["export", str(DEMOS / "doorkey.json"), "--format", "minari", "--out", str(tmp_path), "--json"])
    lines = capsys.readouterr().out.splitlines()
    assert code == 0 and len(lines) == 1
    out = json.loads(lines[0])
    assert out["dataset_id"] == "hfa/doorkey-v0" and out["path"] == str(tmp_path / "hfa" / "doorkey-v0") and out["env_id"] == "MiniGrid-DoorKey-6x6-v0"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["hfa"]  # the temporary root is gone
    assert "jax" not in sys.modules  # Minari's writer from whole buffers: minari[hdf5] suffices
    dataset = load(tmp_path, "hfa/doorkey-v0", monkeypatch)
    assert (dataset.total_episodes, dataset.total_steps) == (out["episodes"], out["steps"])
    hfa = dataset.storage.metadata["hfa"]
    assert dataset.action_space.n == len(hfa["actions"]) == out["n_actions"]

    # Actions against a replay: the state each phase's session was in on each tick.
    states = {}
    demonstration.replay(demonstration.load(DEMOS / "doorkey.json"), library=tmp_path / "lib.json",
                         on_tick=lambda i, s: states.setdefault((i, s.tick), (s.state, s.mode)))
    metas = episode_meta(dataset)
    assert [m["phase"] for m in metas] == ["go_to"] * 18 + ["doorkey"] * 2  # 18 go_to episodes, then the top level's 2
    world = make_world({"id": "hfa/DoorKey-v0", "params": {}})
    names = {index: name for name, index in world.body.actions.items()}
    try:
        for episode, meta in zip(dataset, metas):
            ticks = episode.infos["tick"]
            for k, action in enumerate(episode.actions):
                entry = hfa["actions"][action]
                state, mode = states[(meta["phase_index"], ticks[k + 1])]
                assert (entry["phase"], entry["state"]) == (meta["phase"], state)
                assert episode.infos["testing"][k + 1] == (mode == "testing")
            # The environment's own actions, replayed from the episode's seed and start, give the same observations.
            reset(world, seed=int(meta["world_seed"]), start=json.loads(meta["start"]))
            assert_features(episode.observations, 0, world)
            for k in range(len(episode)):
                env_action = int(episode.infos["env_action"][k + 1])
                world.body.perform(names.get(env_action))
                world.tick()
                step = world.last_step()
                assert (step.reward, step.terminated) == (episode.rewards[k], episode.terminations[k])
                assert episode.truncations[k] == (step.truncated or (k == len(episode) - 1 and not step.terminated))  # cut: truncated
                for key in ("image", "direction"):
                    assert np.array_equal(episode.observations["env"][key][k + 1], world.observation[key]), (meta, k, key)
                assert_features(episode.observations, k + 1, world)
            assert episode.terminations[-1] or episode.truncations[-1]
    finally:
        world.close()
    assert dataset[18].terminations[-1] and dataset[18].rewards[-1] > 0  # the top level's taught episode reaches the goal


def test_a_humanoid_session_exports_as_ball_servo_episodes_matching_what_the_session_saw(tmp_path, monkeypatch):
    world = make_world(HUMANOID)
    seen = []

    def run(n):
        for _ in range(n):
            s.step(1)
            seen.append((s.episode, s.state, s.mode, world.observe()))

    with Session(world, name="servo", states=BALL_SERVO_STATES, features=BALL_SERVO_FEATURES, library=tmp_path / "lib.json",
                 seed=1, start=1, world_spec=HUMANOID) as s:
        s.direct("left")
        run(12)
        s.direct("forwardL")
        run(8)
        s.reset(seed=2, start=3)
        run(2)  # the start state: the robot stands
        s.direct("right")
        run(6)
        s.test()
        run(6)
        demo = demonstration.build(HUMANOID, [s])
    world.close()
    demonstration.write(tmp_path / "servo.json", demo)
    out = export_minari(tmp_path / "servo.json", out=tmp_path / "datasets")
    assert (out["dataset_id"], out["episodes"], out["steps"], out["env_id"]) == ("hfa/servo-v0", 2, 34, "humanoid/BallServo-v1")
    dataset = load(tmp_path / "datasets", "hfa/servo-v0", monkeypatch)
    actions = dataset.storage.metadata["hfa"]["actions"]
    assert [a["state"] for a in actions] == ["start", "left", "right", "forwardL", "forwardR", "done", "failed"]
    assert [(m["world_seed"], json.loads(m["start"])) for m in episode_meta(dataset)] == [(1, 1), (2, 3)]
    steps = [(e, k) for e, episode in enumerate(dataset) for k in range(len(episode))]
    assert len(steps) == len(seen)
    for (e, k), (n_episode, state, mode, features) in zip(steps, seen):
        episode = dataset[e]
        behaviour = BALL_SERVO_STATES.get(state, "stop")
        assert (e, actions[episode.actions[k]]["state"]) == (n_episode, state)
        assert episode.infos["env_action"][k + 1] == ACTIONS.index(behaviour)
        assert bool(episode.infos["testing"][k + 1]) == (mode == "testing")
        assert episode.observations["features"]["ball_x"][k + 1][0] == features["ball_x"]
        assert episode.observations["env"]["ball_x"][k + 1][0] == np.float32(features["ball_x"])
        assert episode.observations["features"]["ball_visible"][k + 1] == int(features["ball_visible"])
    for episode in dataset:  # cut by the reset and by the end of the phase: truncated, no reward
        assert episode.truncations.tolist() == [False] * (len(episode) - 1) + [True] and not episode.terminations.any()
        assert not episode.rewards.any()
    env = dataset.recover_environment()  # anyone's tools can rebuild the environment from the dataset
    try:
        assert env.observation_space == dataset.observation_space["env"] and env.spec.kwargs["noise_sd"] == 0.0
    finally:
        env.close()


def test_bad_input_is_refused_naming_the_value_and_nothing_is_written(tmp_path, capsys):
    toy = {"id": "hfa/Toy-v0", "params": {}}
    with Session(make_world(toy), name="servo", states=BALL_SERVO_STATES, features=BALL_SERVO_FEATURES, world_spec=toy) as s:
        s.direct("left")
        s.step(3)
        demonstration.write(tmp_path / "toy.json", demonstration.build(toy, [s]))
    root = tmp_path / "datasets"
    with pytest.raises(ExportError, match=r"toy.json: world 'hfa/Toy-v0' is not a Gymnasium environment"):
        export_minari(tmp_path / "toy.json", out=root)
    doc = json.loads((DEMOS / "ball-servo.json").read_text())
    doc["world"]["params"]["tick_s"] = 0.05
    (tmp_path / "fast.json").write_text(json.dumps(doc))
    with pytest.raises(ExportError, match=r"fast.json: world .*humanoid/BallServo-v1 runs with tick_s=0.1; this world has tick_s=0.05"):
        export_minari(tmp_path / "fast.json", out=root)
    with pytest.raises(ExportError, match=r"--id: 'no spaces!' is not a Minari dataset id"):
        export_minari(DEMOS / "doorkey.json", out=root, dataset_id="no spaces!")
    (tmp_path / "a-file").write_text("")
    with pytest.raises(ExportError, match=r"--out .*a-file: is not a directory"):
        export_minari(DEMOS / "doorkey.json", out=tmp_path / "a-file")
    assert not root.exists()
    (root / "hfa" / "doorkey-v0").mkdir(parents=True)
    assert main(["export", str(DEMOS / "doorkey.json"), "--format", "minari", "--out", str(root)]) == 1
    assert "dataset 'hfa/doorkey-v0' exists already at" in capsys.readouterr().err
    assert main(["export", str(DEMOS / "doorkey.json"), "--format", "rlds", "--out", str(root)]) == 1
    assert "--format: 'rlds' is not a format hfa exports; formats: ['minari']" in capsys.readouterr().err
    assert [p.name for p in root.iterdir()] == ["hfa"] and [p.name for p in (root / "hfa").iterdir()] == ["doorkey-v0"]
    assert not any((root / "hfa" / "doorkey-v0").iterdir())
