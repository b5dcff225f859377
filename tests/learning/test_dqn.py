"""DQN (and HER, which shares its acting and stop rule): learning, masks, weights, seeds, budget."""

from __future__ import annotations

import numpy as np
import pytest

from kb_agent.errors import KBAgentError
from kb_agent.learning.bitflip import BitFlipEnv
from kb_agent.learning.config import DQNConfig, HERConfig
from kb_agent.learning.dqn import DQN
from kb_agent.learning.her import HER
from kb_agent.learning.progress import Progress
from tests.learning.conftest import ChainEnv


def make(kind: str, config, n_obs: int, n_actions: int):
    if kind == "her":
        return HER(config, obs_dim=n_obs, goal_dim=n_obs, n_actions=n_actions)
    return DQN(config, obs_dim=n_obs, n_actions=n_actions)


def test_dqn_learns_a_chain_from_observations_only(fast_config, chain_env):
    learner = DQN(fast_config(), obs_dim=6, n_actions=3)
    result = learner.learn(chain_env)
    assert result.reached and result.steps < 3_000
    obs, info = chain_env.reset()
    for _ in range(5):  # greedy walks straight to the end: 5 steps right
        obs, reward, terminated, _, info = chain_env.step(learner.act(obs, info["action_mask"]))
    assert terminated and info["is_success"]


def test_goal_conditioned_dqn_learns_bitflip_3(fast_config):
    learner = DQN(fast_config(total_steps=5_000), obs_dim=3, n_actions=3, goal_dim=3)
    assert learner.learn(BitFlipEnv(3)).reached


@pytest.mark.parametrize("kind", ["dqn", "her"])
def test_masked_actions_are_never_taken(kind, fast_config, record):
    # epsilon ends at 0.3, so both random and greedy choices are exercised under random masks
    config = fast_config(HERConfig if kind == "her" else DQNConfig, total_steps=1_500,
                         exploration_final_eps=0.3, learning_starts=100)
    env = record(BitFlipEnv(5), seed=1)
    make(kind, config, 5, 5).learn(env)
    assert len(env.actions) == 1_500
    assert all(mask[action] for action, mask in zip(env.actions, env.masks))


def test_greedy_act_respects_the_mask(fast_config):
    learner = DQN(fast_config(), obs_dim=3, n_actions=3, goal_dim=3)
    obs = {"observation": np.zeros(3, np.float32), "desired_goal": np.ones(3, np.float32)}
    best = int(np.argmax(learner.q_values(obs)))
    mask = np.ones(3, bool)
    mask[best] = False
    assert learner.act(obs, mask) != best
    learner.epsilon = 1.0
    assert all(learner.act(obs, mask, greedy=False) != best for _ in range(100))


def test_exploration_weights_bias_random_actions_in_learn(fast_config, record):
    config = fast_config(total_steps=600, exploration_initial_eps=1.0, exploration_final_eps=1.0)
    env = record(BitFlipEnv(6), random_masks=False)
    weights = np.array([0.0, 0.0, 0.0, 8.0, 1.0, 1.0])
    DQN(config, obs_dim=6, n_actions=6, goal_dim=6).learn(env, exploration_weights=weights)
    counts = np.bincount(env.actions, minlength=6) / len(env.actions)
    assert counts[:3].sum() == 0
    assert counts[3] == pytest.approx(0.8, abs=0.06)


def test_bad_exploration_weights_are_refused(fast_config):
    with pytest.raises(KBAgentError, match="exploration_weights"):
        DQN(fast_config(), obs_dim=4, n_actions=4, goal_dim=4).learn(BitFlipEnv(4), exploration_weights=[1, 2])


def test_env_that_does_not_fit_is_refused(fast_config):
    with pytest.raises(KBAgentError, match="observation"):
        DQN(fast_config(), obs_dim=5, n_actions=4, goal_dim=4).learn(BitFlipEnv(4))
    with pytest.raises(KBAgentError, match="actions"):
        DQN(fast_config(), obs_dim=4, n_actions=3).learn(BitFlipEnv(4))


@pytest.mark.parametrize("kind", ["dqn", "her"])
def test_same_seed_same_run(kind, fast_config):
    def run(seed):
        config = fast_config(HERConfig if kind == "her" else DQNConfig, total_steps=1_500, seed=seed)
        learner = make(kind, config, 4, 4)
        result = learner.learn(BitFlipEnv(4))
        return result, learner.state_dict()

    (first, weights), (again, weights_again), (other, _) = run(3), run(3), run(4)
    assert first.success_curve == again.success_curve
    assert first.episode_lengths == again.episode_lengths
    assert all(np.array_equal(weights[k], weights_again[k]) for k in weights)
    assert first.episode_lengths != other.episode_lengths


def test_budget_and_callback(fast_config):
    seen: list[Progress] = []
    result = DQN(fast_config(total_steps=400), 4, 4, goal_dim=4).learn(BitFlipEnv(4), callback=seen.append)
    assert result.steps == 400 and not result.reached
    assert len(seen) == result.episodes == len(result.episode_successes) == len(result.episode_lengths)
    assert seen[-1].steps <= 400 and seen[-1].total_steps == 400
    assert sum(result.episode_lengths) <= 400 and result.wall_time > 0

    stop_after = 3
    result = DQN(fast_config(), 4, 4, goal_dim=4).learn(BitFlipEnv(4), callback=lambda p: p.episodes < stop_after)
    assert result.stopped and result.episodes == stop_after


def test_stops_at_the_threshold_over_a_full_window(fast_config, chain_env):
    result = DQN(fast_config(success_window=30, success_threshold=0.9), 6, 3).learn(chain_env)
    assert result.reached and result.episodes >= 30
    assert sum(result.episode_successes[-30:]) / 30 >= 0.9
    assert result.success_curve[-1] == (result.steps, pytest.approx(sum(result.episode_successes[-30:]) / 30))


def test_config_is_validated():
    with pytest.raises(KBAgentError, match="gamma"):
        DQNConfig(gamma=1.5)
    with pytest.raises(KBAgentError, match="goal_selection_strategy"):
        HERConfig(goal_selection_strategy="episode")
    with pytest.raises(KBAgentError, match=r"success_share must be in \[0, 1\)"):
        HERConfig(success_share=1.0)
    with pytest.raises(KBAgentError, match="needs a HERConfig"):
        HER(DQNConfig(), obs_dim=2, goal_dim=2, n_actions=2)



class _OneStepEnv(ChainEnv):
    """Every episode lasts one step; odd episodes are practice and fail, even ones succeed."""

    def __init__(self):
        super().__init__(length=2, max_steps=1)
        self.episode = 0

    def reset(self, *, seed=None, options=None):
        self.episode += 1
        return super().reset(seed=seed, options=options)

    def step(self, action):
        obs, _, _, _, info = super().step(action)
        counted = self.episode % 2 == 0
        return obs, 0.0, True, False, {**info, "is_success": counted, "counts_for_success": counted}


def test_practice_episodes_do_not_count_toward_the_stop_rule():
    learner = DQN(DQNConfig(total_steps=1_000, learning_starts=10_000, seed=0), obs_dim=2, n_actions=3)
    result = learner.learn(_OneStepEnv())
    # half the episodes fail, but they are practice: the counted ones all succeed
    assert result.reached and result.episodes == 200


def test_the_stop_rule_waits_for_min_steps():
    config = DQNConfig(total_steps=1_000, learning_starts=10_000, seed=0, min_steps=700)
    result = DQN(config, obs_dim=2, n_actions=3).learn(_OneStepEnv())
    assert result.reached and result.steps == 700  # the window was full and at 1.0 after 200
    with pytest.raises(KBAgentError, match="min_steps must be >= 0"):
        DQNConfig(min_steps=-1)


def test_a_success_share_of_the_batch_comes_from_episodes_that_reached_the_goal():
    """DQN's buffer knows an episode by its end: of 5 episodes of 10 steps, one ended at the
    goal; with success_share 0.5, half the batch and a fifth of the rest replay it. An
    episode whose slots the ring reuses is gone from the successes with them."""
    from kb_agent.learning.replay import ReplayBuffer

    buf = ReplayBuffer(50, 1, 2, np.random.default_rng(0), success_share=0.5)
    for e in range(5):
        for t in range(10):
            buf.add(np.array([10.0 * e + t]), 0, -1.0, np.array([10.0 * e + t + 1]), e == 2 and t == 9, None)
        buf.end_episode(success=e == 2)
    won = lambda batch: (batch.inputs[:, 0] >= 20) & (batch.inputs[:, 0] < 30)  # noqa: E731
    assert won(buf.sample(4000)).mean() == pytest.approx(0.5 + 0.5 * 0.2, abs=0.03)
    for t in range(30):  # a long failure overwrites the success
        buf.add(np.array([100.0 + t]), 0, -1.0, np.array([101.0 + t]), False, None)
    buf.end_episode(success=False)
    assert not won(buf.sample(1000)).any() and not buf.succeeded.any()
