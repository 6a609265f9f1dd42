"""Speed of the environments, as ratios against baselines measured in this same run.

1. One env from ``gymnasium.make`` (default wrappers), pre-sampled actions: time per step
   against ``Pendulum-v1`` made and stepped the same way. Target: at most 1.2x.
2. The batched env at N = 1024 and N = 4096: env-steps per second, the two sizes measured in
   turn (target: at least 3 x 10^6 at 4096, and no slower per env at 4096 than at 1024), and
   its per-env throughput against
   ``SyncVectorEnv`` over single envs (target: at least 30x). Then the batched env against
   the package as it was at commit ``--base`` (default ``684a0c2``, when the 3 M target was
   set at 1.5-2 M measured; ``none`` skips it), taken from this repository with ``git
   archive`` and imported beside the current one: both stepped in turn in this process
   (alternating rounds of 20 steps, random actions, best round of each), so that both see
   one machine. The ratio does not cancel the day's load: the older code misses the caches
   more and loses more on a loaded machine (docs/environments.md, Speed). Without git or
   the default commit (a shallow clone), the comparison is skipped with a line saying so; a
   ``--base`` given that is no commit is refused. Both at N = 4096 over whole episodes too:
   ``reset()`` and the episode's 1000 steps (what training sees: a reset of every env each
   episode), current and base in turn; and ``reset()`` of all the envs, current and base in
   turn, at N = 4096 (default config) and N = 1024 (``randomize="sigma"``; the joint observer).
3. stable-baselines3 PPO on the batched env through the SB3 adapter: training fps, beside
   PPO on Pendulum-v1 (DummyVecEnv) with the same settings.
4. The joint observer (``observer="joint"``: the joint EKF per env, 9 states) against the
   states observer (precomputed gains), measured in turn in this run (short blocks, best
   of 100 rounds, so that both see the same load): per step of the single env and per
   env-step of the batched env at N = 1024 on one thread (the compiled work per env, which
   the observer changes; all cores divide it alike), printed as ratios (no target).
5. ``render_mode="rgb_array"``: frames per second of ``render()``, a frame per step with the
   frame's 0.2 s window full (run-up scenario, best of three), against the env's step in the
   same run, with and without the render mode (which records the trace each step); and the
   batched env's ``render()`` at N = 16, per frame. Target: at least 30 frames/s.

    python benchmarks/bench_envs.py [--quick] [--observers] [--render] [--base COMMIT|none] [--against-base]
    (--observers: part 4 only; --render: part 5 only; --against-base: part 2's comparison only)
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

import gymnasium as gym
import numba
import numpy as np

import mount_env  # noqa: F401  (registers the ids)

ENV = "mount_env/HydroMount-v0"
ROOT = Path(__file__).resolve().parents[1]
#: The code when the batched env's 3 M env-steps/s target was set (it measured 1.5-2 M then).
DEFAULT_BASE = "684a0c2"


def per_step(env_id: str, n: int, **kwargs) -> float:
    env = gym.make(env_id, **kwargs)
    env.reset(seed=0)
    env.action_space.seed(0)
    actions = [env.action_space.sample() for _ in range(n)]
    for a in actions[:200]:  # warm-up (compiled kernels, caches)
        if any(env.step(a)[2:4]):
            env.reset()
    best = np.inf
    for _ in range(3):
        env.reset(seed=0)
        t0 = time.perf_counter()
        for a in actions:
            _, _, term, trunc, _ = env.step(a)
            if term or trunc:
                env.reset()
        best = min(best, time.perf_counter() - t0)
    return best / n


def vector_rate(venv, n_steps: int) -> float:
    venv.reset(seed=0)
    venv.action_space.seed(0)
    acts = [venv.action_space.sample() for _ in range(min(n_steps, 50))]
    for a in acts[:5]:
        venv.step(a)
    best = np.inf  # best of three: the machine is shared, the fastest run is the code's
    for _ in range(3):
        t0 = time.perf_counter()
        for k in range(n_steps):
            venv.step(acts[k % len(acts)])
        best = min(best, time.perf_counter() - t0)
    return n_steps * venv.num_envs / best


def batched_rates(quick: bool) -> tuple[dict, dict]:
    """Env-steps/s of the batched env at N = 1024 and 4096 (random actions), the two measured
    in turn (rounds of about equal time, 4x the steps at 1024; best round of each), so that
    their ratio sees one machine; and the two envs."""
    venvs = {N: gym.make_vec(ENV, num_envs=N, vectorization_mode="vector_entry_point") for N in (1024, 4096)}
    runs = {}
    for N, venv in venvs.items():
        venv.reset(seed=0)
        venv.action_space.seed(0)
        acts = [venv.action_space.sample() for _ in range(20)]
        for a in acts[:5]:
            venv.step(a)
        steps = 20 * 4096 // N

        def run(venv=venv, acts=acts, steps=steps) -> float:
            t0 = time.perf_counter()
            for k in range(steps):
                venv.step(acts[k % len(acts)])
            return (time.perf_counter() - t0) / (steps * venv.num_envs)

        runs[N] = run
    best = _alternating_best(runs, 5 if quick else 25)
    return {N: 1.0 / t for N, t in best.items()}, venvs


def step_breakdown(venv, n_steps: int) -> tuple[float, float, float]:
    """Wall seconds per step of the batched env (random actions, best of five rounds of
    ``n_steps``): the whole step, its compiled kernel (``MountBatch.step``) and its ``info``
    (``_info``), timed by wrapping the two on this instance."""
    raw = venv.unwrapped
    core, spent = raw.core, {"kernel": 0.0, "info": 0.0}

    def timed(name, fn):
        def call(*args, **kwargs):
            t0 = time.perf_counter()
            result = fn(*args, **kwargs)
            spent[name] += time.perf_counter() - t0
            return result
        return call

    core.step, raw._info = timed("kernel", core.step), timed("info", raw._info)
    venv.reset(seed=0)
    venv.action_space.seed(0)
    acts = [venv.action_space.sample() for _ in range(50)]
    for a in acts[:5]:
        venv.step(a)
    best = (np.inf, 0.0, 0.0)
    for _ in range(5):
        spent.update(kernel=0.0, info=0.0)
        t0 = time.perf_counter()
        for k in range(n_steps):
            venv.step(acts[k % len(acts)])
        total = time.perf_counter() - t0
        if total < best[0]:
            best = (total, spent["kernel"], spent["info"])
    return tuple(v / n_steps for v in best)


#: The batch sizes and configs whose reset() part 2 compares with --base: the default, domain
#: randomisation (a mount per episode, so a matrix exponential each), the joint observer
#: (whose pre-roll runs the joint EKF).
RESET_CASES = ((4096, {}), (1024, {"randomize": "sigma"}), (1024, {"observer": "joint"}))


def _reset_time(env) -> float:
    t0 = time.perf_counter()
    env.reset(seed=1)
    return time.perf_counter() - t0


def episode_time(env, acts: list, seed: int) -> float:
    """Wall seconds of one whole episode of the batched ``env``: its ``reset`` and every step
    of it (the default config's 1000, random actions ``acts`` in turn)."""
    t0 = time.perf_counter()
    env.reset(seed=seed)
    for k in range(env.unwrapped.core.n_ctrl):
        env.step(acts[k % len(acts)])
    return time.perf_counter() - t0


def episode_rates(envs: dict, N: int, rounds: int) -> dict:
    """Env-steps per second over whole episodes, resets included (:func:`episode_time`), of
    each of ``envs`` (name -> a batched env of ``N``), measured in turn, best round of each."""
    rng = np.random.default_rng(0)
    acts = [rng.uniform(-1.0, 1.0, (N, 1)).astype(np.float32) for _ in range(20)]
    for env in envs.values():  # compiled and warm
        env.reset(seed=0)
        for a in acts[:5]:
            env.step(a)
    runs = {name: (lambda env=env: episode_time(env, acts, 1)) for name, env in envs.items()}
    n_ctrl = next(iter(envs.values())).unwrapped.core.n_ctrl
    return {name: N * n_ctrl / t for name, t in _alternating_best(runs, rounds).items()}


def _is_commit(name: str) -> bool:
    """Whether ``name`` is a commit of the repository this script lies in."""
    try:
        done = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--verify", "--quiet", f"{name}^{{commit}}"],
                              capture_output=True, check=False)
    except OSError:
        return False
    return done.returncode == 0 and not name.startswith("-")


def against_base(commit: str, quick: bool) -> None:
    """Part 2's comparison: the batched env now against the package at ``commit``, in turn."""
    import importlib
    import shutil
    import tempfile

    from bench_kernel import load_base

    from mount_env.envs.vector import HydroMountVectorEnv

    folder = Path(tempfile.mkdtemp(prefix="bench_envs_"))
    try:
        if load_base(commit, folder) is None:
            return
        base = importlib.import_module("mount_env_base.envs.vector").HydroMountVectorEnv
        rng = np.random.default_rng(0)
        rounds = 5 if quick else 15
        for N in (1024, 4096):
            envs = {"current": HydroMountVectorEnv(num_envs=N), "base": base(num_envs=N)}
            acts = [rng.uniform(-1.0, 1.0, (N, 1)).astype(np.float32) for _ in range(20)]
            for env in envs.values():
                env.reset(seed=0)
                for a in acts:  # compiled, warm, valves moving
                    env.step(a)

            def run(env, acts=acts) -> float:
                t0 = time.perf_counter()
                for a in acts:
                    env.step(a)
                return (time.perf_counter() - t0) / len(acts)

            best = _alternating_best({name: lambda env=env: run(env) for name, env in envs.items()}, rounds)
            print(f"   against {commit}, in turn, N = {N}: {N / best['current']:,.0f} env-steps/s, base "
                  f"{N / best['base']:,.0f}: ratio {best['base'] / best['current']:.2f}x", flush=True)
            if N == 4096:  # and over whole episodes, each with its reset
                ep = episode_rates(envs, N, 1 if quick else 2)
                print(f"   against {commit}, in turn, N = {N}, whole episodes (reset and 1000 steps): "
                      f"{ep['current']:,.0f} env-steps/s, base {ep['base']:,.0f}: ratio "
                      f"{ep['current'] / ep['base']:.2f}x", flush=True)
            for env in envs.values():
                env.close()
        for N, cfg in RESET_CASES:  # a reset() of every env, as an episode's start costs it
            envs = {"current": HydroMountVectorEnv(num_envs=N, **cfg), "base": base(num_envs=N, **cfg)}
            for env in envs.values():
                env.reset(seed=0)
            best = _alternating_best({name: lambda env=env: _reset_time(env) for name, env in envs.items()},
                                     1 if quick else 3)
            label = "".join(f", {k}={v!r}" for k, v in cfg.items())
            print(f"   against {commit}, in turn, reset() of N = {N} envs{label}: "
                  f"{best['current']:.2f} s ({best['current'] / N * 1e6:.0f} us an env), base {best['base']:.2f} s: "
                  f"ratio {best['base'] / best['current']:.2f}x", flush=True)
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def ppo_fps(venv, steps: int) -> float:
    from stable_baselines3 import PPO
    from stable_baselines3.common.logger import Logger

    n_steps = max(8, 2048 // venv.num_envs)
    model = PPO("MlpPolicy", venv, n_steps=n_steps, batch_size=256, n_epochs=4, seed=0, device="cpu")
    model.set_logger(Logger(folder=None, output_formats=[]))  # (SB3's default makes a /tmp/SB3-<date> folder)
    model.learn(steps // 4)  # warm-up
    t0 = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    return steps / (time.perf_counter() - t0)


def _alternating_best(runs: dict, blocks: int) -> dict:
    """Best time of each of ``runs`` (name -> a function timing one block) over ``blocks``
    rounds that run them in turn: on a shared machine both see the same load."""
    best = dict.fromkeys(runs, np.inf)
    for _ in range(blocks):
        for name, run in runs.items():
            best[name] = min(best[name], run())
    return best


def _single_block(observer: str, n: int):
    env = gym.make(ENV, observer=observer)
    env.reset(seed=0)
    env.action_space.seed(0)
    actions = [env.action_space.sample() for _ in range(n)]

    def run() -> float:
        t0 = time.perf_counter()
        for a in actions:
            _, _, term, trunc, _ = env.step(a)
            if term or trunc:
                env.reset()
        return (time.perf_counter() - t0) / n

    run()  # warm-up
    return run


def _batched_block(observer: str, N: int, n: int):
    venv = gym.make_vec(ENV, num_envs=N, vectorization_mode="vector_entry_point", observer=observer)
    venv.reset(seed=0)
    venv.action_space.seed(0)
    actions = [venv.action_space.sample() for _ in range(n)]

    def run() -> float:
        threads = numba.get_num_threads()
        numba.set_num_threads(1)  # one core: what a loaded machine can give undisturbed
        try:
            t0 = time.perf_counter()
            for a in actions:
                venv.step(a)
            return (time.perf_counter() - t0) / (n * N)
        finally:
            numba.set_num_threads(threads)

    run()
    return run


def observer_cost(quick: bool) -> None:
    """Part 4: the joint observer's step time against the states observer's, same run,
    the two measured in turn (best of the rounds)."""
    # short blocks, many rounds: on a loaded machine the best of them is a block that ran
    # undisturbed (about 1 ms each)
    blocks = 20 if quick else 100
    single = _alternating_best({o: _single_block(o, 100) for o in ("states", "joint")}, blocks)
    batched = _alternating_best({o: _batched_block(o, 1024, 2) for o in ("states", "joint")}, blocks)
    print(f"4. observer 'joint' / 'states': single env {single['joint'] * 1e6:.1f} / {single['states'] * 1e6:.1f} us "
          f"per step, ratio {single['joint'] / single['states']:.2f}; batched N = 1024, one thread, "
          f"{batched['joint'] * 1e9:.0f} / {batched['states'] * 1e9:.0f} ns per env-step, "
          f"ratio {batched['joint'] / batched['states']:.2f}")


def _frame_time(env, actions: list, warm: int) -> float:
    """Best over three rounds of the mean time of ``render()`` after each step, from the
    step ``warm`` on (the frame's window full)."""
    best = np.inf
    for _ in range(3):
        env.reset(seed=0)
        for a in actions[:warm]:
            env.step(a)
        spent = 0.0
        for a in actions[warm:]:
            env.step(a)
            t0 = time.perf_counter()
            env.render()
            spent += time.perf_counter() - t0
        best = min(best, spent / (len(actions) - warm))
    return best


def render_cost(quick: bool) -> None:
    """Part 5: rgb_array frames per second against the env's step, same run."""
    n = 300 if quick else 1000
    warm = 250  # 0.25 s at 1 kHz: the 0.2 s window full
    scenario = "runup"  # 3 s: warm-up and timed steps in one episode
    t_step = per_step(ENV, n, scenario=scenario)
    t_rec = per_step(ENV, n, scenario=scenario, render_mode="rgb_array")
    env = gym.make(ENV, scenario=scenario, render_mode="rgb_array")
    env.action_space.seed(0)
    actions = [env.action_space.sample() for _ in range(warm + n)]
    t_frame = _frame_time(env, actions, warm)
    n_vec = 16
    venv = gym.make_vec(ENV, num_envs=n_vec, vectorization_mode="vector_entry_point", scenario=scenario,
                        render_mode="rgb_array")
    venv.action_space.seed(0)
    vec_actions = [venv.action_space.sample() for _ in range(warm + n // 10)]
    t_vec = _frame_time(venv, vec_actions, warm) / n_vec
    print(f"5. rgb_array render(), a frame per step, window full: {1 / t_frame:,.0f} frames/s "
          f"({t_frame * 1e3:.2f} ms a frame, {t_frame / t_step:.0f}x the env's step of {t_step * 1e6:.1f} us; "
          f"{t_rec * 1e6:.1f} us a step recording the trace) (target >= 30 frames/s); "
          f"batched env N = {n_vec}: {1 / t_vec:,.0f} frames/s")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--observers", action="store_true", help="only part 4, the observers' cost")
    ap.add_argument("--render", action="store_true", help="only part 5, rgb_array rendering's frames/s")
    ap.add_argument("--base", default=None,
                    help=f"commit whose batched env part 2 compares with, in turn (default {DEFAULT_BASE} where this "
                         "repository has it; 'none': no comparison)")
    ap.add_argument("--against-base", action="store_true", help="only part 2's comparison with --base")
    args = ap.parse_args()
    if args.base is None:  # the default: compared with where the repository has it
        args.base = DEFAULT_BASE if _is_commit(DEFAULT_BASE) else "none"
        if args.base == "none" and not (args.observers or args.render):
            print(f"(no comparison with {DEFAULT_BASE}: not in this repository, e.g. a shallow clone)")
    elif args.base != "none" and not _is_commit(args.base):
        print(f"bench_envs.py: argument --base: {args.base!r} is not a commit of this repository; expected a "
              "commit, or 'none'", file=sys.stderr)
        raise SystemExit(2)
    if args.against_base:
        if args.base != "none":
            against_base(args.base, args.quick)
        return
    if args.observers or args.render:
        if args.observers:
            observer_cost(args.quick)
        if args.render:
            render_cost(args.quick)
        return
    n = 2000 if args.quick else 10000

    t_mount, t_pend = per_step(ENV, n), per_step("Pendulum-v1", n)
    print("1. single env via gymnasium.make, per step")
    print(f"   {ENV}: {t_mount * 1e6:.1f} us   Pendulum-v1: {t_pend * 1e6:.1f} us   "
          f"ratio {t_mount / t_pend:.2f} (target <= 1.2)")

    rates, batched = batched_rates(args.quick)
    whole, kernel, info = step_breakdown(batched[4096], 20 if args.quick else 100)
    episodes = episode_rates({"current": batched[4096]}, 4096, 2 if args.quick else 3)["current"]
    for venv in batched.values():
        venv.close()
    n_sync = 16
    sync = gym.make_vec(ENV, num_envs=n_sync, vectorization_mode="sync")
    rate_s = vector_rate(sync, 100 if args.quick else 400)
    print(f"2. batched env: N = 1024 {rates[1024]:,.0f} env-steps/s, N = 4096 {rates[4096]:,.0f} env-steps/s "
          f"(target >= 3,000,000); 4096 / 1024 per env {rates[4096] / rates[1024]:.2f} (target >= 1)")
    print(f"   a step at N = 4096: {whole * 1e3:.2f} ms, the kernel {kernel * 1e3:.2f} ms, info {info * 1e3:.2f} ms, "
          f"the rest {(whole - kernel - info) * 1e3:.2f} ms (the kernel, with its output arrays' allocation, alone: "
          f"{4096 / kernel:,.0f} env-steps/s)")
    print(f"   whole episodes at N = 4096 (reset() and its 1000 steps, best of {2 if args.quick else 3}): "
          f"{episodes:,.0f} env-steps/s (a reset of all 4096 envs is part of it)")
    print(f"   SyncVectorEnv over {n_sync} single envs: {rate_s:,.0f} env-steps/s; "
          f"per-env ratio {rates[1024] / rate_s:.0f}x at N = 1024 (target >= 30)")
    if args.base != "none":
        against_base(args.base, args.quick)

    from stable_baselines3.common.env_util import make_vec_env

    from mount_env.envs.sb3 import make_sb3_vec_env

    steps = 20_000 if args.quick else 100_000
    fps_mount = ppo_fps(make_sb3_vec_env(ENV, n_envs=64, seed=0), steps)
    fps_pend = ppo_fps(make_vec_env("Pendulum-v1", n_envs=64, seed=0), steps)
    print(f"3. PPO training fps (64 envs, n_steps 32): {ENV} batched {fps_mount:,.0f}   "
          f"Pendulum-v1 DummyVecEnv {fps_pend:,.0f}")
    observer_cost(args.quick)
    render_cost(args.quick)


if __name__ == "__main__":
    main()
