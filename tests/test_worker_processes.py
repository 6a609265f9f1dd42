"""The registered ids in worker processes started by spawn or forkserver (forkserver is the
default start method on Linux from Python 3.14; spawn on macOS and Windows): a fresh
interpreter, in which nothing has imported mount_env, so its registry is Gymnasium's own."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import mount_env  # noqa: F401 - registers the ids in this process only

IDS = ["mount_env/HydroMount-v0", "mount_env/HydroMountOnOff-v0", "mount_env/HydroMountCycle-v0"]
CONTEXTS = ["spawn", "forkserver"]


def test_the_registered_entry_points_are_import_strings():
    """What makes a worker able to build the env from the spec alone: a string it can import
    (importing mount_env.envs.hydromount imports mount_env, which registers the ids there too)."""
    for env_id in IDS:
        spec = gym.spec(env_id)
        assert spec.entry_point == "mount_env.envs.hydromount:HydroMountEnv"
        assert spec.vector_entry_point == "mount_env.envs.vector:HydroMountVectorEnv"


@pytest.mark.parametrize("context", CONTEXTS)
def test_make_vec_async_works_under_spawn_and_forkserver(context):
    """gym.make_vec hands each worker the spec itself (a closure over it), and the worker's
    gym.make(spec) imports the entry point. Every id steps, the cycle one too (its info
    arrays keep one length from step to step, as Gymnasium's info stacking needs)."""
    for env_id in IDS:
        venv = gym.make_vec(env_id, 2, vectorization_mode="async", vector_kwargs={"context": context})
        try:
            obs, _ = venv.reset(seed=0)
            assert obs.shape == (2, venv.single_observation_space.shape[0]) and np.all(np.isfinite(obs))
            venv.action_space.seed(0)
            for _ in range(3):
                obs, r, term, trunc, _ = venv.step(venv.action_space.sample())
                assert np.all(np.isfinite(obs)) and np.all(np.isfinite(r)) and not (term.any() or trunc.any())
        finally:
            venv.close()


def _make_prefixed():
    return gym.make("mount_env:mount_env/HydroMount-v0")


def test_factories_that_make_by_id_need_the_module_prefix():
    """A factory that calls gym.make with the id string (a user's lambda, stable-baselines3's
    make_vec_env with SubprocVecEnv, whose default start method is forkserver) finds an empty
    registry in a fresh worker; the module-prefixed id makes gym.make import mount_env first
    (docs/environments.md). One worker each: the point is the fresh interpreter."""
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv

    asy = gym.vector.AsyncVectorEnv([_make_prefixed], context="spawn")
    try:
        obs, _ = asy.reset(seed=0)
        assert obs.shape == (1, 13)
    finally:
        asy.close()
    sub = make_vec_env("mount_env:mount_env/HydroMount-v0", n_envs=1, seed=0, vec_env_cls=SubprocVecEnv)
    try:
        assert sub.get_attr("spec")[0] is not None  # built in the worker (forkserver by default)
        sub.reset()
        obs, r, *_ = sub.step(np.zeros((1, 1), dtype=np.float32))
        assert obs.shape == (1, 13) and np.all(np.isfinite(r))
    finally:
        sub.close()
