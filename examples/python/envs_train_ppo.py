"""Train a hover policy for quadcopter/Hover-v0 with Stable-Baselines3 PPO (not run in CI).

    pip install stable-baselines3
    python examples/python/envs_train_ppo.py [--steps 1000000] [--envs 16]

SB3 steps its own VecEnv: here quadcopter.envs.sb3.VecEnv, the C++ vector env under SB3's interface (all
environments in one C++ call a step), in SB3's VecMonitor for the episode statistics.
Prints the mean return of the trained policy against the hover LQR's
(quadcopter.envs.policies.LqrPolicy) on the same seeds.
"""
import argparse
import sys

import gymnasium as gym
import numpy as np

import quadcopter.envs  # noqa: F401  (registers the environments)
from quadcopter.envs.policies import LqrPolicy


def evaluate(policy, episodes: int = 10, seed: int = 1000) -> float:
    env = gym.make("quadcopter/Hover-v0")
    total = 0.0
    for e in range(episodes):
        obs, _ = env.reset(seed=seed + e)
        done = False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(policy(obs))
            total += reward
            done = terminated or truncated
    return total / episodes


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=1_000_000)
    ap.add_argument("--envs", type=int, default=16)
    args = ap.parse_args()
    try:
        from stable_baselines3 import PPO
        from stable_baselines3.common.vec_env import VecMonitor

        from quadcopter.envs.sb3 import VecEnv
    except ImportError:
        print("stable-baselines3 is not installed: pip install stable-baselines3", file=sys.stderr)
        return 1
    venv = VecMonitor(VecEnv("quadcopter/Hover-v0", num_envs=args.envs, seed=0))
    model = PPO("MlpPolicy", venv, n_steps=512, batch_size=2048, gamma=0.99, verbose=1)
    model.learn(total_timesteps=args.steps)
    ppo = evaluate(lambda obs: model.predict(obs, deterministic=True)[0])
    lqr = evaluate(LqrPolicy(gym.make("quadcopter/Hover-v0")))
    print(f"mean return over 10 episodes: PPO {ppo:.1f}, hover LQR {lqr:.1f} (at most 500)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
