"""The hover LQR as the policy of quadcopter/Hover-v0: one environment, then 64 at once.

    python examples/python/envs_lqr_policy.py

Run by tests/python/test_envs.py (``main`` returns the figures it prints and the test checks them).
"""
import gymnasium as gym
import numpy as np

import quadcopter.envs  # noqa: F401  (registers the environments)
from quadcopter.envs.policies import LqrPolicy


def main(num_envs: int = 64, seed: int = 0) -> dict:
    # One environment, one episode.
    env = gym.make("quadcopter/Hover-v0")
    policy = LqrPolicy(env)
    obs, _ = env.reset(seed=seed)
    episode_return, done = 0.0, False
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        episode_return += reward
        done = terminated or truncated
    single_terminated = terminated
    print(f"single env: return {episode_return:.1f} over 500 actions, final position error "
          f"{100 * info['position_error']:.2f} cm, {'terminated' if terminated else 'time limit'}")

    # num_envs environments with randomised mass, inertia, motors and wind, one C++ call a step.
    envs = gym.make_vec("quadcopter/Hover-v0", num_envs=num_envs, vectorization_mode="vector_entry_point",
                        randomization=quadcopter.envs.Randomization(mass=0.1, inertia=0.1, motor=0.05, wind=0.5))
    obs, _ = envs.reset(seed=seed)
    returns = np.zeros(num_envs)
    terminations = 0
    for _ in range(500):  # exactly one episode each: every env truncates at the 500th action
        obs, reward, terminated, truncated, info = envs.step(policy(obs))
        returns += reward
        terminations += int(terminated.sum())
    print(f"{num_envs} randomised envs: mean return {returns.mean():.1f} (min {returns.min():.1f}), "
          f"{terminations} terminated, final mean position error {100 * info['position_error'].mean():.2f} cm")
    return {"single_return": episode_return, "single_terminated": single_terminated, "returns": returns,
            "terminations": terminations, "final_errors": info["position_error"]}


if __name__ == "__main__":
    main()
