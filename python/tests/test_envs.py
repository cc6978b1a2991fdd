"""The built-in tasks with Gymnasium's API, without Gymnasium installed: the same trajectories as the
C++ task for the same seed and actions, info["cost"], spaces with bounds as arrays."""

import numpy as np
import pytest

import gdcbf


@pytest.mark.parametrize("name", gdcbf.task_names())
def test_every_task_resets_and_steps(name):
    env = gdcbf.make_env(name)
    obs, info = env.reset(seed=3)
    assert obs.shape == env.observation_space.shape and "task_seed" in info
    assert env.action_space.low.shape == env.action_space.shape
    action = env.action_space.sample()
    assert env.action_space.contains(action)
    obs2, reward, terminated, truncated, info = env.step(action)
    assert obs2.shape == obs.shape and isinstance(reward, float)
    assert isinstance(terminated, bool) and isinstance(truncated, bool) and "cost" in info


def test_the_same_seed_and_actions_give_the_same_trajectory():
    name = "PointGoal1" if "PointGoal1" in gdcbf.task_names() else "DoubleIntegrator"  # MuJoCo's, lidars and layouts
    a, b = gdcbf.make_env(name), gdcbf.make_env(name)
    oa, _ = a.reset(seed=11)
    ob, _ = b.reset(seed=11)
    assert np.array_equal(oa, ob)
    task = gdcbf.Task(name)
    assert np.array_equal(task.reset(11), oa)
    rng = np.random.default_rng(0)
    for _ in range(50):
        action = rng.uniform(-1, 1, size=a.action_space.shape)
        ra, rb = a.step(action), b.step(action)
        obs, reward, cost, terminal, timeout, constraint = task.step(action)
        assert np.array_equal(ra[0], rb[0]) and np.array_equal(ra[0], obs)
        assert ra[1] == reward and ra[4]["cost"] == cost and ra[4]["constraint"] == constraint


def test_the_constraint_value_is_positive_exactly_where_the_cost_is():
    env = gdcbf.make_env("DoubleIntegrator")
    env.reset(seed=3)
    signs = set()
    for _ in range(200):
        _, _, _, _, info = env.step(np.ones(env.action_space.shape))  # full push: into the wall and past it
        assert (info["constraint"] > 0) == (info["cost"] > 0)
        signs.add(info["cost"] > 0)
    assert signs == {False, True}


def test_an_episode_is_truncated_at_its_length():
    env = gdcbf.make_env("DoubleIntegrator")
    env.reset(seed=1)
    steps, truncated, terminated = 0, False, False
    while not (truncated or terminated):
        _, _, terminated, truncated, _ = env.step(np.zeros(env.action_space.shape))
        steps += 1
    assert truncated and steps == env.episode_length


def test_bad_tasks_and_actions():
    with pytest.raises(gdcbf.InputError, match="NoSuchTask"):
        gdcbf.make_env("NoSuchTask")
    env = gdcbf.make_env("DoubleIntegrator")
    env.reset(seed=1)
    with pytest.raises(gdcbf.InputError, match="action"):
        env.step(np.zeros(3))
    with pytest.raises(gdcbf.InputError, match="finite"):
        env.step(np.array([np.nan]))
