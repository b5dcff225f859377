"""Double DQN: the learner of RAPid-Learn+DQN, and the base that HER extends with hindsight.

The algorithm (Mnih et al. 2015, with van Hasselt et al.'s double Q target):

1. act epsilon-greedily over the allowed actions (the env's `info["action_mask"]`), epsilon
   decaying linearly; random actions follow the knowledge-guided `exploration_weights`;
2. store each transition in a replay buffer (numpy ring, uniform sampling);
3. every `train_freq` steps, take gradient steps on the Huber loss between Q(s, a) and
   r + gamma * Q_target(s', argmax_a' Q(s', a')), the argmax over the actions allowed in s';
4. every `target_update_interval` steps, move the target network toward the online one;
5. stop once the success rate over the last `success_window` episodes reaches the threshold,
   or the step budget is spent.

By default (`goal_dim=0`) the network sees `obs["observation"]` only: the goal of a
RAPid-Learn MDP is fixed, so it lives in the reward. With `goal_dim > 0` the input is
concat(observation, desired_goal) (a UVFA), still without relabelling: the baseline HER beats.
"""

from __future__ import annotations

import copy
import os
import time
from collections.abc import Callable, Mapping
from dataclasses import asdict
from typing import TypeVar

import gymnasium as gym
import numpy as np
import torch
import torch.nn.functional as F

from kb_agent.errors import KBAgentError
from kb_agent.learning import checkpoint
from kb_agent.learning.config import DQNConfig
from kb_agent.learning.errors import CheckpointError, LearnerConfigError, TransferError
from kb_agent.learning.exploration import check_mask, check_weights, greedy_action, linear_epsilon, random_action
from kb_agent.learning.networks import check_fits, q_network, resolve_device
from kb_agent.learning.progress import LearnResult, Progress, SuccessWindow
from kb_agent.learning.replay import Batch, ReplayBuffer

Callback = Callable[[Progress], "bool | None"]
L = TypeVar("L", bound="DQN")


class DQN:
    """A double DQN learner over a gymnasium env with Dict observations and Discrete actions."""

    config_class = DQNConfig

    def __init__(self, config: DQNConfig, obs_dim: int, n_actions: int, goal_dim: int = 0):
        if not isinstance(config, self.config_class):
            raise LearnerConfigError(f"{type(self).__name__} needs a {self.config_class.__name__}, "
                                     f"got {type(config).__name__}")
        for name, value, least in (("obs_dim", obs_dim, 1), ("n_actions", n_actions, 1), ("goal_dim", goal_dim, 0)):
            if int(value) != value or value < least:
                raise LearnerConfigError(f"{type(self).__name__}: {name} must be an integer >= {least}, got {value!r}")
        self.config = config
        self.obs_dim, self.goal_dim, self.n_actions = int(obs_dim), int(goal_dim), int(n_actions)
        self.input_dim = self.obs_dim + self.goal_dim
        self.device = resolve_device(config.device)
        self.rng = np.random.default_rng(config.seed)
        # A private torch RNG stream: same seed, same initial weights, and callers' RNG untouched.
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(config.seed)
            network = q_network(self.input_dim, self.n_actions, config.hidden_sizes)
        self.q_network = network.to(self.device)
        self.target_network = copy.deepcopy(self.q_network).requires_grad_(False)
        self.optimizer = self._optimizer()
        self.buffer = self._make_buffer()
        self.epsilon = config.exploration_initial_eps
        self.exploration_weights: np.ndarray | None = None
        self.num_timesteps = self.num_episodes = 0

    # -- acting ---------------------------------------------------------------------------

    def act(self, obs: Mapping[str, np.ndarray] | np.ndarray, action_mask: np.ndarray | None = None,
            greedy: bool = True) -> int:
        """An allowed action for `obs`: the best one, or epsilon-greedy when `greedy` is False."""
        mask = check_mask(action_mask, self.n_actions)
        if not greedy and self.rng.random() < self.epsilon:
            return random_action(self.rng, self.n_actions, mask, self.exploration_weights)
        return greedy_action(self.q_values(obs), mask)

    def q_values(self, obs: Mapping[str, np.ndarray] | np.ndarray) -> np.ndarray:
        """The network's value of each action in `obs` (a Dict observation or the input vector)."""
        x = torch.from_numpy(self._input(obs)).to(self.device)
        with torch.no_grad():
            return self.q_network(x[None])[0].cpu().numpy()

    def evaluate(self, env: gym.Env, episodes: int = 100, seed: int | None = None) -> float:
        """Share of `episodes` the greedy policy ends with `info["is_success"]` (nothing is learned)."""
        successes = 0
        obs, info = env.reset(seed=seed)
        for episode in range(episodes):
            if episode:
                obs, info = env.reset()
            done = False
            while not done:
                obs, _, terminated, truncated, info = env.step(self.act(obs, info.get("action_mask")))
                done = terminated or truncated
            successes += bool(info.get("is_success", False))
        return successes / episodes if episodes else 0.0

    def _input(self, obs: Mapping[str, np.ndarray] | np.ndarray) -> np.ndarray:
        if isinstance(obs, Mapping):
            parts = [obs["observation"], obs["desired_goal"]] if self.goal_dim else [obs["observation"]]
            x = np.concatenate([np.asarray(p, np.float32).reshape(-1) for p in parts])
        else:
            x = np.asarray(obs, np.float32).reshape(-1)
        if x.shape[0] != self.input_dim:
            raise LearnerConfigError(f"observation has {x.shape[0]} values, this learner takes {self.input_dim} "
                                     f"(obs_dim {self.obs_dim} + goal_dim {self.goal_dim})")
        return x

    # -- learning -------------------------------------------------------------------------

    def learn(self, env: gym.Env, callback: Callback | None = None,
              exploration_weights: np.ndarray | None = None) -> LearnResult:
        """Train on `env` until the success threshold or the step budget; say what happened."""
        threads = torch.get_num_threads()
        if self.config.num_threads:
            torch.set_num_threads(self.config.num_threads)
        try:
            return self._learn(env, callback, exploration_weights)
        finally:
            torch.set_num_threads(threads)

    def _learn(self, env: gym.Env, callback: Callback | None, exploration_weights: np.ndarray | None) -> LearnResult:
        cfg = self.config
        self._check_env(env)
        self.exploration_weights = check_weights(exploration_weights, self.n_actions)
        self._begin(env)
        window = SuccessWindow(cfg.success_window, cfg.success_threshold)
        result = LearnResult()
        decay_steps = cfg.exploration_steps or cfg.exploration_fraction * cfg.total_steps
        start = time.perf_counter()
        # Seed only the env's first reset: later resets continue its RNG stream (gymnasium's rule).
        obs, info = env.reset(seed=cfg.seed if self.num_episodes == 0 else None)
        length = 0
        while result.steps < cfg.total_steps:
            self.epsilon = linear_epsilon(result.steps, cfg.exploration_initial_eps,
                                          cfg.exploration_final_eps, decay_steps)
            action = self.act(obs, info.get("action_mask"), greedy=False)
            next_obs, reward, terminated, truncated, info = env.step(action)
            self._store(obs, action, float(reward), next_obs, bool(terminated), info)
            result.steps += 1
            self.num_timesteps += 1
            length += 1
            self._maybe_train(result.steps)
            if terminated or truncated:
                if self._finish_episode(result, window, info, length, callback):
                    break
                obs, info = env.reset()
                length = 0
            else:
                obs = next_obs
        result.wall_time = time.perf_counter() - start
        return result

    def _finish_episode(self, result: LearnResult, window: SuccessWindow, info: Mapping, length: int,
                        callback: Callback | None) -> bool:
        """Record an ended episode and report it; True when learning should stop."""
        success = bool(info.get("is_success", False))
        self._end_episode(success)
        self.num_episodes += 1
        # practice episodes (e.g. started from a state reached before) do not count toward
        # the stop rule, which is about the task as posed: info["counts_for_success"] = False
        if info.get("counts_for_success", True):
            window.add(success)
        result.episodes += 1
        result.episode_successes.append(success)
        result.episode_lengths.append(length)
        result.success_curve.append((result.steps, window.rate))
        progress = Progress(result.steps, result.episodes, window.rate, self.epsilon, self.config.total_steps)
        result.stopped = callback is not None and callback(progress) is False
        result.reached = window.reached and result.steps >= self.config.min_steps
        return result.stopped or result.reached

    def _maybe_train(self, steps: int) -> None:
        cfg = self.config
        if steps >= cfg.learning_starts and steps % cfg.train_freq == 0 and len(self.buffer) >= cfg.batch_size:
            for _ in range(cfg.gradient_steps):
                self._train_step(self._sample())
        if steps % cfg.target_update_interval == 0:
            self._update_target()

    def _train_step(self, batch: Batch) -> float:
        """One gradient step on the Huber loss of the (double) DQN target; returns the loss."""
        cfg = self.config
        x, actions, rewards, next_x, terminated, next_masks = (
            torch.from_numpy(a).to(self.device) for a in (batch.inputs, batch.actions, batch.rewards,
                                                          batch.next_inputs, batch.terminated, batch.next_masks))
        if cfg.double_q:  # one forward pass over s and s' together: half the per-call overhead
            q_all = self.q_network(torch.cat([x, next_x]))
            q_values, next_online = q_all[: len(x)], q_all[len(x):].detach()
        else:
            q_values, next_online = self.q_network(x), None
        q = q_values.gather(1, actions[:, None]).squeeze(1)
        with torch.no_grad():
            # A state with no allowed action ends the episode anyway; unmask it to keep values finite.
            next_masks = next_masks | ~next_masks.any(dim=1, keepdim=True)
            next_target = self.target_network(next_x)
            if next_online is not None:
                best = next_online.masked_fill(~next_masks, -torch.inf).argmax(dim=1, keepdim=True)
                next_q = next_target.gather(1, best).squeeze(1)
            else:
                next_q = next_target.masked_fill(~next_masks, -torch.inf).max(dim=1).values
            discounts = cfg.gamma if batch.discounts is None else torch.from_numpy(batch.discounts).to(self.device)
            target = rewards + discounts * (1.0 - terminated) * next_q
        loss = F.smooth_l1_loss(q, target)
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(self.q_network.parameters(), cfg.max_grad_norm)
        self.optimizer.step()
        return loss.item()

    def _optimizer(self) -> torch.optim.Adam:
        # The fused kernel updates all parameters in one call: a quarter off a small net's step.
        return torch.optim.Adam(self.q_network.parameters(), lr=self.config.learning_rate, fused=True)

    def _update_target(self) -> None:
        with torch.no_grad():
            for target, online in zip(self.target_network.parameters(), self.q_network.parameters()):
                target.lerp_(online, self.config.tau)

    # -- what HER overrides: the buffer and what is stored ------------------------------------

    def _make_buffer(self) -> ReplayBuffer:
        return ReplayBuffer(self.config.buffer_size, self.input_dim, self.n_actions, self.rng,
                            success_share=self.config.success_share)

    def take_replay(self, other: object) -> None:
        """Start from a copy of ``other``'s replay: a learner trained on from ``other``'s
        weights keeps the transitions those were learned from, so what it learns from a new
        start does not crowd out what it knew (an empty replay of the new tasks' episodes
        alone drifted: a planting executor refined after one failure then failed on 3 of 100
        maps it had passed)."""
        if type(other) is type(self) and len(other.buffer):
            # the arrays, not what the buffer was told of its env (HER's reward function is
            # a method of the old MDP; `learn` tells it the new one)
            memo = {id(other.buffer.rng): self.rng}
            if hasattr(other.buffer, "compute_reward"):
                memo[id(other.buffer.compute_reward)] = None
            self.buffer = copy.deepcopy(other.buffer, memo)

    def _begin(self, env: gym.Env) -> None:
        """Hook called at the start of `learn`, once the env has been checked."""
        self.buffer.episode_length = 0  # an episode cut short by the last call is no episode

    def _store(self, obs: Mapping, action: int, reward: float, next_obs: Mapping, terminated: bool,
               info: Mapping) -> None:
        self.buffer.add(self._input(obs), action, reward, self._input(next_obs), terminated,
                        info.get("action_mask"))

    def _end_episode(self, success: bool) -> None:
        """Hook called when an episode ends (terminated or truncated; ``info["is_success"]``)."""
        self.buffer.end_episode(success)

    def _sample(self) -> Batch:
        return self.buffer.sample(self.config.batch_size)

    def _check_env(self, env: gym.Env) -> None:
        name = type(self).__name__
        space = env.observation_space
        if not isinstance(space, gym.spaces.Dict) or "observation" not in space.spaces:
            raise LearnerConfigError(f"{name} needs a Dict observation space with an 'observation' key, got {space}")
        keys = {"observation": self.obs_dim}
        if self.goal_dim:
            keys |= {"desired_goal": self.goal_dim, "achieved_goal": self.goal_dim}
        for key, size in keys.items():
            sub = space.spaces.get(key)
            if sub is None or int(np.prod(sub.shape)) != size:
                found = "missing" if sub is None else f"of size {int(np.prod(sub.shape))}"
                raise LearnerConfigError(f"{name}: observation key {key!r} is {found}, this learner needs {size}")
        actions = env.action_space
        if not isinstance(actions, gym.spaces.Discrete) or int(actions.n) != self.n_actions:
            raise LearnerConfigError(f"{name} has {self.n_actions} actions, the env's action space is {actions}")

    # -- weights and checkpoints ----------------------------------------------------------

    def state_dict(self) -> dict[str, torch.Tensor]:
        """A copy of the Q network's weights (what transfer hands to the next learner)."""
        return {k: v.detach().cpu().clone() for k, v in self.q_network.state_dict().items()}

    def load_state_dict(self, state_dict: Mapping[str, torch.Tensor]) -> None:
        """Start from another learner's weights (transfer); TransferError if they do not fit."""
        check_fits(self.q_network.state_dict(), state_dict)
        self.q_network.load_state_dict(dict(state_dict))
        self.target_network.load_state_dict(self.q_network.state_dict())
        # Adam's moment estimates belong to the old weights' trajectory: start them afresh.
        self.optimizer = self._optimizer()

    def save(self, path: str | os.PathLike) -> None:
        """Write the weights and what is needed to rebuild this learner (see `load`)."""
        checkpoint.write(path, type(self).__name__, self.obs_dim, self.goal_dim, self.n_actions,
                         asdict(self.config), self.state_dict())

    @classmethod
    def load(cls: type[L], path: str | os.PathLike, device: str | None = None) -> L:
        """Rebuild a learner saved by `save` (weights_only); CheckpointError if the file is bad."""
        payload = checkpoint.read(path, cls.__name__)
        try:
            values = dict(payload["config"], **({"device": device} if device else {}))
            config = cls.config_class.from_dict(values)
            learner = cls(config, obs_dim=payload["obs_dim"], goal_dim=payload["goal_dim"],
                          n_actions=payload["n_actions"])
            learner.load_state_dict(payload["state_dict"])
        except TransferError as err:
            raise CheckpointError(path, str(err)) from err
        except (KBAgentError, TypeError, ValueError) as err:
            raise CheckpointError(path, f"bad learner metadata: {err}") from err
        return learner
