"""A training study: one algorithm trained on several seeds, each seed's policy scored on the
benchmark suite, and the spread over seeds summarised.

``mount-env train --seeds 0-4 --out DIR`` calls :func:`run_study`, which

1. trains every seed into ``DIR/seed-<s>/`` (a run folder, :mod:`agents.rl.run_folder`) with
   :func:`agents.rl.training.train`, in worker processes with one torch thread each (local
   ``spawn`` processes, ``workers`` seeds at a time, or one Ray task per seed on
   ``num_cpus=1``), so that a seed trains to the same policy wherever it runs;
2. scores each seed's saved (best) policy as the benchmark scores controllers
   (:func:`agents.benchmark.run_benchmark` on the suite, ``eval_seeds`` episodes per
   scenario, on ``plant``), beside FxLMS (the reference the project's targets are stated
   against) and the oracle (the suite score is a share of its dB) on the same episodes;
3. writes ``DIR/summary.json`` and ``DIR/summary.md`` (:func:`summary_markdown`).

A seed's **suite score** is :mod:`agents.suite`'s: its dB on each scenario's metric as a
percentage of the oracle's on the same episode, averaged over the episodes of a scenario, then
over the scenarios. Over the seeds (:func:`over_seeds`) the summary gives the median, the
interquartile mean (IQM, the mean of the middle half: ``scipy.stats.trim_mean(x, 0.25)``, as
rliable's ``aggregate_iqm`` computes it), the mean, min and max, and 95 % percentile-bootstrap
intervals of the IQM and of the mean, the seeds resampled with replacement (2,000 resamples,
a fixed random state: the same scores give the same interval; :func:`agents.suite.interval`'s
settings). With a handful of seeds the intervals are wide, and honest about it.

The study's output appears whole or not at all: the seeds train into a hidden staging folder
inside ``DIR``, which is moved into place with the summary files (staged together,
:func:`mount_env.files.outputs_together`) only once every seed is trained and scored; a failed
or interrupted study removes what it wrote. A seed folder already in ``DIR`` that is not empty
is refused before anything runs.

With a Ray cluster (``ray_address``) the seed folders are written where the tasks run: on a
cluster of several machines ``DIR`` must be on a file system they all share. Training
progress lines come back from local worker processes; Ray tasks train quietly (their start
and end are reported).
"""

from __future__ import annotations

import contextlib
import json
import multiprocessing as mp
import os
import queue
import re
import shlex
import shutil
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from mount_env.errors import ConfigError, MountEnvError
from mount_env.files import outputs_together, refuse_unwritable, write_text_atomic
from mount_env.params import load_yaml_mapping
from mount_env.scenarios import DEFAULT_SUITE, scenario_names

from ..ray_cluster import ray_session
from .threads import one_thread

__all__ = [
    "REFERENCE", "SEEDS_MAX", "SEED_LIMIT", "SUMMARY_JSON", "SUMMARY_MD", "check_study", "iqm",
    "over_seeds", "parse_seeds", "run_study", "seed_folder", "summary_markdown",
]

#: the most seeds a study trains
SEEDS_MAX = 100
#: seeds are below this (NumPy's and SB3's seeding take 32-bit seeds)
SEED_LIMIT = 2**32
#: seconds a connection to a Ray cluster (``ray_address`` other than ``"local"``) may take in all
#: the classical controller every seed is compared with, on the same episodes
REFERENCE = "fxlms"
SUMMARY_JSON, SUMMARY_MD = "summary.json", "summary.md"
#: the bootstrap's resamples (as agents.suite's)
N_RESAMPLES = 2000

_SEEDS_EXPECTED = (f"expected seeds such as 0-4, 3, 0,2,5 or 0-2,7 (whole numbers from 0 to 2**32 - 1, "
                   f"none twice, at most {SEEDS_MAX})")
_PART = re.compile(r"(\d+)(?:\s*-\s*(\d+))?", re.ASCII)
_TRAIN_OWN = ("seed", "out_dir", "progress")  # set by run_study per seed, not through train_kwargs


# ------------------------------------------------------------------------- seeds


def parse_seeds(text: str) -> list[int]:
    """The seeds of a ``--seeds`` text: ``"0-4"`` (inclusive), ``"3"``, ``"0,2,5"``, ``"0-2,7"``.

    Raises:
        ConfigError: one line naming ``--seeds``: nothing given, an item that is neither a
            seed nor a range, a range that runs backwards, a negative seed, a seed of
            :data:`SEED_LIMIT` or more, a seed given twice, more than :data:`SEEDS_MAX` seeds.
    """

    def refuse(why: str) -> ConfigError:
        return ConfigError(f"--seeds: got {text!r}: {why}; {_SEEDS_EXPECTED}")

    if not isinstance(text, str) or not text.strip():
        raise refuse("no seed")
    seeds: list[int] = []
    for part in (p.strip() for p in text.split(",")):
        m = _PART.fullmatch(part)
        if m is None:
            raise refuse("a negative seed" if re.fullmatch(r"-\s*\d+", part) else f"{part!r} is not a seed nor a range")
        if any(g is not None and len(g) > 10 for g in m.groups()):
            raise refuse(f"{part!r} reaches past 2**32 - 1")
        low = int(m.group(1))
        high = low if m.group(2) is None else int(m.group(2))
        if high < low:
            raise refuse(f"the range {part!r} runs backwards")
        if high >= SEED_LIMIT:
            raise refuse(f"{part!r} reaches past 2**32 - 1")
        if len(seeds) + high - low + 1 > SEEDS_MAX:  # before a range of a billion is made
            raise refuse(f"more than {SEEDS_MAX} seeds")
        seeds.extend(range(low, high + 1))
    return _check_seeds(seeds, text)


def _check_seeds(seeds: Sequence[int], given: object) -> list[int]:
    """``seeds`` as a list of distinct ints in range (a ConfigError naming ``--seeds`` if not)."""
    out = []
    for s in seeds:
        if isinstance(s, bool) or not isinstance(s, int | np.integer) or not 0 <= s < SEED_LIMIT:
            raise ConfigError(f"--seeds: got {given!r}: {s!r} is not a seed; {_SEEDS_EXPECTED}")
        out.append(int(s))
    if not out:
        raise ConfigError(f"--seeds: got {given!r}: no seed; {_SEEDS_EXPECTED}")
    if len(out) > SEEDS_MAX:
        raise ConfigError(f"--seeds: got {given!r}: more than {SEEDS_MAX} seeds; {_SEEDS_EXPECTED}")
    twice = sorted({s for s in out if out.count(s) > 1})
    if twice:
        raise ConfigError(f"--seeds: got {given!r}: seed {twice[0]} twice; {_SEEDS_EXPECTED}")
    return out


def seed_folder(out_dir: str | os.PathLike, seed: int) -> Path:
    """Where a study in ``out_dir`` keeps the run folder of ``seed``: ``out_dir/seed-<seed>``."""
    return Path(out_dir) / f"seed-{seed}"


# ------------------------------------------------------------------------- statistics


def iqm(values: Sequence[float]) -> float:
    """The interquartile mean: the mean of the middle half (``scipy.stats.trim_mean(x, 0.25)``,
    which cuts ``int(0.25 n)`` values at each end; rliable's ``aggregate_iqm``)."""
    return float(stats.trim_mean(np.asarray(values, dtype=float), 0.25))


def _interval(v: np.ndarray, statistic: Callable[..., Any]) -> list[float | None]:
    """95 % percentile-bootstrap interval of ``statistic`` over ``v`` (fixed random state);
    ``[None, None]`` with fewer than two values, the value itself when all are equal."""
    if v.size < 2:
        return [None, None]
    if np.ptp(v) == 0:
        return [float(v[0]), float(v[0])]
    res = stats.bootstrap((v,), statistic, n_resamples=N_RESAMPLES, confidence_level=0.95, method="percentile",
                          vectorized=True, random_state=np.random.default_rng(0))
    return [float(res.confidence_interval.low), float(res.confidence_interval.high)]


def _trimmed(x: np.ndarray, axis: int = -1) -> np.ndarray:
    return stats.trim_mean(x, 0.25, axis=axis)


def _mean(x: np.ndarray, axis: int = -1) -> np.ndarray:
    return np.mean(x, axis=axis)


def over_seeds(values: Sequence[float | None]) -> dict[str, Any]:
    """``{"n", "median", "iqm", "mean", "min", "max", "iqm_ci", "mean_ci"}`` of the per-seed
    ``values`` (``None`` entries, seeds without a score, are left out; see the module
    docstring). Without any value every statistic is ``None``."""
    v = np.asarray([x for x in values if x is not None], dtype=float)
    if v.size == 0:
        return {"n": 0, **dict.fromkeys(("median", "iqm", "mean", "min", "max")),
                "iqm_ci": [None, None], "mean_ci": [None, None]}
    return {
        "n": int(v.size), "median": float(np.median(v)), "iqm": iqm(v), "mean": float(v.mean()),
        "min": float(v.min()), "max": float(v.max()),
        "iqm_ci": _interval(v, _trimmed), "mean_ci": _interval(v, _mean),
    }


# ------------------------------------------------------------------------- the study


def run_study(
    algo: str,
    env_id: str,
    seeds: Sequence[int],
    out_dir: str | os.PathLike,
    *,
    workers: int = 1,
    ray_address: str | None = None,
    eval_seeds: int = 3,
    plant: str = "model",
    progress: Callable[[str], None] | None = None,
    scenarios: Sequence[str] | None = None,
    command: str | None = None,
    resume: bool = False,
    **train_kwargs: Any,
) -> dict[str, Any]:
    """Train ``algo`` on ``env_id`` once per seed, score every seed, write the summary; returns it.

    ============== ====================================================================
    argument       meaning
    ============== ====================================================================
    seeds          the training seeds (:func:`parse_seeds` reads ``--seeds``)
    out_dir        the study folder: ``seed-<s>/`` per seed, ``summary.json``, ``summary.md``
    workers        local training processes at a time (and the scoring's workers)
    ray_address    train and score as tasks on this Ray cluster instead (``"local"``:
                   start one here); connecting gives up after :data:`agents.ray_cluster.RAY_CONNECT_TIMEOUT`
    eval_seeds     episodes per scenario each policy is scored on (seeds 0, 1, ...)
    plant          the benchmark's ``--plant`` spec the policies are scored on
    progress       called with each line of progress (``None``: quiet)
    scenarios      the scenarios scored (default :data:`~mount_env.scenarios.DEFAULT_SUITE`)
    command        the command recorded in the summary (default: this process's, if it
                   is ``mount-env``)
    resume         keep the seeds whose folder in ``out_dir`` already holds a complete run
                   of ``algo`` on ``env_id`` (an interrupted study goes on; they are scored,
                   not trained again); a seed folder holding anything else is refused
    train_kwargs   passed to :func:`~agents.rl.training.train` for every seed as they are
                   (``timesteps``, ``scenario``, ``n_envs``, ``overrides``, ...); not
                   ``seed``, ``out_dir`` nor ``progress``
    ============== ====================================================================

    Every input is checked before anything runs (ConfigErrors naming the option); the output
    appears whole or not at all (see the module docstring).
    """
    say = progress or _quiet
    seeds = _check_seeds(list(seeds), seeds)
    clash = [k for k in _TRAIN_OWN if k in train_kwargs]
    if clash:
        raise TypeError(f"run_study: {', '.join(clash)} is set per seed, not through train_kwargs")
    scenarios = list(DEFAULT_SUITE if scenarios is None else scenarios)
    plants = _check_inputs(workers, eval_seeds, plant, scenarios)
    out = Path(out_dir)
    kept = _check_out(out, seeds, resume, algo, env_id)
    t0 = time.perf_counter()
    jobs = [{"algo": algo, "env_id": env_id, "seed": s, "train_kwargs": train_kwargs, "argv": list(sys.argv)}
            for s in seeds if s not in kept]
    with ray_session(ray_address, say), _staging(out) as stage:
        for job in jobs:
            job["folder"] = str(seed_folder(stage, job["seed"]))

        lock = threading.Lock()  # the workers' lines come from a thread of their own

        def tell(line: str) -> None:  # the folders by the names they will have
            with lock:
                say(line.replace(str(stage), str(out)))

        where = f"Ray ({ray_address})" if ray_address is not None else f"{min(workers, len(seeds))} process(es)"
        if kept:
            say(f"keeping the runs of seed(s) {_seed_text(kept)} in {out} (--resume)")
        if jobs:
            say(f"training {algo} on {env_id}, seeds {_seed_text([j['seed'] for j in jobs])}, into {out} on {where}")
        trained = _train_ray(jobs, tell) if ray_address is not None else _train_local(jobs, workers, tell)
        trained.update({s: {"seed": s, "wall_time_s": None} for s in kept})
        folders = {s: seed_folder(out if s in kept else stage, s) for s in seeds}
        t_scoring = time.perf_counter()
        rows = _score(folders, scenarios, eval_seeds, plants, workers, ray_address, tell)
        record = {
            "command": _command() if command is None else command, "algo": algo, "env_id": env_id,
            "seeds": seeds, "train_kwargs": train_kwargs, "plant": plant, "eval_seeds": eval_seeds,
            "scenarios": scenarios, "reference": REFERENCE, "ray": ray_address,
            "workers": None if ray_address is not None else workers, "scoring_time_s": time.perf_counter() - t_scoring,
        }
        record["resumed_seeds"] = kept
        summary = _summary(record, rows, trained, folders, seeds, plants[0].group)
        summary["study"]["wall_time_s"] = time.perf_counter() - t0
        _publish(stage, out, [s for s in seeds if s not in kept], summary, plants)
    say(f"wrote {out / SUMMARY_JSON} and {out / SUMMARY_MD}")
    return summary


def check_study(algo: str, env_id: str, seeds: Sequence[int], out_dir: str | os.PathLike, *, workers: int = 1,
                eval_seeds: int = 3, plant: str = "model", scenarios: Sequence[str] | None = None,
                resume: bool = False) -> None:
    """Refuse what :func:`run_study` refuses before anything runs, without running it (so that
    a command refuses before it says a line): the seeds, workers, scoring episodes, plant,
    scenarios and ``out_dir``."""
    checked = _check_seeds(list(seeds), seeds)
    _check_inputs(workers, eval_seeds, plant, list(DEFAULT_SUITE if scenarios is None else scenarios))
    _check_out(Path(out_dir), checked, resume, algo, env_id)


def _quiet(line: str) -> None:
    pass


def _seed_text(seeds: list[int]) -> str:
    if len(seeds) > 2 and seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}-{seeds[-1]}"
    return ",".join(map(str, seeds))


def _command() -> str:
    """This process's command line, if it is ``mount-env`` (the console script or the module)."""
    argv0 = sys.argv[0] if sys.argv else ""
    if Path(argv0).name == "mount-env" or Path(argv0).as_posix().endswith("mount_env/cli.py"):
        return shlex.join(["mount-env", *sys.argv[1:]])
    return ""


def _check_inputs(workers: int, eval_seeds: int, plant: str, scenarios: list[str]) -> list:
    """Refuse bad settings before anything runs; the resolved plants of ``plant``."""
    from agents.plants import resolve_plants

    for name, value, high in (("--workers", workers, None), ("--eval-seeds", eval_seeds, SEEDS_MAX)):
        if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1 or (high and value > high):
            limit = f"from 1 to {high}" if high else ">= 1"
            raise ConfigError(f"{name}: got {value!r}, expected a whole number {limit}")
    if not scenarios:
        raise ConfigError("scenarios: got no scenario to score on")
    for s in scenarios:
        if s not in scenario_names() and not Path(s).is_file():
            raise ConfigError(f"scenarios: unknown scenario {s!r}; available: {', '.join(scenario_names())}")
    return resolve_plants(plant)


def _check_out(out: Path, seeds: list[int], resume: bool = False, algo: str = "", env_id: str = "") -> list[int]:
    """Refuse an ``--out`` that cannot be written, or that holds a seed's folder already
    (with ``resume``: one that is not a complete run of ``algo`` on ``env_id``); returns the
    seeds kept."""
    refuse_unwritable("--out", out, folder=True)
    for name in (SUMMARY_JSON, SUMMARY_MD):  # written last: a folder there would fail after all the training
        p = out / name
        if p.is_symlink() or (p.exists() and not p.is_file()):
            raise ConfigError(f"--out: {p} exists and is not a file; the study writes its {name} there "
                              "(move it away or give another --out)")
    kept = []
    for s in seeds:
        folder = seed_folder(out, s)
        if not (folder.is_symlink() or (folder.exists() and not (folder.is_dir() and not any(folder.iterdir())))):
            continue
        if not resume:
            raise ConfigError(f"--out: {folder} exists and is not an empty folder; a study trains every seed anew "
                              "(give another --out, move it away, or --resume to keep complete runs)")
        _check_kept(folder, algo, env_id)
        kept.append(s)
    return kept


def _check_kept(folder: Path, algo: str, env_id: str) -> None:
    """A folder ``--resume`` keeps: a complete run (model, record) of ``algo`` on ``env_id``."""
    from .run_folder import MODEL, RECORD

    if folder.is_symlink() or not ((folder / MODEL).is_file() and (folder / RECORD).is_file()):
        raise ConfigError(f"--resume: {folder} is not a complete run folder ({MODEL} and {RECORD}); move it away")
    try:
        meta = load_yaml_mapping(folder / RECORD)
    except ConfigError as exc:
        raise ConfigError(f"--resume: {folder}: {exc}") from None
    if meta.get("env_id") != env_id or meta.get("algo") != algo:
        raise ConfigError(f"--resume: {folder} holds a run of {meta.get('algo')!r} on {meta.get('env_id')!r}, "
                          f"not {algo!r} on {env_id!r}; move it away or give another --out")
    from .controller import RLController

    try:  # loaded as its scoring will load it, so that a damaged one is refused before any line
        RLController(folder)
    except ConfigError as exc:
        raise ConfigError(f"--resume: {exc}") from None


@contextlib.contextmanager
def _staging(out: Path) -> Iterator[Path]:
    """A hidden folder inside ``out`` for the seeds' run folders; on failure it goes, with the
    folders made for it (``out`` itself if it was made here)."""
    made = [d for d in (out, *out.parents) if not d.exists()]
    out.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=".study-", suffix=".partial", dir=out))
    try:
        yield stage
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        for d in made:  # deepest first
            with contextlib.suppress(OSError):
                d.rmdir()
        raise
    shutil.rmtree(stage, ignore_errors=True)  # empty: its folders were moved into place


def _publish(stage: Path, out: Path, seeds: list[int], summary: dict, plants: list) -> None:
    """The summary files, the family's member files and the seed folders, into place together."""
    from agents.plants import write_member_files

    with outputs_together():
        write_text_atomic(out / SUMMARY_JSON, json.dumps(summary, indent=2, allow_nan=False, default=_plain) + "\n")
        write_text_atomic(out / SUMMARY_MD, summary_markdown(summary))
        if any(p.member is not None for p in plants):
            write_member_files(plants, out / "family")  # to rerun any row with --plant FILE
        moved: list[int] = []
        try:
            for s in seeds:
                os.replace(seed_folder(stage, s), seed_folder(out, s))
                moved.append(s)
        except BaseException:
            for s in moved:  # back into the staging folder, which goes
                os.replace(seed_folder(out, s), seed_folder(stage, s))
            raise


def _plain(obj: object) -> object:
    """JSON for what a train argument may hold beside plain data (a class such as torch.nn.Tanh, a path)."""
    if isinstance(obj, type):
        return f"{obj.__module__}.{obj.__qualname__}"
    if isinstance(obj, os.PathLike):
        return os.fspath(obj)
    if isinstance(obj, np.generic):
        return obj.item()
    return repr(obj)


# ------------------------------------------------------------------------- training


#: in a local worker process: where its progress lines go (a multiprocessing queue)
_RELAY: Any = None


def _init_worker(relay: Any) -> None:
    global _RELAY
    _RELAY = relay


def _train_job(job: dict[str, Any]) -> dict[str, Any]:
    """One seed's training (in a worker process or a Ray task): its wall time."""
    from .training import train  # (which trains on one torch thread: agents.rl.threads)

    seed, relay = job["seed"], _RELAY
    kwargs = dict(job["train_kwargs"])
    timesteps = kwargs.pop("timesteps", None)

    def say(line: str) -> None:
        if relay is not None:
            relay.put(f"seed {seed}: {line}")

    say("training starts")
    t0 = time.perf_counter()
    argv, sys.argv = sys.argv, list(job["argv"])  # run.yaml's command: the study's, in a Ray task too
    try:
        train(job["algo"], job["env_id"], timesteps, job["folder"], seed=seed, progress=say, **kwargs)
    finally:
        sys.argv = argv
    return {"seed": seed, "wall_time_s": time.perf_counter() - t0}


def _relay_lines(lines: Any, say: Callable[[str], None], stop: threading.Event) -> None:
    while True:
        try:
            say(lines.get(timeout=0.1))
        except queue.Empty:
            if stop.is_set():
                return


def _train_local(jobs: list[dict], workers: int, say: Callable[[str], None]) -> dict[int, dict]:
    """Every job in ``spawn`` worker processes (a forked torch is not safe), at most ``workers``
    at a time; the workers' progress lines come back through a queue."""
    done: dict[int, dict] = {}
    if not jobs:
        return done
    ctx = mp.get_context("spawn")
    lines = ctx.Queue()
    stop = threading.Event()
    relay = threading.Thread(target=_relay_lines, args=(lines, say, stop), daemon=True)
    relay.start()
    try:
        with ctx.Pool(min(workers, len(jobs)), initializer=_init_worker, initargs=(lines,)) as pool:
            results = pool.imap_unordered(_train_job, jobs)
            pool.close()  # no more jobs: the workers end with the last one
            for res in results:
                done[res["seed"]] = res
                say(f"seed {res['seed']}: trained in {res['wall_time_s']:.1f} s ({len(done)}/{len(jobs)})")
            pool.join()  # the workers have ended, their lines are all in the queue
    finally:
        stop.set()
        relay.join(timeout=5)  # drained; after a failure the relay may stay behind (a daemon)
    return done


def _train_ray(jobs: list[dict], say: Callable[[str], None]) -> dict[int, dict]:
    """Every job as a Ray task on one CPU; results as they end."""
    import ray

    task = ray.remote(num_cpus=1)(_train_job)
    pending = {task.remote(job): job["seed"] for job in jobs}
    say(f"{len(jobs)} training task(s) submitted")
    done: dict[int, dict] = {}
    while pending:
        (ref,), _ = ray.wait(list(pending), num_returns=1)
        pending.pop(ref)
        res = _ray_get(ray, ref)
        done[res["seed"]] = res
        say(f"seed {res['seed']}: trained in {res['wall_time_s']:.1f} s ({len(done)}/{len(jobs)})")
    return done


def _ray_get(ray: Any, ref: Any) -> Any:
    """``ray.get``; a user error in the task is raised as itself (one line), not as Ray's traceback."""
    try:
        return ray.get(ref)
    except ray.exceptions.RayTaskError as exc:
        cause = getattr(exc, "cause", None)
        if isinstance(cause, MountEnvError):
            raise cause from None
        raise


# ------------------------------------------------------------------------- Ray


# ------------------------------------------------------------------------- scoring


def _score(seed_folders: dict[int, Path], scenarios: list[str], eval_seeds: int, plants: list,
           workers: int, ray_address: str | None, say: Callable[[str], None]) -> list[dict]:
    """The benchmark's rows of every seed's policy (its folder), FxLMS and the oracle; a
    seed's rows are labelled ``seed-<s>`` (the folder's name in the study)."""
    from agents.benchmark import run_benchmark
    from agents.suite import ORACLE

    folders = {str(f): f"seed-{s}" for s, f in seed_folders.items()}
    say(f"scoring {len(seed_folders)} policies, {REFERENCE} and the oracle on {', '.join(scenarios)}, "
        f"{eval_seeds} episode(s) each, plant {plants[0].group}")

    def relabel(line: str) -> None:
        say("scoring: " + line)

    in_process = ray_address is None and workers == 1
    with one_thread() if in_process else contextlib.nullcontext():
        rows = run_benchmark(scenarios, [*folders, REFERENCE, ORACLE], eval_seeds, plants, workers, progress=relabel,
                             ray_address=ray_address)
    out_rows = []
    for r in rows:  # without the plots' traces
        row = {k: v for k, v in r.items() if not k.startswith("_")}
        row["controller"] = folders.get(row["controller"], row["controller"])
        out_rows.append(row)
    return out_rows


def _run_record(folder: Path) -> dict[str, Any]:
    """What the summary keeps of a seed's ``run.yaml``."""
    meta = load_yaml_mapping(folder / "run.yaml")
    return {k: meta.get(k) for k in ("timesteps", "selected_at_step", "eval_reward")}


def _summary(record: dict, rows: list[dict], trained: dict[int, dict], folders: dict[int, Path], seeds: list[int],
             group: str) -> dict[str, Any]:
    """summary.json's content (see :func:`summary_markdown` for how it reads)."""
    from agents.suite import suite_scores

    suite = suite_scores(rows).get(group, {})
    ref = suite.get(REFERENCE)
    ref_score = ref["score"] if ref else None
    per_seed = []
    for s in seeds:
        entry = suite.get(f"seed-{s}")
        score = entry["score"] if entry else None
        per_seed.append({
            "seed": s, "folder": f"seed-{s}", "suite_score": score,
            "suite_ci": entry["ci"] if entry else [None, None],
            "per_scenario": {sc: (entry["per_scenario"].get(sc) if entry else None) for sc in record["scenarios"]},
            "ratio_to_reference": score / ref_score if score is not None and ref_score else None,
            "wall_time_s": trained[s]["wall_time_s"], **_run_record(folders[s]),
        })
    steps = {p["timesteps"] for p in per_seed}
    return {
        "study": {**record, "timesteps": steps.pop() if len(steps) == 1 else None},
        "seeds": per_seed,
        "over_seeds": {
            "suite_score": over_seeds([p["suite_score"] for p in per_seed]),
            "ratio_to_reference": over_seeds([p["ratio_to_reference"] for p in per_seed]),
            "per_scenario": {sc: over_seeds([p["per_scenario"][sc] for p in per_seed]) for sc in record["scenarios"]},
        },
        "reference": {
            "controller": REFERENCE, "suite_score": ref_score, "suite_ci": ref["ci"] if ref else [None, None],
            "per_scenario": {sc: (ref["per_scenario"].get(sc) if ref else None) for sc in record["scenarios"]},
        },
        "results": rows,
    }


# ------------------------------------------------------------------------- Markdown


def _f(x: float | None, digits: int = 1) -> str:
    return "-" if x is None else f"{x:.{digits}f}"


def _ci(pair: list[float | None], digits: int = 1) -> str:
    return "-" if pair[0] is None else f"[{pair[0]:.{digits}f}, {pair[1]:.{digits}f}]"


def summary_markdown(summary: dict[str, Any]) -> str:
    """summary.md: the study's settings, a table of every seed's suite score (% of the oracle),
    per-scenario scores, ratio to FxLMS and training time, then the statistics over seeds and
    FxLMS's row."""
    st, over, ref = summary["study"], summary["over_seeds"], summary["reference"]
    scenarios = st["scenarios"]
    lines = [
        f"# Training study: {st['algo']} on {st['env_id']}, {len(st['seeds'])} seed(s)", "",
        f"- command: `{st['command'] or '-'}`",
        f"- training arguments: `{json.dumps(st['train_kwargs'], default=_plain)}`; "
        f"timesteps: {st['timesteps'] if st['timesteps'] is not None else 'per seed'}",
        f"- scored on plant `{st['plant']}`, {st['eval_seeds']} episode(s) per scenario "
        f"({', '.join(scenarios)}), beside {ref['controller']} and the oracle on the same episodes",
        f"- wall time: {st['wall_time_s']:.0f} s ({st['scoring_time_s']:.0f} s of it scoring)", "",
        "Suite score: a policy's dB on each scenario's metric as % of the oracle's on the same episode, "
        "averaged over the scenarios. Over seeds: median, interquartile mean (IQM) and mean, with 95 % "
        "bootstrap intervals over seeds.", "",
        "| seed | suite score [% of oracle] | " + " | ".join(scenarios) + f" | / {ref['controller']} | training [s] |",
        "|" + "---|" * (len(scenarios) + 4),
    ]
    for p in summary["seeds"]:
        cells = [_f(p["per_scenario"][s]) for s in scenarios]
        lines.append(f"| {p['seed']} | {_f(p['suite_score'])} | " + " | ".join(cells)
                     + f" | {_f(p['ratio_to_reference'], 2)} | {_f(p['wall_time_s'], 0)} |")
    for label, key in (("median", "median"), ("IQM", "iqm"), ("mean", "mean")):
        cells = [_f(over["per_scenario"][s][key]) for s in scenarios]
        lines.append(f"| **{label}** | **{_f(over['suite_score'][key])}** | " + " | ".join(cells)
                     + f" | {_f(over['ratio_to_reference'][key], 2)} | |")
    for label, key in (("IQM 95 % CI", "iqm_ci"), ("mean 95 % CI", "mean_ci")):
        cells = [_ci(over["per_scenario"][s][key]) for s in scenarios]
        lines.append(f"| {label} | {_ci(over['suite_score'][key])} | " + " | ".join(cells)
                     + f" | {_ci(over['ratio_to_reference'][key], 2)} | |")
    cells = [_f(ref["per_scenario"][s]) for s in scenarios]
    lines.append(f"| {ref['controller']} | {_f(ref['suite_score'])} | " + " | ".join(cells) + " | 1.00 | |")
    return "\n".join(lines) + "\n"
