"""quadcopter.envs.sb3.VecEnv (issue 32): the C++ vector env as Stable-Baselines3's VecEnv. It equals SB3's
own DummyVecEnv over single QuadcopterEnvs with the same seeds, step for step (observations, rewards,
dones, terminal observations, TimeLimit.truncated, the infos), passes SB3's VecEnv wrappers (VecMonitor,
VecNormalize, VecCheckNan) and a short PPO run. Skipped without stable-baselines3 (which needs torch):
``make test-sb3`` installs them and runs this file (CI does not: torch's Linux wheels pull 3-4 GB)."""
import importlib.util

import numpy as np
import pytest

pytestmark = pytest.mark.skipif(importlib.util.find_spec("stable_baselines3") is None,
                                reason="stable-baselines3 is not installed (make test-sb3 installs it with torch)")

ENV_ID = "quadcopter/Hover-v0"


def _pair(n, seed, **kw):
    import gymnasium as gym
    from stable_baselines3.common.vec_env import DummyVecEnv

    import quadcopter.envs as qe
    from quadcopter.envs.sb3 import VecEnv

    task = qe.Task(reference="hover", episode_seconds=0.4)  # 40 actions: time limits among the crashes
    ours = VecEnv(task=task, num_envs=n, seed=seed, **kw)
    ref = DummyVecEnv([lambda: gym.make(ENV_ID, task=task, **kw).unwrapped for _ in range(n)])
    ref.seed(seed)
    return ours, ref


@pytest.mark.parametrize("kw", [{}, {"action": "ctbr"}, {"randomization_kw": True}])
def test_equals_sb3_dummy_vec_env_of_single_envs(kw):
    """Random actions (crashes, so resets) and near-hover ones with a 40-action time limit (truncations):
    every output of every step equals DummyVecEnv's to the bit."""
    import quadcopter.envs as qe

    kw = dict(kw)
    if kw.pop("randomization_kw", False):
        kw["randomization"] = qe.Randomization(mass=0.1, inertia=0.1, motor=0.05, wind=0.5)
    n, seed = 6, 3
    ours, ref = _pair(n, seed, **kw)
    o1, o2 = ours.reset(), ref.reset()
    np.testing.assert_array_equal(o1, o2)
    rng = np.random.default_rng(0)
    # envs 0-2 random actions (crashes, so resets), envs 3-5 near hover (the time limit)
    ttw = ours.config.thrust_to_weight
    hover = (np.array([2.0 / ttw - 1.0, 0.0, 0.0, 0.0]) if kw.get("action") == "ctbr"
             else np.full(4, 2.0 / np.sqrt(ttw) - 1.0))
    ends = truncations = 0
    for step in range(300):
        a = rng.uniform(-1, 1, (n, 4)).astype(np.float32)
        a[3:] = (hover + 0.01 * a[3:]).astype(np.float32)
        r1, r2 = ours.step(a), ref.step(a)
        for k, (x1, x2) in enumerate(zip(r1[:3], r2[:3])):
            np.testing.assert_array_equal(x1, x2, err_msg=f"step {step}, output {k}")
        for i, (i1, i2) in enumerate(zip(r1[3], r2[3])):
            assert i1.keys() == i2.keys(), (step, i)
            for key in i1:
                np.testing.assert_array_equal(i1[key], i2[key], err_msg=f"step {step}, env {i}, {key}")
        ends += int(r1[2].sum())
        truncations += sum(info.get("TimeLimit.truncated", False) for info in r1[3])
    assert ends > n  # the comparison went through resets
    assert truncations >= 3  # and through time limits


def test_sb3_wrappers_and_a_short_ppo_run():
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecCheckNan, VecMonitor, VecNormalize

    from quadcopter.envs.sb3 import VecEnv

    venv = VecNormalize(VecMonitor(VecCheckNan(VecEnv(ENV_ID, num_envs=16, seed=0), raise_exception=True)))
    model = PPO("MlpPolicy", venv, n_steps=32, batch_size=128, n_epochs=2, seed=0, device="cpu", verbose=0)
    model.learn(total_timesteps=16 * 32 * 3)
    obs = venv.reset()
    action, _ = model.predict(obs, deterministic=True)
    assert action.shape == (16, 4) and np.all(np.abs(action) <= 1.0 + 1e-6)
    assert venv.get_attr("num_envs") == [16] * 16 or venv.num_envs == 16


def test_bad_arguments_raise():
    from quadcopter.envs.sb3 import VecEnv

    with pytest.raises(ValueError, match="num_envs"):
        VecEnv(ENV_ID, num_envs=0)
    with pytest.raises(ValueError, match="unknown env_id"):
        VecEnv("quadcopter/Nope-v0", num_envs=2)
    with pytest.raises(ValueError, match="one of env_id"):
        VecEnv(num_envs=2)
    venv = VecEnv(ENV_ID, num_envs=2, seed=0)
    venv.reset()
    with pytest.raises(ValueError, match="action"):
        venv.step(np.zeros((3, 4)))
    with pytest.raises(RuntimeError, match="step_async"):
        venv.step_wait()


def test_sb3_check_env_accepts_the_single_env():
    """SB3's own env checker on the env the adapter steps N of (one drone, the same task)."""
    import gymnasium as gym
    from stable_baselines3.common.env_checker import check_env

    import quadcopter.envs  # noqa: F401

    check_env(gym.make(ENV_ID).unwrapped, warn=True)
