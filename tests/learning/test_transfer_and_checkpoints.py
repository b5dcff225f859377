"""Transfer (a new learner starts from old weights) and checkpoints loaded with weights_only."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from kb_agent.errors import KBAgentError
from kb_agent.learning.bitflip import BitFlipEnv
from kb_agent.learning.config import HERConfig
from kb_agent.learning.dqn import DQN
from kb_agent.learning.errors import CheckpointError, TransferError
from kb_agent.learning.her import HER

OBS = {"observation": np.array([1, 0, 1, 0], np.float32), "desired_goal": np.array([0, 0, 1, 1], np.float32)}


@pytest.fixture
def trained(fast_config) -> HER:
    learner = HER(fast_config(HERConfig, total_steps=800, seed=1), obs_dim=4, goal_dim=4, n_actions=4)
    learner.learn(BitFlipEnv(4))
    return learner


def test_a_learner_trained_on_can_keep_the_replay_it_learned_from(trained, fast_config):
    """A refined executor keeps its old transitions (a copy: the old learner's stay its own),
    not the old env's reward function, and samples them with its own random stream."""
    successor = HER(fast_config(HERConfig, seed=2), obs_dim=4, goal_dim=4, n_actions=4)
    assert len(successor.buffer) == 0 < len(trained.buffer)
    successor.take_replay(trained)
    assert len(successor.buffer) == len(trained.buffer)
    assert np.array_equal(successor.buffer.observations, trained.buffer.observations)
    assert successor.buffer.observations is not trained.buffer.observations
    assert successor.buffer.rng is successor.rng and successor.buffer.compute_reward is None
    successor.learn(BitFlipEnv(4))  # learn tells the buffer its new env's reward
    assert successor.buffer.compute_reward is not None and len(successor.buffer) > len(trained.buffer)
    other = DQN(fast_config(), obs_dim=8, n_actions=4)
    other.take_replay(trained)  # another kind of learner: nothing to take
    assert len(other.buffer) == 0


def test_transfer_copies_weights_into_a_new_learner(trained, fast_config):
    successor = HER(fast_config(HERConfig, seed=2), obs_dim=4, goal_dim=4, n_actions=4)
    assert not np.allclose(successor.q_values(OBS), trained.q_values(OBS))
    successor.load_state_dict(trained.state_dict())
    assert np.allclose(successor.q_values(OBS), trained.q_values(OBS))
    # the target network starts from the same weights, and the copy is not shared
    x = torch.from_numpy(successor._input(OBS))[None]
    assert torch.allclose(successor.target_network(x), successor.q_network(x))
    successor.learn(BitFlipEnv(4))
    assert not np.allclose(successor.q_values(OBS), trained.q_values(OBS))


def test_transfer_between_dqn_and_her_of_the_same_shape(trained, fast_config):
    dqn = DQN(fast_config(), obs_dim=4, n_actions=4, goal_dim=4)
    dqn.load_state_dict(trained.state_dict())
    assert np.allclose(dqn.q_values(OBS), trained.q_values(OBS))


def test_transfer_refuses_weights_of_another_shape(trained, fast_config):
    other = HER(fast_config(HERConfig), obs_dim=5, goal_dim=4, n_actions=4)
    with pytest.raises(TransferError, match=r"0.weight has shape \(64, 8\), this network needs \(64, 9\)"):
        other.load_state_dict(trained.state_dict())
    assert isinstance(TransferError("x"), KBAgentError)
    with pytest.raises(TransferError, match="missing"):
        other.load_state_dict({})


def test_save_load_round_trip(trained, tmp_path):
    path = tmp_path / "executors" / "her.pt"
    trained.save(path)
    payload = torch.load(path, weights_only=True)  # plain data all the way down
    assert payload["class"] == "HER" and payload["obs_dim"] == 4 and payload["config"]["seed"] == 1
    loaded = HER.load(path)
    assert loaded.config == trained.config
    assert (loaded.obs_dim, loaded.goal_dim, loaded.n_actions) == (4, 4, 4)
    assert np.allclose(loaded.q_values(OBS), trained.q_values(OBS))
    assert loaded.act(OBS) == trained.act(OBS)


def test_load_learner_rebuilds_whichever_class_saved(trained, fast_config, tmp_path):
    from kb_agent.learning import load_learner

    trained.save(tmp_path / "her.pt")
    DQN(fast_config(), obs_dim=4, n_actions=4).save(tmp_path / "dqn.pt")
    assert type(load_learner(tmp_path / "her.pt")) is HER
    assert type(load_learner(tmp_path / "dqn.pt")) is DQN
    payload = torch.load(tmp_path / "dqn.pt", weights_only=True)
    torch.save(dict(payload, **{"class": "PPO"}), tmp_path / "ppo.pt")
    with pytest.raises(CheckpointError, match="holds a PPO learner"):
        load_learner(tmp_path / "ppo.pt")


def test_checkpoint_of_another_class_is_refused(trained, tmp_path):
    path = tmp_path / "her.pt"
    trained.save(path)
    with pytest.raises(CheckpointError, match=r"her\.pt: holds a HER learner, not a DQN"):
        DQN.load(path)


@pytest.mark.parametrize("content", [b"", b"not a checkpoint at all", b"PK\x03\x04 truncated zip"])
def test_corrupt_checkpoint_is_refused(tmp_path, content):
    path = tmp_path / "bad.pt"
    path.write_bytes(content)
    with pytest.raises(CheckpointError, match=r"bad\.pt: not a readable learner checkpoint"):
        HER.load(path)


def test_truncated_checkpoint_is_refused(trained, tmp_path):
    path = tmp_path / "cut.pt"
    trained.save(path)
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    with pytest.raises(CheckpointError, match="cut.pt"):
        HER.load(path)


class Payload:
    """Not plain data: weights_only loading must refuse to unpickle it."""


def test_checkpoint_with_code_is_refused(tmp_path):
    path = tmp_path / "code.pt"
    torch.save({"format": "kb-agent-learner/1", "class": "HER", "object": Payload()}, path)
    with pytest.raises(CheckpointError, match="not a readable learner checkpoint"):
        HER.load(path)


def test_mismatched_or_incomplete_checkpoint_is_refused(trained, tmp_path):
    path = tmp_path / "tampered.pt"
    trained.save(path)
    payload = torch.load(path, weights_only=True)
    payload["obs_dim"] = 7
    torch.save(payload, path)
    with pytest.raises(CheckpointError, match=r"tampered\.pt: weights do not fit"):
        HER.load(path)
    payload["config"]["no_such_setting"] = 1
    torch.save(payload, path)
    with pytest.raises(CheckpointError, match="no_such_setting"):
        HER.load(path)
    del payload["state_dict"]
    torch.save(payload, path)
    with pytest.raises(CheckpointError, match="'state_dict' is missing"):
        HER.load(path)
    torch.save({"format": "something/else"}, path)
    with pytest.raises(CheckpointError, match="not a kb-agent learner checkpoint"):
        HER.load(path)


def test_checkpoint_error_can_carry_a_whole_message():
    assert str(CheckpointError("a.pt: not a readable learner checkpoint")) == "a.pt: not a readable learner checkpoint"


def test_missing_checkpoint_is_refused(tmp_path):
    with pytest.raises(CheckpointError, match="no such checkpoint file"):
        DQN.load(tmp_path / "nowhere.pt")
