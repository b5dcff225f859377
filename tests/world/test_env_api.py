"""The gymnasium contract over every world: check_env, seeded determinism, pickling, the
observation matching its space, the documented info keys, reset options, rendering."""

from __future__ import annotations

import pickle
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from world_helpers import make
from kb_agent.errors import KBAgentError
from kb_agent.world import InvalidActionError
from kb_agent.world.render import save_episode

INFO_KEYS = {"inventory", "selected", "facing", "world", "states", "entity_names", "item_names",
             "action_names", "action_effect", "reason", "is_success"}


def rollout(env, seed, n=200):
    """(action, obs, reward, info) of n seeded random steps."""
    obs, info = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    out = [(None, obs, 0.0, info)]
    for action in rng.integers(env.action_space.n, size=n).tolist():
        obs, reward, terminated, truncated, info = env.step(action)
        out.append((action, obs, reward, info))
        if terminated or truncated:
            obs, info = env.reset()
    return out


def same(a, b):
    for (act_a, obs_a, r_a, info_a), (act_b, obs_b, r_b, info_b) in zip(a, b, strict=True):
        assert act_a == act_b and r_a == r_b and info_a == info_b
        for key in obs_a:
            np.testing.assert_array_equal(obs_a[key], obs_b[key])


def test_check_env(world):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the unbounded inventory Box is on purpose
        check_env(make(*world), skip_render_check=False)


def test_same_seed_same_trajectory(world):
    same(rollout(make(*world), seed=7), rollout(make(*world), seed=7))


def test_pickled_env_continues_identically(world):
    env = make(*world)
    rollout(env, seed=3, n=50)
    clone = pickle.loads(pickle.dumps(env))
    actions = list(range(env.action_space.n)) * 3
    for action in actions:
        a, b = env.step(action), clone.step(action)
        assert a[1:] == b[1:] and all(np.array_equal(a[0][k], b[0][k]) for k in a[0])


def test_observation_matches_space_and_is_a_copy(world):
    env = make(*world)
    for _, obs, _, info in rollout(env, seed=1, n=100):
        assert env.observation_space.contains(obs)
        assert obs["lidar"].shape[1] == len(info["entity_names"])
        assert list(obs["inventory"]) == [info["inventory"][i] for i in info["item_names"]]
    obs, _ = env.reset(seed=0)
    obs["lidar"][:] = 99
    env.step(env.world.action_names.index("left"))
    again = env.step(env.world.action_names.index("right"))[0]
    assert again["lidar"].max() < 99  # the cached scan was not written through


def test_info_keys_and_counts(world):
    env = make(*world)
    _, info = env.reset(seed=0)
    assert set(info) == INFO_KEYS and info["action_effect"] and info["reason"] == ""
    assert set(info["inventory"]) == set(info["item_names"])
    assert list(info["world"]) == info["entity_names"]
    width, height = env.geometry.width, env.geometry.height
    assert sum(info["world"].values()) == width * height - 1  # the agent's cell
    assert len(info["action_names"]) == env.action_space.n == len(set(info["action_names"]))
    assert info["selected"] is None and info["states"] == {}


def test_pogostick_counts_and_names():
    _, info = make("pogostick").reset(seed=0)
    assert info["world"] == {"air": 93, "wall": 44, "tree": 5, "crafting_table": 1}
    assert info["facing"] == "air"
    assert info["action_names"] == [
        "forward", "left", "right", "break", "extract_rubber", "craft_plank", "craft_stick",
        "craft_tree_tap", "craft_pogo_stick", "approach tree", "approach crafting_table",
        "select tree_log", "select plank", "select stick", "select tree_tap", "select rubber",
        "select pogo_stick"]


def test_lidar_sees_the_faced_entity_one_step_ahead():
    env = make("pogostick")
    obs, info = env.reset(seed=0, options={"facing": "tree"})
    tree = info["entity_names"].index("tree")
    assert info["facing"] == "tree" and obs["lidar"][0, tree] == 1


@pytest.mark.parametrize("bad", [-1, 10_000, 1.5, "forward", None])
def test_invalid_action_is_refused(bad):
    env = make("pogostick")
    env.reset(seed=0)
    with pytest.raises(InvalidActionError, match="invalid action"):
        env.step(bad)


def test_reset_options_are_honoured():
    env = make("pogostick", ["dynamite", "fire"])
    obs, info = env.reset(seed=5, options={
        "inventory": {"stick": 4, "plank": 2, "rubber": 1, "iron": 1}, "selected": "rubber",
        "facing": "crafting_table", "world": {"tree": 2, "air": 1}, "states": {"crafting_table": ["on_fire"]}})
    assert info["inventory"]["stick"] == 4 and info["selected"] == "rubber"
    assert info["facing"] == "crafting_table" and info["world"]["tree"] == 2
    assert info["states"] == {"crafting_table": ["on_fire"]}
    assert obs["selected"] == info["item_names"].index("rubber") + 1
    _, _, terminated, _, info = env.step(info["action_names"].index("craft_pogo_stick"))
    assert not info["action_effect"] and not terminated  # burning table


@pytest.mark.parametrize("options,match", [({"inventory": {"gold": 1}}, "unknown item"),
                                           ({"facing": "dragon"}, "unknown entity type"),
                                           ({"colour": 1}, "unknown reset option"),
                                           ({"states": {"tree": ["wet"]}}, "unknown entity state")])
def test_bad_reset_options_are_refused(options, match):
    with pytest.raises(KBAgentError, match=match):
        make("pogostick").reset(seed=0, options=options)


def test_facing_wall_and_too_many_entities():
    env = make("pogostick")
    _, info = env.reset(seed=1, options={"facing": "wall", "world": {"tree": 500}})
    assert info["facing"] == "wall" and info["world"]["air"] == 0


def test_step_limit_truncates():
    env = make("pogostick", max_steps=5)
    env.reset(seed=0)
    flags = [env.step(1)[3] for _ in range(5)]
    assert flags == [False] * 4 + [True]


def test_registered_id_makes_the_env():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = gymnasium.make("kb_agent/GridWorld-v0", novelties=["axe_to_break"])
    _, info = env.reset(seed=0)
    assert "approach axe" in info["action_names"]


def test_render_modes_and_episode_files(tmp_path):
    env = make("pogostick", ["dynamite", "fire"], render_mode="ansi")
    env.reset(seed=0, options={"states": {"crafting_table": ["on_fire"]}})
    text = env.render()
    assert "T tree" in text and "C*" in text and "crafting_table on_fire" in text
    env = make("pogostick", render_mode="rgb_array")
    env.reset(seed=0)
    frames = [env.render()]
    for action in (0, 1, 9):
        env.step(action)
        frames.append(env.render())
    assert frames[0].shape == (96, 96, 3) and frames[0].dtype == np.uint8
    assert save_episode(frames, tmp_path / "ep.gif").stat().st_size > 0
    assert save_episode(frames, tmp_path / "ep.png").stat().st_size > 0
    from PIL import Image

    captions = [f"step {k}\nholding nothing; carrying {'wood ' * 40}" for k in range(len(frames))]
    captions[0] = "start"  # fewer lines: every frame still gets the same band
    saved = save_episode(frames, tmp_path / "told.gif", captions=captions, legend=[("tree", (0, 128, 0))])
    with Image.open(saved) as film:
        sizes = set()
        for k in range(film.n_frames):
            film.seek(k)
            sizes.add(film.size)
    assert len(sizes) == 1 and next(iter(sizes))[1] > frames[0].shape[0] * 4
