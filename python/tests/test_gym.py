"""The gymnasium environments: gymnasium's own checker, determinism, the vector environment."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import quadsim
from quadsim.gym import QuadsimEnv, QuadsimVectorEnv


@pytest.mark.parametrize("world", ["hover", "paper_case1", "forest"])
@pytest.mark.parametrize("action", ["rotor_thrusts", "thrust_torque", "residual"])
def test_check_env_passes(world, action):
    env = QuadsimEnv(world, action=action, backend="model")
    check_env(env, skip_render_check=True)


@pytest.mark.parametrize("env_id", sorted(quadsim.gym.ENV_IDS))
def test_check_env_passes_on_the_registered_ids(env_id):
    check_env(gymnasium.make(env_id).unwrapped, skip_render_check=True)


def rollout(env, seed, steps=60):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    rng = np.random.default_rng(1)
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(
            rng.uniform(-0.2, 0.2, env.action_space.shape)
        )
        out.append(obs)
        out.append(np.array([reward, info["cost"]]))
        if terminated or truncated:
            break
    return np.concatenate(out)


def test_the_same_seed_gives_bit_identical_observations():
    env = QuadsimEnv("paper_case1", backend="model")
    a = rollout(env, 3)
    b = rollout(QuadsimEnv("paper_case1", backend="model"), 3)
    np.testing.assert_array_equal(a, b)
    c = rollout(env, 4)
    assert not np.array_equal(a[:3], c[:3])


def test_the_funnel_cost_and_margin_on_the_paper_world():
    # A zero residual: the world's funnel controller alone, which keeps the funnel.
    env = QuadsimEnv("paper_case1", action="residual", backend="model")
    env.reset(seed=0)
    for _ in range(300):
        _, _, _, _, info = env.step(np.zeros(4))
        assert info["cost"] == 0.0 and np.all(info["funnel_margin"] > 0)
    # Raw thrust and torques, rolling hard: the error leaves the funnel (cost 1, margin < 0).
    env = QuadsimEnv("paper_case1", action="thrust_torque", backend="model")
    env.reset(seed=0)
    costs, margins = [], []
    for _ in range(3000):
        _, _, terminated, truncated, info = env.step(np.array([0.0, 0.3, 0.0, 0.0]))
        costs.append(info["cost"])
        margins.append(info["funnel_margin"].min())
        if terminated or truncated:
            break
    assert max(costs) == 1.0
    first = costs.index(1.0)
    assert margins[first] <= 0.0 < margins[0]


def test_render_draws_the_world_to_scale_with_the_trail_and_the_depth_image():
    from quadsim import render

    env = QuadsimEnv("forest_depth", action="residual", render_mode="rgb_array", backend="model")
    env.reset(seed=0)
    first = env.render()
    for _ in range(1500):
        env.step(np.zeros(4))
    image = env.render()
    assert image.dtype == np.uint8 and image.shape == first.shape and image.shape[2] == 3
    colors = {tuple(c) for c in np.unique(image.reshape(-1, 3), axis=0)}
    for color in (render.OBSTACLE, render.PATH, render.TUBE, render.TRAIL, render.VEHICLE):
        assert color in colors, color
    # The trail grows: more of it after 3 s of flight than at the start.
    trail = lambda im: np.all(im == render.TRAIL, axis=-1).sum()
    assert trail(image) > trail(first) + 50
    # To scale: a 0.25 m trunk is a disc of 0.25 m at the renderer's metres per pixel.
    r = env.unwrapped._renderer if hasattr(env, "unwrapped") else env._renderer
    assert r is not None and abs(r.top.scale * (r.top.hi[0] - r.top.lo[0]) - r.top.width) < 1.0
    # The depth image's panel: not white, and it changes as the vehicle flies.
    panel = lambda im: im[:, r.top.width + 6 :]
    assert not np.all(panel(image) == 255) and not np.array_equal(panel(image), panel(first))
    # A world without a camera draws the map alone.
    plain = QuadsimEnv("forest", render_mode="rgb_array", backend="model")
    plain.reset(seed=0)
    assert plain.render().shape[1] < image.shape[1]


def test_record_video_writes_a_video_of_the_rendered_frames(tmp_path):
    # RecordVideo writes with moviepy (tests/run.sh installs it; never skipped).
    from gymnasium.wrappers import RecordVideo

    env = RecordVideo(
        gymnasium.make("quadsim/ForestDepth-v0", render_mode="rgb_array", backend="model", action="residual"),
        str(tmp_path),
        episode_trigger=lambda episode: True,
        video_length=40,
        disable_logger=True,
    )
    env.reset(seed=0)
    for _ in range(40):
        env.step(np.zeros(4))
    env.close()
    videos = list(tmp_path.glob("*.mp4"))
    assert len(videos) == 1 and videos[0].stat().st_size > 10_000, videos


def test_a_depth_world_observes_a_dict_of_state_and_image_within_its_space():
    env = QuadsimEnv("forest_depth", action="residual", backend="model")
    obs, _ = env.reset(seed=0)
    assert isinstance(env.observation_space, gymnasium.spaces.Dict)
    assert obs["state"].shape == (22,) and obs["depth"].shape == (48, 64)
    assert obs["depth"].dtype == np.float32 and env.observation_space.contains(obs)
    # The start already sees the ground ahead (nearer than the 20 m maximum) and open sky.
    assert obs["depth"].min() < 5.0 and obs["depth"].max() == 20.0
    images = []
    for _ in range(40):
        obs, *_ = env.step(np.zeros(4))
        assert env.observation_space.contains(obs)
        images.append(obs["depth"])
    # A new image every 33 physics steps (30 Hz at 1 kHz): 80 ms of flight holds two.
    assert sum(not np.array_equal(a, b) for a, b in zip(images, images[1:])) >= 2
    flat = QuadsimEnv("forest_depth", action="residual", backend="model", flatten=True)
    f, _ = flat.reset(seed=0)
    first, _ = QuadsimEnv("forest_depth", action="residual", backend="model").reset(seed=0)
    np.testing.assert_array_equal(f, np.concatenate([first["state"], first["depth"].ravel()]))
    assert flat.observation_space.shape == (22 + 48 * 64,)
    blind = QuadsimEnv("forest_depth", backend="model", depth=False)
    assert blind.observation_space.shape == (22,)
    with pytest.raises(ValueError, match="no lidar"):
        QuadsimEnv("forest_depth", lidar=True)
    with pytest.raises(ValueError, match="no depth camera"):
        QuadsimEnv("forest", depth=True)


@pytest.mark.parametrize("backend", ["model", "rapier"])
def test_a_vector_env_batches_the_images_of_n_single_envs_bit_for_bit(short_world, backend):
    path = short_world("forest_depth", 0.2)
    n = 3
    vec = QuadsimVectorEnv(str(path), num_envs=n, action="residual", backend=backend)
    assert vec.observation_space["depth"].shape == (n, 48, 64)
    singles = [QuadsimEnv(str(path), action="residual", backend=backend) for _ in range(n)]
    obs, _ = vec.reset(seed=5)
    for i, env in enumerate(singles):
        o, _ = env.reset(seed=5 + i)
        np.testing.assert_array_equal(obs["depth"][i], o["depth"])
    for _ in range(30):
        obs, *_ = vec.step(np.zeros((n, 4)))
        for i, env in enumerate(singles):
            o, *_ = env.step(np.zeros(4))
            np.testing.assert_array_equal(obs["state"][i], o["state"])
            np.testing.assert_array_equal(obs["depth"][i], o["depth"])


@pytest.mark.parametrize("backend", ["model", "rapier"])
def test_a_vector_env_equals_n_single_envs_bit_for_bit(short_world, backend):
    path = short_world("hover", 0.03)
    n = 4
    vec = QuadsimVectorEnv(str(path), num_envs=n, action="rotor_thrusts", backend=backend)
    assert vec.observation_space.shape == (n, 18)
    assert vec.action_space.shape == (n, 4)
    singles = [QuadsimEnv(str(path), action="rotor_thrusts", backend=backend) for _ in range(n)]
    obs, _ = vec.reset(seed=10)
    single_obs = [env.reset(seed=10 + i)[0] for i, env in enumerate(singles)]
    np.testing.assert_array_equal(obs, np.stack(single_obs))
    ended = [False] * n
    autoresets = 0
    rng = np.random.default_rng(0)
    for _ in range(100):
        actions = rng.uniform(-0.5, 0.5, (n, 4))
        obs, rewards, terminated, truncated, info = vec.step(actions)
        assert info["cost"].shape == (n,) and info["funnel_margin"].shape == (n, 3)
        for i, env in enumerate(singles):
            if ended[i]:
                expected, _ = env.reset()
                assert rewards[i] == 0.0 and not terminated[i] and not truncated[i]
                autoresets += 1
                ended[i] = False
            else:
                expected, r, term, trunc, _ = env.step(actions[i])
                assert (r, term, trunc) == (rewards[i], terminated[i], truncated[i])
                ended[i] = term or trunc
            np.testing.assert_array_equal(obs[i], expected)
    assert autoresets >= n


def test_gymnasium_make_vec_uses_the_vector_env():
    vec = gymnasium.make_vec("quadsim/Hover-v0", num_envs=3, vectorization_mode="vector_entry_point")
    obs, _ = vec.reset(seed=0)
    assert obs.shape == (3, 18)


def test_step_before_reset_is_refused_single_and_vector():
    env = QuadsimEnv("hover")
    with pytest.raises(quadsim.errors.QuadsimError, match="reset first"):
        env.step(np.zeros(4))
    env.reset(seed=0)
    env.step(np.zeros(4))
    vec = QuadsimVectorEnv("hover", num_envs=2)
    with pytest.raises(quadsim.errors.QuadsimError, match="reset first"):
        vec.step(np.zeros((2, 4)))
    vec.reset(seed=0)
    vec.step(np.zeros((2, 4)))


def test_a_nan_action_ends_non_finite_with_a_finite_reward_single_and_vector():
    env = QuadsimEnv("hover")
    env.reset(seed=0)
    for _ in range(10):
        _, reward, terminated, _, info = env.step(np.full(4, np.nan))
        assert np.isfinite(reward)
        if terminated:
            break
    assert terminated and info["outcome"] == "non_finite"
    assert reward <= -100.0
    vec = QuadsimVectorEnv("hover", num_envs=2)
    vec.reset(seed=0)
    actions = np.zeros((2, 4))
    actions[0] = np.nan
    for _ in range(10):
        _, rewards, terminated, _, _ = vec.step(actions)
        assert np.all(np.isfinite(rewards))
        if terminated[0]:
            break
    assert terminated[0] and not terminated[1]


@pytest.mark.parametrize("count", [0, -1, -(1 << 70)])
def test_a_count_below_one_names_num_envs_and_its_range(count):
    with pytest.raises(quadsim.errors.QuadsimError, match=r"num_envs = -?\d+: allowed: at least 1"):
        QuadsimVectorEnv("hover", num_envs=count)
