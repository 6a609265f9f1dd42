"""The ``mount-env`` command: parse, call the library, print.

User errors (bad files, bad values) print one line ``mount-env <cmd>: error: ...`` on stderr
and exit with status 2, writing no output file; argparse's own usage errors (bad options or
option values) are one such line too.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from . import __version__
from .errors import ConfigError, MountEnvError
from .files import check_distinct, file_identity, outputs_together, refuse_unwritable
from .params import config_dir
from .scenarios import DEFAULT_SUITE
from .validation import MAX_SAMPLES, arg_type, check_finite_output, field_spec, integer, positive

__all__ = ["main", "build_parser"]


# The command line's numbers are read and checked by the same specs as the library's settings
# (mount_env.validation): the same values refused, the same wording of what was expected.
_FREQUENCY = arg_type(positive("Hz", "frequency"))


def _count(minimum: int, maximum: int | None = None) -> Callable[[str], int]:
    """An argparse type: a whole number in ``[minimum, maximum]``."""
    return arg_type(integer("1", "count", low=minimum, high=maximum))


#: The benchmark's default controllers (agents.benchmark.DEFAULT_CONTROLLERS, which a test holds
#: equal; spelt out here so that building the parser imports no controller).
DEFAULT_CONTROLLER_NAMES = ("passive", "pid", "phase", "fxlms", "resonant", "ppo", "ppo-suite", "oracle")
#: the most seeds a benchmark takes (each is a full episode per scenario, plant and controller)
SEEDS_MAX = 100


def _rig_setting(key: str) -> Callable[[str], object]:
    """An argparse type checking like the RigSettings field ``key``."""
    from .rig import RigSettings

    return arg_type(field_spec(RigSettings, key))


def _text(text: str) -> str:
    """An argparse type: a name or path, not empty nor blank (an empty option is a slip, never
    "the default" nor the current folder)."""
    if not text.strip():
        raise argparse.ArgumentTypeError(f"got {text!r}, expected a name or a path (not empty)")
    return text


def _file_name(option: str, path: str, suffixes: tuple[str, ...]) -> Path:
    """``path`` if it ends in one of ``suffixes`` (any case), else a ConfigError naming ``option``."""
    if Path(path).suffix.lower() not in suffixes:
        raise ConfigError(f"{option}: got {path!r}, expected a file name ending in {' or '.join(suffixes)}")
    return Path(path)


def _distinct(inputs: dict[str, object], outputs: dict[str, object], folders: Sequence[str] = ()) -> None:
    """:func:`mount_env.files.check_distinct` as a ConfigError naming the output's option."""
    try:
        check_distinct(inputs, outputs, folders)
    except OSError as exc:
        raise ConfigError(f"{exc.filename}: {exc.strerror}") from None


def _shipped_policies() -> list[str]:
    """The shipped policies' folder names (each a controller name), found without importing
    agents (``--help`` stays quick)."""
    import importlib.util

    spec = importlib.util.find_spec("agents")
    folder = Path(spec.origin).parent / "policies" if spec is not None and spec.origin else None
    if folder is None or not folder.is_dir():
        return []
    return sorted(p.name for p in folder.iterdir() if (p / "run.yaml").is_file())


def _names(option: str, text: str, shipped: Path | None = None, suffix: str = "") -> list[str]:
    """The comma-separated names of ``option``: none empty, none twice. Twice is also two
    spellings of one file or folder (``run`` and ``run/``; a shipped name and its path, when
    the names are looked up as ``shipped / (name + suffix)``)."""
    items = [t.strip() for t in text.split(",")]
    expected = "expected a comma-separated list of names, e.g. idle,runup, none empty and none twice"
    if not any(items):
        raise ConfigError(f"{option}: got {text!r}, no name; {expected}")
    if not all(items):
        raise ConfigError(f"{option}: got {text!r}, item {items.index('') + 1} is empty; {expected}")
    seen: dict[object, str] = {}
    for t in items:
        where = file_identity(t) or (file_identity(shipped / (t + suffix)) if shipped is not None else None)
        for key in (("name", t), ("file", where)):
            if key[1] is not None and key in seen:
                same = f"{t!r} twice" if seen[key] == t else f"{seen[key]!r} and {t!r} name the same"
                raise ConfigError(f"{option}: got {text!r}, {same}; {expected}")
        seen[("name", t)] = t
        if where is not None:
            seen[("file", where)] = t
    return items


def _capped_workers(workers: int, say: Callable[[str], None]) -> int:
    """``--workers`` at most the CPU count (more processes than cores only cost memory), saying so."""
    cpus = os.cpu_count() or 1
    if workers > cpus:
        say(f"--workers {workers}: this machine has {cpus} CPU(s); using {cpus}")
        return cpus
    return workers


def _progress(command: str) -> Callable[[str], None]:
    """Progress lines of a long command, on stderr (stdout keeps the results)."""

    def say(msg: str) -> None:
        print(f"[{command}] {msg}", file=sys.stderr, flush=True)

    return say


# ------------------------------------------------------------------------- stiffness


def _cmd_stiffness(args: argparse.Namespace) -> int:
    from .model import dynamic_stiffness
    from .params import MountParams

    if not args.fmax > args.fmin:
        raise ConfigError(f"--fmax: got {args.fmax!r}, expected more than --fmin = {args.fmin!r} (Hz)")
    _distinct({"--params": args.params}, {"--plot": args.plot})
    if args.plot is not None:
        _file_name("--plot", args.plot, (".png",))
        refuse_unwritable("--plot", args.plot)
    params = MountParams.from_yaml(args.params)
    space = np.geomspace if args.log else np.linspace
    f = space(args.fmin, args.fmax, args.n)
    with np.errstate(all="ignore"):  # an overflow is reported below, in one line
        K, loss = dynamic_stiffness(params, f)
    check_finite_output("stiffness", f=f, K=K, loss_deg=loss)
    if args.plot:
        from .plots import plot_stiffness

        plot_stiffness(args.plot, f, [(str(args.params), K, loss)])
    if args.json:
        print(json.dumps({"f": f.tolist(), "K": K.tolist(), "loss_deg": loss.tolist()}))
    else:
        print(f"# dynamic stiffness of {args.params}")
        print(f"{'f [Hz]':>10} {'K [N/mm]':>10} {'loss [deg]':>11}")
        for fi, Ki, li in zip(f, K, loss, strict=True):
            print(f"{fi:10.3f} {Ki / 1e3:10.3f} {li:11.3f}")
    return 0


# ------------------------------------------------------------------------- rig


def _cmd_rig(args: argparse.Namespace) -> int:
    from .params import ActuatorParams, MountParams, NonlinearParams
    from .rig import RigSettings, run_rig, save_rig_record

    settings = RigSettings(
        excitation=args.excitation,
        duration=args.duration,
        rate=args.rate,
        snr_db=args.snr_db,
        seed=args.seed,
        preload=args.preload,
    )
    mount = MountParams.from_yaml(args.params)
    actuator = ActuatorParams.from_yaml(args.actuator)
    nonlinear = NonlinearParams.from_yaml(args.nonlinear)
    from .rig import sidecar_path

    out = Path(args.out)
    _distinct({"--params": args.params, "--actuator": args.actuator, "--nonlinear": args.nonlinear},
              {"--out": out, "--out's truth file": sidecar_path(out)})
    _file_name("--out", args.out, (".csv",))
    refuse_unwritable("--out", out)
    refuse_unwritable("--out's truth file", sidecar_path(out))
    with np.errstate(all="ignore"):  # an overflow is refused below, in one line naming the inputs
        rec = run_rig(settings, mount, actuator, nonlinear)
    check_finite_output(f"rig of --params {args.params}, --actuator {args.actuator}, --nonlinear {args.nonlinear}",
                        **{f"column {k!r}": v for k, v in rec.columns.items() if k in ("t", "x", "F_T")})
    side = save_rig_record(rec, out)
    n = rec.columns["t"].size
    print(
        f"wrote {out} ({n} samples, {settings.duration:g} s at {settings.rate:g} Hz, "
        f"{settings.excitation}, SNR {settings.snr_db:g} dB) and {side}",
        file=sys.stderr,
    )
    return 0


# ------------------------------------------------------------------------- identify


def _cmd_identify(args: argparse.Namespace) -> int:
    from .estimation.identify import MIN_SAMPLES, identify
    from .params import MountParams
    from .records import read_record

    out = Path(args.out)
    _distinct({"DATA": args.data, "--known": args.known}, {"--out": out, "--report": args.report}, ("--report",))
    _file_name("--out", args.out, (".yaml", ".yml"))
    refuse_unwritable("--out", out)
    refuse_unwritable("--report", args.report, folder=True)
    initial = MountParams.from_partial_yaml(
        args.known, required=MountParams.KNOWN, defaults=MountParams.from_yaml("nominal")
    )
    record = read_record(args.data, min_samples=MIN_SAMPLES)

    say = _progress("identify")
    result = identify(record, initial, method=args.method, progress=say)
    with outputs_together():  # the report and the result appear together, or neither does
        if args.report:
            from .estimation.report import write_report

            say(f"writing report to {args.report}")
            write_report(result, args.report)
        result.save(out)
    say(f"wrote {out}")
    _print_result(result)
    return 0


def _print_result(result) -> None:
    print(f"# {result.method} identification of {result.record}; fit error {result.fit_error:.2%}")
    print(f"{'param':<6} {'estimate':>12} {'1-sigma':>11} {'rel':>8} {'initial':>12}  note")
    for name, sigma in result.sigma.items():
        value = getattr(result.mount, name)
        note = "not determined by this record" if name in result.undetermined else ""
        print(
            f"{name:<6} {value:12.6g} {sigma:11.3g} {sigma / value:8.2%} "
            f"{getattr(result.initial, name):12.6g}  {note}"
        )
    for line in result.notes:
        print(f"note: {line}")


# ------------------------------------------------------------------------- benchmark


def _cmd_benchmark(args: argparse.Namespace) -> int:
    from agents.benchmark import (
        POLICIES,
        check_inputs,
        check_model,
        markdown_table,
        run_benchmark,
        write_json,
        write_plots,
    )
    from agents.plants import resolve_plants, write_member_files
    from agents.suite import suite_scores, suite_table

    say = _progress("benchmark")
    scenarios = _names("--scenarios", args.scenarios, config_dir() / "scenarios", ".yaml")
    controllers = _names("--controllers", args.controllers, POLICIES)
    check_model(args.model)
    plants = resolve_plants(args.plant, args.nonlinear)
    family_dir = _family_dir(args) if any(p.member is not None for p in plants) else None
    refuse_unwritable("--plant's member files", family_dir, folder=True)  # the folder named, not one of its files
    outputs = _benchmark_outputs(args, scenarios, plants, family_dir)
    for option, target in outputs.items():  # --json, --plots and each file the folders will hold
        refuse_unwritable(option, target, option == "--plots")
    _distinct(_benchmark_inputs(args, scenarios, controllers), outputs, ("--plots",))
    check_inputs(scenarios, controllers, plants, args.model)  # all refused before a line is said
    args.workers = _capped_workers(args.workers, say)
    results = run_benchmark(scenarios, controllers, args.seeds, plants, args.workers, progress=say,
                            ray_address=args.ray, model=args.model)
    check_finite_output("benchmark", **{k: [r[k] for r in results] for k in ("score_db", "rms_db", "order2_db",
                                                                             "duty")})
    suite = suite_scores(results)
    with outputs_together() as keep:
        if family_dir is not None:
            keep(*write_member_files(plants, family_dir))
        if args.json:
            write_json(args.json, results, suite)
            keep(Path(args.json))
        if args.plots:
            write_plots(args.plots, results, scenarios, controllers, args.plant, suite, written=keep)
    for p in keep.paths:
        say(f"wrote {p}")
    model = args.model or "the shipped identified mount"
    print(f"# benchmark: designed on {model}, scored on {args.plant}, {args.seeds} seed(s); each scenario's "
          "metric over its window")
    if suite:
        print(suite_table(results, suite, controllers))
        print()
    print(markdown_table(results))
    return 0


def _benchmark_inputs(args: argparse.Namespace, scenarios: list[str], controllers: list[str]) -> dict[str, object]:
    """The files a benchmark reads, by the option that names them (for :func:`_distinct`)."""
    from agents.benchmark import CONTROLLERS

    inputs: dict[str, object] = {"--model": args.model, "--plant": args.plant, "--nonlinear": args.nonlinear}
    inputs.update({f"--scenarios {s}": s for s in scenarios})
    for c in controllers:
        if c not in CONTROLLERS and Path(c).is_dir():  # a policy folder: every file in it (and its RL Zoo folder's)
            inputs.update({f"--controllers {p}": p for p in Path(c).rglob("*") if p.is_file()})
    return inputs


def _benchmark_outputs(args: argparse.Namespace, scenarios: list[str], plants: list, family_dir: Path | None
                       ) -> dict[str, object]:
    """The files a benchmark writes, by the option that makes them."""
    from agents.benchmark import SUMMARY_PLOTS, trace_plot_name

    outputs: dict[str, object] = {"--json": args.json, "--plots": args.plots}
    if args.plots:
        names = [trace_plot_name(s) for s in scenarios] + list(SUMMARY_PLOTS)
        outputs.update({f"--plots {n}": Path(args.plots) / n for n in names})
    if family_dir is not None:
        outputs.update({f"--plant's member file {p.member.name}.yaml": family_dir / f"{p.member.name}.yaml"
                        for p in plants if p.member is not None})
    return outputs


def _family_dir(args: argparse.Namespace) -> Path:
    """Where a family's member files go: beside the JSON, else in the plots folder."""
    if args.json:
        return Path(args.json).resolve().parent / "family"
    if args.plots:
        return Path(args.plots) / "family"
    raise ConfigError("--plant family:N: the member files are written beside the results; give --json or --plots")


# ------------------------------------------------------------------------- train / evaluate


def _cmd_train(args: argparse.Namespace) -> int:
    from agents.rl import parse_overrides, train

    if args.scenario is not None:  # a list draws each episode's: a name twice would weigh it double unseen
        _names("--scenario", args.scenario, config_dir() / "scenarios", ".yaml")
    if args.seeds is not None:
        return _train_study(args)
    for option, value in (("--workers", args.workers), ("--ray", args.ray), ("--eval-seeds", args.eval_seeds),
                          ("--plant", args.plant), ("--resume", args.resume or None)):
        if value is not None:
            raise ConfigError(f"{option}: applies to a training study over seeds; give --seeds too (e.g. --seeds 0-4)")
    train(args.algo, args.env, args.timesteps, args.out, scenario=args.scenario,
          n_envs=args.n_envs, seed=0 if args.seed is None else args.seed, progress=_progress("train"),
          overrides=parse_overrides(args.hyperparams), eval_every=args.eval_every,
          eval_episodes=args.eval_episodes, conf=args.conf, init_from=args.init_from)
    return 0


def _train_study(args: argparse.Namespace) -> int:
    """``train --seeds``: every seed trained into ``--out/seed-<s>/``, scored on the suite, summarised."""
    from agents.rl import parse_overrides
    from agents.rl.hyperparams import training_env_kwargs, training_hyperparams
    from agents.rl.study import check_study, parse_seeds, run_study, summary_markdown
    from agents.rl.training import check_apart
    from agents.rl.warm_start import check_init_from

    say = _progress("train")
    seeds = parse_seeds(args.seeds)
    if args.ray is not None and args.workers is not None:
        raise ConfigError("--workers: not with --ray (the cluster's CPUs run the seeds, one task each)")
    overrides = parse_overrides(args.hyperparams)
    # refused here, before any process starts and before a line is said, as each seed's training would refuse them
    hp = training_hyperparams(args.algo, args.env, overrides, args.timesteps, args.n_envs, args.conf)
    training_env_kwargs(args.env, hp, args.scenario)
    eval_seeds = 3 if args.eval_seeds is None else args.eval_seeds
    _distinct({"--init-from": args.init_from}, {"--out": args.out}, ("--out",))  # (a link to it, too)
    check_apart(args.out, args.init_from)
    if args.init_from is not None:  # (as each seed's training would, after the study's first lines)
        check_init_from(args.init_from, args.algo, args.env, hp.frame_stack, hp.residual)
    check_study(args.algo, args.env, seeds, args.out, workers=args.workers or 1, eval_seeds=eval_seeds,
                plant=args.plant or "model", resume=args.resume)
    workers = _capped_workers(args.workers or 1, say)
    summary = run_study(
        args.algo, args.env, seeds, args.out, workers=workers, ray_address=args.ray,
        eval_seeds=eval_seeds, plant=args.plant or "model", progress=say,
        timesteps=args.timesteps, scenario=args.scenario, n_envs=args.n_envs,
        overrides=overrides, eval_every=args.eval_every, eval_episodes=args.eval_episodes, conf=args.conf,
        resume=args.resume, init_from=args.init_from,
    )
    print(summary_markdown(summary), end="")
    return 0


def _cmd_evaluate(args: argparse.Namespace) -> int:
    from agents.benchmark import check_episodes, check_plays, score_episode
    from agents.plants import resolve_plants
    from agents.rl import RLController

    from .scenarios import load_scenario

    try:  # the scenario and the plant first: they are refused before the policy loads
        load_scenario(args.scenario)
    except ConfigError as e:
        raise ConfigError(f"--scenario: {e}") from None
    plant = resolve_plants(args.plant)[0]
    check_episodes([args.scenario], [plant])
    ctrl = RLController(args.run)
    check_plays(ctrl, args.scenario, plant)  # before a line is said
    say = _progress("evaluate")
    if ctrl.trained_env_kwargs:
        kept = f" with its {ctrl.scoring_env_kwargs}" if ctrl.scoring_env_kwargs else ""
        say(f"trained with env arguments {ctrl.trained_env_kwargs}; scored in the standard env{kept}")
    rows = []
    for seed in range(args.episodes):
        rows.append(score_episode(ctrl, seed, args.scenario, plant))
        say(f"seed {seed}: {rows[-1]['rms_db']:.1f} dB RMS, {rows[-1]['order2_db']:.1f} dB 2nd order")
    rms = [r["rms_db"] for r in rows]
    o2 = [r["order2_db"] for r in rows]
    print(f"{ctrl.algo} from {args.run} on {args.scenario} ({args.plant}): RMS {np.mean(rms):.1f} +/- "
          f"{np.std(rms):.1f} dB, 2nd order {np.mean(o2):.1f} +/- {np.std(o2):.1f} dB over {len(rows)} episodes")
    return 0


# ------------------------------------------------------------------------- parser


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is ONE line on stderr (no usage block), exit status 2."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {one_line(message)} (see '{self.prog} --help')\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="mount-env",
        description="Hydraulic engine mount with a pneumatic actuator: model, virtual rig, "
        "identification, Gymnasium environments and controllers.",
    )
    parser.add_argument("--version", action="version", version=f"mount-env {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    p = sub.add_parser(
        "stiffness",
        help="dynamic stiffness and loss angle of a mount (paper Fig. 9)",
        description="Dynamic stiffness |A(j 2 pi f)| [N/m] and loss angle arg A [deg].",
    )
    p.add_argument("--params", type=_text, default="nominal", help="mount YAML file or shipped name (default: nominal)")
    p.add_argument("--fmin", type=_FREQUENCY, default=1.0, help="lowest frequency, Hz (default 1)")
    p.add_argument("--fmax", type=_FREQUENCY, default=200.0, help="highest frequency, Hz (default 200)")
    p.add_argument("--n", type=_count(2, 100_000), default=200,
                   help="number of frequencies, 2 to 100000 (default 200)")
    p.add_argument("--log", action="store_true", help="log-spaced frequencies (default: linear)")
    p.add_argument("--json", action="store_true", help='print {"f": [...], "K": [...], "loss_deg": [...]}')
    p.add_argument("--plot", type=_text, metavar="FILE.png", help="draw stiffness and loss angle to a PNG")
    p.set_defaults(func=_cmd_stiffness)

    from .rig import RigSettings

    p = sub.add_parser(
        "rig",
        help="virtual test rig: write a record t,x,F_T (+ truth sidecar)",
        description="Simulate the rig: preloaded mount, shaker excitation, noisy sensors. "
        "Writes FILE.csv (t,x,F_T,p_a,u,x_1,x_2; s, m, N, Pa, 1, m, m) and FILE.truth.yaml.",
    )
    p.add_argument("--excitation", choices=field_spec(RigSettings, "excitation").choices, default="multisine")
    def within(key: str) -> str:  # the bounds the setting's spec refuses outside of, as the help says them
        spec = field_spec(RigSettings, key)
        return f"{spec.low:g} to {spec.high:g}"

    p.add_argument("--duration", type=_rig_setting("duration"), default=3.0,
                   help=f"seconds (default 3); {RigSettings().preroll:g} s are simulated before the record, "
                   f"and the two together at --rate make at most {MAX_SAMPLES:,} samples")
    p.add_argument("--rate", type=_rig_setting("rate"), default=10_000.0,
                   help=f"sample rate, Hz, {within('rate')} (default 10000)")
    p.add_argument(
        "--snr-db", type=_rig_setting("snr_db"), default=40.0,
        help=f"sensor SNR per channel, dB, {within('snr_db')} (default 40; inf: no noise)",
    )
    p.add_argument("--seed", type=_rig_setting("seed"), default=0, help="noise seed (default 0)")
    p.add_argument("--preload", type=_rig_setting("preload"), default=800.0, help="static preload, N (default 800)")
    p.add_argument("--params", type=_text, default="nominal",
                   help="true mount: YAML file or shipped name (default: nominal)")
    p.add_argument("--actuator", type=_text, default="pneumatic",
                   help="actuator YAML or shipped name (default: pneumatic)")
    p.add_argument(
        "--nonlinear", type=_text, default="off", help="nonlinear aspects: off, true, or a YAML file (default: off)"
    )
    p.add_argument("--out", type=_text, required=True, metavar="FILE.csv", help="record to write")
    p.set_defaults(func=_cmd_rig)

    p = sub.add_parser(
        "identify",
        help="identify c_1, c_2, k_1, k_2, k_p from a rig record by EKF",
        description="Identify the unknown mount parameters from a record t,x,F_T (s, m, N). "
        "Writes a complete mount parameter file with a 'sigma:' section.",
    )
    p.add_argument("data", type=_text, metavar="DATA.csv",
                   help="rig record with columns t,x,F_T (more numeric columns are ignored)")
    p.add_argument(
        "--known", type=_text, required=True, metavar="KNOWN.yaml",
        help="known k_r, A_p, A_1, A_2, m_1, m_2; unknown keys present are initial guesses "
        "(else the nominal values)",
    )
    p.add_argument(
        "--method", choices=("joint", "paper"), default="joint",
        help="joint: one EKF on x -> F_T plus output-error refinement (default); paper: the "
        "paper's per-orifice EKFs (needs x_1, x_2 columns, virtual-rig records only)",
    )
    p.add_argument("--out", type=_text, required=True, metavar="RESULT.yaml", help="result file to write")
    p.add_argument("--report", type=_text, metavar="DIR", help="write the report's PNG figures here")
    p.set_defaults(func=_cmd_identify)

    p = sub.add_parser(
        "benchmark",
        help="compare valve controllers against the passive mount (dB table, JSON, plots)",
        description="Run every scenario x plant x controller x seed; print per plant the dB on each "
        "scenario's metric against passive and the suite score (share of the oracle, 95 %% interval), "
        "then the RMS and 2nd-order reductions.",
    )
    p.add_argument("--scenarios", type=_text, default=",".join(DEFAULT_SUITE),
                   help=f"comma-separated scenario names or paths (default: the suite, {','.join(DEFAULT_SUITE)})")
    p.add_argument(
        "--controllers", type=_text, default=",".join(DEFAULT_CONTROLLER_NAMES),
        help="comma-separated names: passive, pid, phase, fxlms, fxlms-onoff, resonant, oracle; the shipped "
        f"policies ppo, sac, {', '.join(_shipped_policies())}; or folders of trained policies "
        f"(default: {','.join(DEFAULT_CONTROLLER_NAMES)})",
    )
    p.add_argument("--seeds", type=_count(1, SEEDS_MAX), default=3,
                   help=f"seeds per scenario and controller (default 3, at most {SEEDS_MAX})")
    p.add_argument("--model", type=_text, metavar="M", default=None,
                   help="the mount controllers (and the observer) are designed on: a mount file or an identify "
                   "result (default: the shipped identified mount)")
    p.add_argument("--plant", type=_text, metavar="P", default="model",
                   help="scored on: model (default), identified, true, a mount FILE, or family:N (N held-out "
                   "plants; their files are written beside the results)")
    p.add_argument("--nonlinear", type=_text, metavar="NL", default=None,
                   help="nonlinear aspects of a plant FILE: off (default), true or a file")
    p.add_argument("--workers", type=_count(1), default=2, help="worker processes (default 2)")
    p.add_argument("--json", type=_text, metavar="FILE", help="write the results as JSON")
    p.add_argument("--plots", type=_text, metavar="DIR", help="write PNG plots here")
    p.add_argument(
        "--ray", type=_text, metavar="ADDRESS",
        help="run the episodes on a Ray cluster at ADDRESS ('local': start one here); needs the [ray] extra",
    )
    p.set_defaults(func=_cmd_benchmark)

    p = sub.add_parser(
        "train",
        help="train an RL valve controller (stable-baselines3) on the batched env",
        description="Train with the RL-Zoo-style hyperparameters of configs/hyperparams/<algo>.yml; "
        "prints progress; saves model.zip, vecnormalize.pkl and run.yaml into --out. With --seeds, a study: "
        "one such folder per seed in --out, each policy scored on the suite, and a summary over the seeds.",
    )
    p.add_argument("--algo", type=_text, default="ppo", help="ppo or sac (default ppo)")
    p.add_argument("--env", type=_text, default="mount_env/HydroMount-v0", help="registered env id")
    p.add_argument("--timesteps", type=_count(1), default=None, help="training steps (default: the YAML's n_timesteps)")
    p.add_argument("--scenario", type=_text, default=None,
                   help="scenario, or several joined by commas (idle,idle-load,runup: each episode draws one); "
                   "default: the YAML entry's, else idle")
    p.add_argument("--conf", type=_text, default=None, metavar="NAME|FILE",
                   help="hyperparameter file: a name in configs/hyperparams/ (ppo-suite) or a path "
                   "(default: <algo>.yml)")
    p.add_argument("--n-envs", type=_count(1), default=None, help="parallel envs (default: the YAML's n_envs)")
    seeds = p.add_mutually_exclusive_group()
    # below 2**32: numpy's legacy seeding, which SB3 uses, takes no more
    # default None, not 0: argparse takes a value that *is* the default for no value at all, so
    # "--seed 0 --seeds 0-1" would pass the exclusive group (small ints are one object)
    seeds.add_argument("--seed", type=_count(0, 2**32 - 1), default=None,
                       help="the training's seed, 0 to 2^32 - 1 (default 0)")
    seeds.add_argument(
        "--seeds", metavar="RANGE", default=None,
        help="a training study: train each seed (0-4, 0,2,5, 0-2,7; at most 100) into --out/seed-<s>/, score "
        "each policy on the suite beside fxlms and the oracle, and write --out/summary.json and summary.md",
    )
    p.add_argument(
        "--hyperparams", nargs="+", action="extend", metavar="KEY=VALUE",
        help="override keys of the YAML's entry (Python literals), e.g. learning_rate=1e-4 n_epochs=10 "
             "(given twice, the items add up; a key twice is refused)",
    )
    p.add_argument(
        "--eval-every", type=_count(0), default=None, metavar="N",
        help="evaluate every N steps and keep the best policy (default: 20 times a run, "
        "at least 50,000 steps apart; 0: keep the last policy)",
    )
    p.add_argument("--eval-episodes", type=_count(1, SEEDS_MAX), default=4, metavar="K",
                   help=f"deterministic episodes per evaluation (default 4, at most {SEEDS_MAX})")
    p.add_argument("--out", type=_text, required=True, metavar="DIR",
                   help="the run folder (with --seeds: the study folder)")
    p.add_argument("--init-from", type=_text, default=None, metavar="DIR",
                   help="start from this run folder's policy and normalisation (same algo, env and hidden layers; "
                   "more frames or observation rows start with zero weights; RL Zoo's --trained-agent), "
                   "e.g. agents/policies/ppo-idle")
    p.add_argument("--resume", action="store_true",
                   help="with --seeds: keep the seeds whose folder in --out holds a complete run of this algo and "
                   "env (an interrupted study goes on: they are scored, not trained again)")
    p.add_argument("--workers", type=_count(1), default=None, metavar="K",
                   help="with --seeds: seeds trained at a time, in worker processes (default 1; at most the "
                   "CPU count)")
    p.add_argument("--ray", type=_text, metavar="ADDRESS", default=None,
                   help="with --seeds: train and score as tasks on the Ray cluster at ADDRESS ('local': start one "
                   "here); needs the [ray] extra")
    p.add_argument("--eval-seeds", type=_count(1, SEEDS_MAX), default=None, metavar="N",
                   help=f"with --seeds: episodes per scenario each policy is scored on (default 3, at most "
                   f"{SEEDS_MAX})")
    p.add_argument("--plant", type=_text, metavar="P", default=None,
                   help="with --seeds: the plant the policies are scored on, as benchmark's --plant (default model)")
    p.set_defaults(func=_cmd_train)

    p = sub.add_parser("evaluate", help="score a trained controller against the passive mount")
    p.add_argument("run", type=_text, metavar="DIR",
                   help="a folder written by mount-env train, or an RL Zoo run folder")
    p.add_argument("--episodes", type=_count(1, SEEDS_MAX), default=3,
                   help=f"episodes scored (default 3, at most {SEEDS_MAX})")
    p.add_argument("--scenario", type=_text, default="idle")
    p.add_argument("--plant", choices=("identified", "true"), default="identified")
    p.set_defaults(func=_cmd_evaluate)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except MountEnvError as exc:
        print(f"mount-env {args.command}: error: {one_line(str(exc))}", file=sys.stderr)
        return 2
    except OSError as exc:  # e.g. an output folder that cannot be written
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"mount-env {args.command}: error: {one_line(where + str(exc.strerror or exc))}", file=sys.stderr)
        return 2


def one_line(message: str) -> str:
    """``message`` with its line breaks and other control characters written as escapes
    (``\\n``): a value the user gave may hold them, and an error is one line."""
    return "".join(c if c.isprintable() or c == " " else repr(c)[1:-1] for c in message)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
