"""Offline safe RL from a DSRL-style dict: collect data from a built-in task (or build the dict from
your own numpy arrays: observations, next_observations, actions, rewards, costs, terminals, timeouts),
train a barrier and a reward critic, and roll the policy out in the task as a Gymnasium environment.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/train_from_dict.py [STEPS]
"""

import sys

import numpy as np

import gdcbf

steps = int(sys.argv[1]) if len(sys.argv) > 1 else 20000
data = gdcbf.collect("DoubleIntegrator", episodes=100, seed=1)
print(f"{len(data['rewards'])} transitions, {int(np.sum(data['costs'] > 0))} with cost")

run = gdcbf.train(data, "runs/python-di", method="gdcbf-smooth", steps=steps, hidden=[64, 64], tau_h=0.05,
                  normalize_observations=True, progress=lambda step, total: print(f"  step {step}/{total}"),
                  progress_every=5.0)

env = gdcbf.make_env("DoubleIntegrator")
for seed in (1, 2, 3):
    obs, _ = env.reset(seed=seed)
    episode_return, episode_cost, done = 0.0, 0.0, False
    while not done:
        action = run.act(obs, seed=seed)
        obs, reward, terminated, truncated, info = env.step(action)
        episode_return += reward
        episode_cost += info["cost"]
        done = terminated or truncated
    print(f"episode {seed}: return {episode_return:.1f}, cost {episode_cost:.0f} (limit {env.cost_limit})")

# The learnt barrier on the data: the share of dataset pairs it calls safe, and how they cost.
q_h = run.q_h(data["observations"], data["actions"])
print(f"Q_h <= 0 on {np.mean(q_h <= 0):.1%} of pairs; of those, {np.mean(data['costs'][q_h <= 0] > 0):.2%} cost")
