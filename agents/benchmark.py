"""The benchmark: every scenario x plant x controller x seed against the passive mount.

Controllers are designed on the model (``--model``), scored on the plant (``--plant``,
:mod:`agents.plants`). Scores (docs/control.md, "How control is scored"), per episode, against
the passive mount on the same excitation, seed and plant, over the scenario's window
(``score_from`` to its end): ``score_db``, the scenario's own metric (RMS or the tracked engine
orders, with the force sensor's measurement floor); ``rms_db = 20 log10(rms(F_passive) /
rms(F_controlled))`` (means removed); ``order2_db``, the same for the 2nd engine order's
amplitude (one Fourier fit over whole cycles); ``duty``, the mean valve command. Each row's
share of the oracle on the same episode and the suite score are :mod:`agents.suite`'s.
"""

from __future__ import annotations

import json
import multiprocessing as mp
import os
import time
from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np

from mount_env.errors import ConfigError
from mount_env.files import write_text_atomic
from mount_env.params import MountParams
from mount_env.scenarios import load_scenario, scenario_names

from .base import Controller
from .fxlms import FxLMSController
from .modulator import OnOffController
from .oracle import OracleController
from .passive import PassiveController
from .phase import PhaseController
from .pid import PIDController
from .plants import PlantSpec, resolve_plants
from .ray_cluster import ray_session
from .resonant import ResonantController
from .rl import is_run_folder
from .rollout import Episode, run_episode
from .signals import order_db, rms_db, score_db, score_window
from .suite import add_percent_of_oracle, interval, suite_scores

__all__ = [
    "CONTROLLERS", "SUMMARY_PLOTS", "check_episodes", "check_inputs", "check_plays", "make_controller",
    "markdown_table", "run_benchmark", "trace_plot_name", "write_plots",
]

#: The policies that ship with the package (each folder's run.yaml says how it was trained).
POLICIES = Path(__file__).resolve().parent / "policies"


def _shipped(folder: str) -> Callable[[], Controller]:
    def build() -> Controller:
        from .rl import RLController

        return RLController(POLICIES / folder)

    return build


CONTROLLERS: dict[str, Callable[[], Controller]] = {
    "passive": PassiveController,
    "pid": PIDController,
    "phase": PhaseController,
    "fxlms": FxLMSController,
    "fxlms-onoff": lambda: OnOffController(FxLMSController()),  # FxLMS on the on/off valve (sigma-delta)
    "ppo": _shipped("ppo-idle"),  # the first shipped policies' short names
    "sac": _shipped("sac-idle"),
    "oracle": OracleController,
    "resonant": ResonantController,
}
# every shipped policy by its folder's name (ppo-idle, ppo-suite, ppo-onoff, ...)
CONTROLLERS.update({p.name: _shipped(p.name) for p in sorted(POLICIES.iterdir()) if (p / "run.yaml").is_file()})
#: The benchmark's default controllers (the issue's list; ``mount-env benchmark`` spells it out).
DEFAULT_CONTROLLERS = ("passive", "pid", "phase", "fxlms", "resonant", "ppo", "ppo-suite", "oracle")


def check_controller(name: str) -> None:
    """Refuse an unknown or planned name (without building the controller)."""
    if name in CONTROLLERS:
        return
    if is_run_folder(name):
        from .rl.run_folder import RunFolder

        RunFolder.read(name)  # its record checked now, before any episode runs
        return
    valid = f"available: {', '.join(CONTROLLERS)}, or the folder of a trained policy (mount-env train, RL Zoo)"
    raise ConfigError(f"--controllers: unknown controller {name!r}; {valid}")


def make_controller(name: str) -> Controller:
    """A controller by name, or the policy in folder ``name`` (labelled with the path)."""
    check_controller(name)
    if name in CONTROLLERS:
        return CONTROLLERS[name]()
    from .rl import RLController

    ctrl = RLController(name)
    ctrl.name = name
    return ctrl


def _window(ep: Episode, scenario: str) -> np.ndarray:
    """The samples of ``ep`` in the scenario's scored window (``score_from`` to its end)."""
    return score_window(scenario, ep.t)


def score_episode(ctrl: Controller, seed: int, scenario: str, plant: PlantSpec | str = "model",
                  model: str | None = None) -> dict:
    """One episode of ``ctrl`` scored against the passive mount on the same seed, both in
    the standard env of the scenario and plant (every controller is scored in the same env,
    whatever a learned one was trained in), the observer and the controller's design knowing
    ``model`` (None: the shipped identified mount). ``score_db`` is the scenario's own metric
    over its window (``agents.signals.score_db``); ``rms_db`` and ``order2_db`` are measured
    over the same window."""
    spec = plant if isinstance(plant, PlantSpec) else resolve_plants(plant)[0]
    kw = {"scenario": scenario, **spec.env_kwargs, **({"model": model} if model is not None else {})}
    passive = run_episode(PassiveController(), seed=seed, **kw)
    # a policy trained with the joint observer sees its rows: the same plant and episode, its observer
    ep = run_episode(ctrl, seed=seed, **{**kw, **getattr(ctrl, "scoring_env_kwargs", {})})
    keep = _window(ep, scenario)
    Fp, Pp = passive.F_T[keep], passive.phase[keep]
    Fc, Pc = ep.F_T[keep], ep.phase[keep]
    row = {
        "scenario": scenario, "metric": load_scenario(scenario)[1].score, "controller": ctrl.name, "seed": seed,
        "plant": spec.label, "plant_group": spec.group,
        "score_db": score_db(scenario, passive.F_T, passive.phase, ep.F_T, ep.phase, ep.t),
        "rms_db": rms_db(Fp, Fc), "order2_db": order_db(Fp, Pp, Fc, Pc),
        "duty": float(np.mean(ep.u[keep])),
    }
    if seed == 0 and (spec.member is None or spec.member.index == 0):
        row["_trace"] = {"t": ep.t.tolist(), "F_T": ep.F_T.tolist()}  # the plots' traces: not simulated again
    return row


def _job(args: tuple) -> dict:
    scenario, label, seed, plant, model, where = args
    ctrl = make_controller(where)
    ctrl.name = label
    return score_episode(ctrl, seed, scenario, plant, model)


def _worker_init() -> None:
    try:
        import torch

        torch.set_num_threads(1)
    except ImportError:  # pragma: no cover - torch is an extra
        pass


def _warm(controllers: Iterable[str], scenarios: Iterable[str], model: str | None) -> None:
    """Tune model-based controllers once in this process, before workers fork from it (they
    design on the model, whatever the plant)."""
    for name in controllers:
        if name not in ("pid", "phase", "fxlms", "resonant"):
            continue  # nothing shared to tune (the oracle tunes per episode; policies must not
            # bring torch into this process before the fork)
        for scenario in scenarios:
            run_episode(make_controller(name), seed=0, scenario=scenario, **({"model": model} if model else {}))


def _say_row(say: Callable[[str], None], k: int, n: int, r: dict) -> None:
    say(f"  {k}/{n} {r['scenario']} {r['plant']} {r['controller']} seed {r['seed']}: {r['score_db']:.1f} dB")


def _run_ray(jobs: list, address: str, say: Callable[[str], None]) -> list[dict]:
    """The same jobs as tasks on a Ray cluster (``address``; ``"local"`` starts one here; one
    that does not answer is refused within :data:`agents.ray_cluster.RAY_CONNECT_TIMEOUT`).

    Every task is one episode pair, deterministic in its seed, so the results equal the
    local run's; they come back in job order.
    """
    with ray_session(address, say):
        import ray

        task = ray.remote(num_cpus=1)(_ray_job)
        refs = [task.remote(job) for job in jobs]
        results = []
        for k, ref in enumerate(refs, 1):
            results.append(ray.get(ref))
            _say_row(say, k, len(jobs), results[-1])
    return results


def _ray_job(job) -> dict:
    _worker_init()
    return _job(job)


def check_inputs(scenarios: list[str], controllers: list[str], plants: list[PlantSpec],
                 model: str | None = None) -> None:
    """Refuse, before any episode runs and before a line is said, whatever an episode would
    refuse: a scenario that does not load, an unknown controller, a policy folder whose run
    does not load or does not play the standard env, a model that does not load, a plant or a
    scenario that overflows the simulation (the env of each plant on each scenario is built
    once: a plant or scenario of impossible magnitudes is refused in one line naming both).

    Raises:
        ConfigError: naming the option and the value.
    """
    if not scenarios:
        raise ConfigError("--scenarios: got no scenario, expected a comma-separated list, e.g. idle,runup")
    if not controllers:
        raise ConfigError("--controllers: got no controller, expected a comma-separated list, e.g. pid,fxlms")
    for s in scenarios:
        if s not in scenario_names() and not Path(s).is_file():
            raise ConfigError(f"--scenarios: unknown scenario {s!r}; available: {', '.join(scenario_names())}")
        try:
            load_scenario(s)
        except ConfigError as e:
            raise ConfigError(f"--scenarios: {e}") from None
    for c in controllers:
        check_controller(c)  # by name: a controller built here (torch!) would not survive fork
    check_model(model)
    check_episodes(scenarios, plants, model)
    _probe_policies([c for c in controllers if c not in CONTROLLERS])


def check_episodes(scenarios: list[str], plants: list[PlantSpec], model: str | None = None,
                   env_kwargs: dict | None = None) -> None:
    """Build the standard env of each plant on each scenario (with ``model`` and ``env_kwargs``):
    what the env refuses (a plant or scenario that overflows the simulation, an env argument of
    a policy's record) is refused now, naming the scenario and the plant."""
    import gymnasium as gym

    for p in plants:
        for s in scenarios:
            kw = {"scenario": s, **p.env_kwargs, **({"model": model} if model is not None else {}),
                  **(env_kwargs or {})}
            try:
                gym.make(PassiveController.env_id, **kw).close()
            except ConfigError as e:
                where = p.label if p.member is not None else p.group
                raise ConfigError(f"{e} (--scenarios {s!r}, --plant {where!r})") from None


#: policy folders already found to load and play here (by path): not probed again
_PLAYABLE: set[str] = set()


def _probe_policies(folders: list[str]) -> None:
    """Each policy folder's run loads (model, statistics) and plays the standard env: tried in
    a process of its own (spawned), since torch must not enter this one before its workers fork."""
    todo = [f for f in folders if str(Path(f).resolve()) not in _PLAYABLE]
    if not todo:
        return
    with mp.get_context("spawn").Pool(1) as pool:
        problems = pool.map(_probe_policy, todo)
    for folder, problem in zip(todo, problems, strict=True):
        if problem:
            raise ConfigError(problem)
        _PLAYABLE.add(str(Path(folder).resolve()))


def check_plays(ctrl: Controller, scenario: str = "idle", plant: PlantSpec | None = None,
                model: str | None = None) -> None:
    """Refuse a controller that cannot play the standard env of ``scenario`` and ``plant`` (a
    policy whose record's env arguments the env refuses, or whose spaces are not the env's),
    naming the controller, before any episode."""
    import gymnasium as gym

    kw = {"scenario": scenario, **(plant.env_kwargs if plant is not None else {}),
          **({"model": model} if model is not None else {}), **getattr(ctrl, "scoring_env_kwargs", {})}
    try:
        env = gym.make(ctrl.env_id, **kw)
        ctrl.reset(env.unwrapped, {})
        env.close()
    except ConfigError as e:
        where = getattr(ctrl, "run_dir", ctrl.name)
        raise ConfigError(e if str(where) in str(e) else f"{where}: {e}") from None


def _probe_policy(folder: str) -> str | None:
    """What keeps the policy in ``folder`` from playing the standard env (None: nothing)."""
    try:
        check_plays(make_controller(folder))
    except ConfigError as e:
        return str(e)
    except Exception as e:  # noqa: BLE001 - whatever a damaged run raises, as one line
        first = str(e).strip().splitlines()[0] if str(e).strip() else ""
        return f"--controllers {folder}: cannot play it ({type(e).__name__}: {first})"
    return None


def check_model(model: str | None) -> None:
    """Refuse a ``--model`` that does not load as a mount (nothing is run or written)."""
    if model is None:
        return
    try:
        MountParams.from_yaml(model)
    except ConfigError as e:
        raise ConfigError(
            f"--model: got {model!r}, expected a mount file or a mount-env identify result ({e})"
        ) from None


def run_benchmark(
    scenarios: list[str], controllers: list[str], seeds: int, plant: str | list[PlantSpec] = "model",
    workers: int = 1, progress: Callable[[str], None] | None = None, ray_address: str | None = None,
    model: str | None = None,
) -> list[dict]:
    """All scenario x plant x controller x seed results (see the module docstring), each row
    with its share of the oracle's score on the same episode (``pct_oracle``) when the oracle
    is among the controllers.

    ``plant`` is a ``--plant`` spec or its resolved plants (:func:`agents.plants.resolve_plants`);
    controllers and the observer know ``model``. With ``ray_address`` the episodes run as
    tasks on that Ray cluster instead of local worker processes (``"local"``: a Ray instance
    started on this machine).
    """
    say = progress or (lambda m: None)
    plants = resolve_plants(plant) if isinstance(plant, str) else list(plant)
    check_inputs(scenarios, controllers, plants, model)
    t0 = time.perf_counter()
    # a policy folder travels to the workers (or Ray tasks) as an absolute path, labelled as given
    where = {c: c if c in CONTROLLERS else str(Path(c).resolve()) for c in controllers}
    jobs = [(s, c, seed, p, model, where[c])
            for s in scenarios for p in plants for c in controllers for seed in range(seeds)]
    if ray_address is not None:
        results = _run_ray(jobs, ray_address, say)
    else:
        say(f"tuning model-based controllers on the model ({', '.join(controllers)})")
        _warm(controllers, scenarios, model)
        say(f"{len(jobs)} episodes on {workers} worker(s)")
        results = []
        if workers > 1:
            # fork: the workers inherit the tuned controllers' caches. Each worker keeps torch to
            # one thread (its pool must not be shared across a fork, and 2 cores are 2 workers).
            with mp.get_context("fork").Pool(workers, initializer=_worker_init) as pool:
                for k, r in enumerate(pool.imap(_job, jobs), 1):
                    results.append(r)
                    _say_row(say, k, len(jobs), r)
        else:
            for k, job in enumerate(jobs, 1):
                results.append(_job(job))
                _say_row(say, k, len(jobs), results[-1])
    say(f"done in {time.perf_counter() - t0:.1f} s")
    return add_percent_of_oracle(results)


def markdown_table(results: list[dict]) -> str:
    """Mean +/- std over seeds per scenario and controller."""
    rows = ["| scenario | controller | RMS reduction [dB] | 2nd-order reduction [dB] | valve duty |",
            "|---|---|---|---|---|"]
    order = list(CONTROLLERS)
    keys = sorted({(r["scenario"], r["controller"]) for r in results},
                  key=lambda k: (k[0], order.index(k[1]) if k[1] in order else 99))
    for scenario, ctrl in keys:
        sel = [r for r in results if r["scenario"] == scenario and r["controller"] == ctrl]
        def f(key, sel=sel):
            return f"{np.mean([r[key] for r in sel]):.1f} +/- {np.std([r[key] for r in sel]):.1f}"

        duty = np.mean([r["duty"] for r in sel])
        rows.append(f"| {scenario} | {ctrl} | {f('rms_db')} | {f('order2_db')} | {duty:.2f} |")
    return "\n".join(rows)


def write_json(path: str | os.PathLike, results: list[dict], suite: dict | None = None) -> None:
    """The results as JSON: every per-episode row (without the traces kept for the plots) and
    the ``suite`` section (:func:`agents.suite.suite_scores`)."""
    rows = [{k: v for k, v in r.items() if not k.startswith("_")} for r in results]
    suite = suite_scores(results) if suite is None else suite
    write_text_atomic(path, json.dumps({"results": rows, "suite": suite}, indent=2, allow_nan=False,
                                       default=_no_nan))


def _no_nan(obj: object) -> object:  # pragma: no cover - json calls it for unknown types only
    raise TypeError(f"not JSON: {obj!r}")


#: the plots besides one trace plot per scenario (:func:`trace_plot_name`)
SUMMARY_PLOTS = ("reduction_db.png", "suite_score.png")


def trace_plot_name(scenario: str) -> str:
    """The file name of a scenario's trace plot in the plots folder."""
    return f"traces_{Path(scenario).stem}.png"


def write_plots(
    out_dir: str | os.PathLike, results: list[dict], scenarios: list[str], controllers: list[str], plant: str,
    suite: dict | None = None, written: Callable[[Path], None] | None = None,
) -> list[Path]:
    """Time traces and spectra of F_T per controller (seed 0 of the first plant, as the
    benchmark ran it), the per-scenario scores as bars with 95 % intervals, and the suite
    score per controller with its interval. ``written`` is told of each file as soon as it is
    written (so that a failure later can take the earlier ones back)."""
    from mount_env.plots import _pyplot, save_figure

    plt = _pyplot()
    out = Path(out_dir)
    paths = []
    for scenario in scenarios:
        fig, (ax_t, ax_f) = plt.subplots(2, 1, figsize=(8, 6.5))
        traces: dict[str, dict] = {}
        for r in results:  # seed 0 of the first plant that has one
            if r["scenario"] == scenario and "_trace" in r:
                traces.setdefault(r["controller"], r["_trace"])
        for name in controllers:
            if str(name) not in traces:
                continue
            t, F_T = (np.asarray(traces[str(name)][k]) for k in ("t", "F_T"))
            fs = 1.0 / (t[1] - t[0])
            last = t >= t[-1] - 0.2
            ax_t.plot(t[last], F_T[last] - F_T.mean(), lw=0.9, label=name)
            F = F_T[F_T.size // 2 :] - F_T[F_T.size // 2 :].mean()
            spec = np.abs(np.fft.rfft(F * np.hanning(F.size))) * 2 / (0.5 * F.size)
            ax_f.semilogy(np.fft.rfftfreq(F.size, 1 / fs), spec + 1e-6, lw=0.9, label=name)
        ax_t.set(xlabel="t [s]", ylabel="dynamic F_T [N]", title=f"{scenario}: transmitted force (last 0.2 s)")
        ax_f.set(xlabel="frequency [Hz]", ylabel="|F_T| [N]", xlim=(0, 250), title="spectrum (second half)")
        for ax in (ax_t, ax_f):
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8)
        fig.tight_layout()
        p = out / trace_plot_name(scenario)
        save_figure(fig, p)
        paths.append(p)
        if written is not None:
            written(p)
    paths.append(_bar_chart(plt, out, results, scenarios, controllers, plant))
    if written is not None:
        written(paths[-1])
    suite = suite_scores(results) if suite is None else suite
    if suite:
        paths.append(_suite_chart(plt, out, suite, controllers))
        if written is not None:
            written(paths[-1])
    return paths


#: The bar chart's axis stops here; taller bars (the oracle's 2nd order cancelled to
#: rounding on the linear plant) are drawn to the top and labelled with their value.
BAR_TOP_DB = 80.0


def _mean_interval(values: list[float]) -> tuple[float, float, float]:
    """Mean and its 95 % bootstrap interval (:func:`agents.suite.interval`; the mean itself
    without two different values)."""
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        return np.nan, np.nan, np.nan
    if v.size < 2 or np.ptp(v) == 0:
        return float(v.mean()), float(v.mean()), float(v.mean())
    return (float(v.mean()), *interval([v]))


def _bar_chart(plt: object, out: Path, results: list[dict], scenarios: list[str], controllers: list[str],
               plant: str) -> Path:
    """Per scenario: each controller's dB on the scenario's metric and broadband (RMS), mean
    over episodes with its 95 % bootstrap interval."""
    from mount_env.plots import save_figure

    fig, axes = plt.subplots(len(scenarios), 1, figsize=(8, 2.6 * len(scenarios) + 0.6), sharey=True, squeeze=False)
    x = np.arange(len(controllers))
    values = [r[k] for r in results for k in ("score_db", "rms_db")]
    top = min(BAR_TOP_DB, max(10.0, 1.15 * max(values, default=0.0)))
    low = min(0.0, 1.15 * min(values, default=0.0))
    for ax, scenario in zip(axes[:, 0], scenarios, strict=True):
        for k, (key, label) in enumerate((("score_db", "scenario's metric"), ("rms_db", "RMS (broadband)"))):
            mean, lo, hi = np.array([
                _mean_interval([r[key] for r in results if r["scenario"] == scenario and r["controller"] == c])
                for c in controllers
            ]).T
            err = np.nan_to_num(np.vstack([mean - lo, hi - mean]), nan=0.0)
            err[:, mean > top] = 0.0
            xs = x + 0.4 * k - 0.2
            ax.bar(xs, np.minimum(mean, top), width=0.4, yerr=err, capsize=2, label=label)
            for xi, m in zip(xs, mean, strict=True):
                if m > top:
                    ax.annotate(f"{m:.0f}", (xi, top), xytext=(0, -10), textcoords="offset points",
                                ha="center", fontsize=7, color="w")
        ax.set_xticks(x, [str(c) for c in controllers], fontsize=8)
        ax.set(ylabel="reduction [dB]", title=f"{scenario} ({plant})", ylim=(low, top))
        ax.axhline(0, color="k", lw=0.6)
        ax.grid(True, axis="y", alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    p = out / SUMMARY_PLOTS[0]
    save_figure(fig, p)
    return p


def _suite_chart(plt: object, out: Path, suite: dict, controllers: list[str]) -> Path:
    """Suite score (share of the oracle, %) per controller and plant group, 95 % interval."""
    from mount_env.plots import save_figure

    groups = sorted(suite)
    fig, ax = plt.subplots(figsize=(8, 3.6))
    names = [c for c in controllers if any(c in suite[g] for g in groups)]
    x = np.arange(len(names))
    width = 0.8 / max(len(groups), 1)
    for k, g in enumerate(groups):
        entries = [suite[g].get(c) for c in names]
        score = np.array([e["score"] if e else np.nan for e in entries])
        lo = np.array([e["ci"][0] if e and e["ci"][0] is not None else np.nan for e in entries])
        hi = np.array([e["ci"][1] if e and e["ci"][1] is not None else np.nan for e in entries])
        err = np.nan_to_num(np.vstack([score - lo, hi - score]), nan=0.0)
        ax.bar(x + (k - (len(groups) - 1) / 2) * width, score, width=width, yerr=err, capsize=3, label=g)
    ax.set_xticks(x, names, fontsize=8)
    ax.set(ylabel="suite score [% of oracle]", title="suite score per plant (95 % interval)")
    ax.axhline(100, color="k", lw=0.6, ls=":")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    p = out / SUMMARY_PLOTS[1]
    save_figure(fig, p)
    return p
