"""One score per controller and plant: its dB as a share of the oracle's, over the suite.

Per episode (scenario, seed, plant) a controller's reduction on the scenario's metric
(``score_db``) is divided by the oracle's on the very same episode: ``pct_oracle =
100 score_db / score_db(oracle)``. The **suite score** of a controller on a plant group (a
``--plant`` spec: one plant, or the N plants of ``family:N``) is the mean over the suite's
scenarios of the mean over that scenario's episodes (seeds, and family members). Its 95 %
interval is a stratified bootstrap, as rliable computes one (Agarwal et al., NeurIPS 2021):
the episodes of each scenario are resampled with replacement within the scenario, and the
statistic recomputed, by :func:`scipy.stats.bootstrap` (percentile method, 2,000 resamples,
fixed random state so that the same results give the same interval).
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Iterable

import numpy as np
from scipy import stats

__all__ = ["add_percent_of_oracle", "interval", "suite_scores", "suite_table", "ORACLE"]

ORACLE = "oracle"
N_RESAMPLES = 2000


def _episode(r: dict) -> tuple:
    return r["scenario"], r["seed"], r["plant"]


def add_percent_of_oracle(rows: list[dict]) -> list[dict]:
    """Each row with ``pct_oracle`` (None where the episode has no oracle row, or the oracle
    gained nothing there to divide by)."""
    oracle = {_episode(r): r["score_db"] for r in rows if r["controller"] == ORACLE}
    out = []
    for r in rows:
        o = oracle.get(_episode(r))
        pct = 100.0 * r["score_db"] / o if o is not None and o > 0 else None
        out.append({**r, "pct_oracle": pct})
    return out


def interval(samples: list[np.ndarray]) -> tuple[float, float]:
    """95 % interval of the mean over strata of their means: each stratum (array) resampled
    within itself (percentile bootstrap, fixed random state); NaN when a stratum has fewer
    than two values. One stratum gives the plain bootstrap interval of its mean."""
    if any(s.size < 2 for s in samples):
        return math.nan, math.nan  # one episode in a scenario: no spread to resample

    def statistic(*xs: np.ndarray, axis: int = -1) -> np.ndarray:
        return np.mean([x.mean(axis=axis) for x in xs], axis=0)

    res = stats.bootstrap(tuple(samples), statistic, n_resamples=N_RESAMPLES, confidence_level=0.95,
                          method="percentile", vectorized=True, random_state=np.random.default_rng(0))
    return float(res.confidence_interval.low), float(res.confidence_interval.high)


def suite_scores(rows: list[dict]) -> dict[str, dict[str, dict]]:
    """``{plant group: {controller: {"score", "ci": [lo, hi], "per_scenario": {s: mean},
    "episodes"}}}`` from rows with ``pct_oracle`` (see the module docstring). Controllers
    without an oracle to compare with are left out."""
    groups: dict[str, dict[str, dict[str, list[float]]]] = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))
    for r in rows:
        if r.get("pct_oracle") is not None:
            groups[r.get("plant_group", r["plant"])][r["controller"]][r["scenario"]].append(r["pct_oracle"])
    out: dict[str, dict[str, dict]] = {}
    for group, ctrls in groups.items():
        out[group] = {}
        for ctrl, per in ctrls.items():
            samples = [np.asarray(v, dtype=float) for _, v in sorted(per.items())]
            score = float(np.mean([s.mean() for s in samples]))
            lo, hi = interval(samples)
            out[group][ctrl] = {
                "score": score, "ci": [None, None] if math.isnan(lo) else [lo, hi],  # JSON has no NaN
                "per_scenario": {s: float(np.mean(v)) for s, v in sorted(per.items())},
                "episodes": int(sum(s.size for s in samples)),
            }
    return out


def _fmt(values: Iterable[float]) -> str:
    v = np.asarray(list(values), dtype=float)
    return f"{v.mean():.1f} +/- {v.std():.1f}" if v.size else "-"


def suite_table(rows: list[dict], suite: dict, controllers: list[str]) -> str:
    """Markdown: per plant group, the scenario's metric (mean +/- std over its episodes) per
    scenario and controller, then the suite-score row with its 95 % interval."""
    parts = []
    for group in sorted({r.get("plant_group", r["plant"]) for r in rows}):
        sel = [r for r in rows if r.get("plant_group", r["plant"]) == group]
        scenarios = list(dict.fromkeys(r["scenario"] for r in sel))
        head = "| scenario (metric) | " + " | ".join(controllers) + " |"
        lines = [f"**plant: {group}** (dB on each scenario's metric, mean +/- std over episodes)", "",
                 head, "|" + "---|" * (len(controllers) + 1)]
        for s in scenarios:
            metric = next((r.get("metric", "rms") for r in sel if r["scenario"] == s), "rms")
            cells = [_fmt(r["score_db"] for r in sel if r["scenario"] == s and r["controller"] == c)
                     for c in controllers]
            lines.append(f"| {s} ({metric}) | " + " | ".join(cells) + " |")
        cells = []
        for c in controllers:
            entry = suite.get(group, {}).get(c)
            if entry is None:
                cells.append("-")
            else:
                lo, hi = entry["ci"]
                ci = "" if lo is None else f" [{lo:.0f}, {hi:.0f}]"
                cells.append(f"**{entry['score']:.0f} %**{ci}")
        lines.append("| suite score (% of oracle, 95 % CI) | " + " | ".join(cells) + " |")
        parts.append("\n".join(lines))
    return "\n\n".join(parts)
