"""The environments' threads are a pool kept between calls (include/quadcopter/batch/parallel.hpp:
WorkerPool): results equal the single-thread ones, and a forked child, whose copy of the pool has no
threads, starts its own instead of waiting forever on the parent's."""
import multiprocessing as mp
import sys

import numpy as np
import pytest

import quadcopter.envs as qe

pytest.importorskip("gymnasium")


def _stepped(n, steps, seed=2):
    envs = qe.QuadcopterVectorEnv(n, reference="random")
    envs.reset(seed=seed)
    envs.action_space.seed(seed)
    return np.stack([envs.step(envs.action_space.sample())[0] for _ in range(steps)])


def _child(queue):
    queue.put(_stepped(512, 20))


def test_pooled_steps_equal_across_calls_and_sizes():
    # 512 envs x 10 physics steps: above the one-thread threshold, so the pool's workers take part
    first, again = _stepped(512, 20), _stepped(512, 20)
    np.testing.assert_array_equal(first, again)
    small = _stepped(8, 20)  # below it: the calling thread alone
    np.testing.assert_array_equal(small, _stepped(8, 20))


@pytest.mark.skipif(sys.platform != "linux", reason="fork start method")
def test_a_forked_child_steps_with_its_own_pool():
    parent = _stepped(512, 20)  # the parent's pool is running
    ctx = mp.get_context("fork")
    queue = ctx.Queue()
    proc = ctx.Process(target=_child, args=(queue,))
    proc.start()
    try:
        child = queue.get(timeout=60)  # a child waiting on the parent's threads would never answer
    finally:
        proc.join(timeout=10)
        if proc.is_alive():
            proc.kill()
    np.testing.assert_array_equal(child, parent)
