"""Benchmark plots (matplotlib ``Figure`` objects, no pyplot state): one PNG per kind, one panel per scenario.

``time_boxplots``, ``length_boxplots``: distributions over successful runs.
``success_bars``: success rate with Wilson 95% error bars. ``cost_over_time``:
median best path length over time (with the interquartile band) of the
optimizing planners. ``scaling_plots``: success, time and length against the
number of disks.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from motionlab.geometry.errors import InputError
from motionlab.scenarios.benchmark.stats import ConfigSummary
from motionlab.scenarios.benchmark.record import RunRecord

DPI = 90


def _ordered(items: Sequence[str]) -> list[str]:
    return list(dict.fromkeys(items))


def _panels(count: int, title: str) -> tuple[Figure, list[Axes]]:
    columns = min(count, 3)
    rows = math.ceil(count / columns)
    fig = Figure(figsize=(4.2 * columns, 3.4 * rows))
    axes = fig.subplots(rows, columns, squeeze=False)
    flat = list(axes.ravel())
    for ax in flat[count:]:
        ax.set_visible(False)
    fig.suptitle(title)
    return fig, flat[:count]


def _save(fig: Figure, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    return path


def _boxplots(records: Sequence[RunRecord], value: Callable[[RunRecord], float], ylabel: str, title: str, path: Path, log: bool) -> Path:
    scenarios = _ordered([r.scenario for r in records])
    configs = _ordered([r.config for r in records])
    fig, axes = _panels(len(scenarios), title)
    for ax, scenario in zip(axes, scenarios):
        data = [
            [value(r) for r in records if r.scenario == scenario and r.config == c and r.solved and math.isfinite(value(r))]
            for c in configs
        ]
        positions = [i for i, d in enumerate(data) if d]
        if positions:
            ax.boxplot([data[i] for i in positions], positions=positions, widths=0.6)
        for i, d in enumerate(data):
            if not d:
                ax.text(i, 0.5, "no\nsolution", transform=ax.get_xaxis_transform(), ha="center", va="center", color="0.4", fontsize=8)
        ax.set_xticks(range(len(configs)), configs, rotation=25, ha="right", fontsize=8)
        ax.set_xlim(-0.6, len(configs) - 0.4)
        if log and positions:
            ax.set_yscale("log")
        ax.set_title(scenario, fontsize=10)
        ax.set_ylabel(ylabel)
        ax.grid(axis="y", alpha=0.3)
    return _save(fig, path)


def time_boxplots(records: Sequence[RunRecord], path: Path) -> Path:
    """Box plots of the time to the first solution (s, log scale) per configuration."""
    return _boxplots(records, lambda r: r.time_to_first_solution_s, "time to first solution (s)", "Planning time (solved runs)", path, log=True)


def length_boxplots(records: Sequence[RunRecord], path: Path) -> Path:
    """Box plots of the final path length per configuration."""
    return _boxplots(records, lambda r: r.length, "path length", "Path length (solved runs)", path, log=False)


def success_labels(scenario: str, rows: Sequence[ConfigSummary]) -> tuple[str, list[str]]:
    """The title and bar labels of one scenario's success panel: the run count in the title when every
    configuration has the same, else beside each configuration (a resumed or merged sweep can differ)."""
    counts = {s.runs for s in rows}
    if len(counts) == 1:
        return f"{scenario} (n = {counts.pop()})", [s.config for s in rows]
    return scenario, [f"{s.config} (n = {s.runs})" for s in rows]


def success_bars(summaries: Sequence[ConfigSummary], path: Path) -> Path:
    """Success rate (%) per configuration with Wilson 95% interval error bars."""
    scenarios = _ordered([s.scenario for s in summaries])
    fig, axes = _panels(len(scenarios), "Success rate with Wilson 95% intervals")
    for ax, scenario in zip(axes, scenarios):
        rows = [s for s in summaries if s.scenario == scenario]
        rate = np.array([100 * s.success_rate for s in rows])
        low = np.array([100 * s.success_interval[0] for s in rows])
        high = np.array([100 * s.success_interval[1] for s in rows])
        x = np.arange(len(rows))
        ax.bar(x, rate, color="tab:blue", alpha=0.75)
        errors = np.clip([rate - low, high - rate], 0.0, None)  # rounding may put the rate a hair outside
        ax.errorbar(x, rate, yerr=errors, fmt="none", ecolor="black", capsize=4)
        title, labels = success_labels(scenario, rows)
        ax.set_xticks(x, labels, rotation=25, ha="right", fontsize=8)
        ax.set_ylim(0, 105)
        ax.set_ylabel("success (%)")
        ax.set_title(title, fontsize=10)
        ax.grid(axis="y", alpha=0.3)
    return _save(fig, path)


def _step_values(samples: Sequence[tuple[float, float]], grid: np.ndarray) -> np.ndarray:
    """Best cost at each grid time (inf before the first solution)."""
    out = np.full(len(grid), np.inf)
    if samples:
        times = np.array([t for t, _ in samples])
        costs = np.array([c for _, c in samples])
        index = np.searchsorted(times, grid, side="right") - 1
        out[index >= 0] = costs[index[index >= 0]]
    return out


def cost_quartiles(rows: Sequence[RunRecord], points: int = 200) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The time grid (s) and, per configuration, the (3, points) quartiles of the best path length on it.

    The grid runs from 0 to the latest moment a run's best cost is known: its
    budget, or its last progress sample when that came later (a full-budget
    PRM*'s only sample is read as its solve ends, a few ms past the budget).
    An unsolved run counts as infinitely long; a quartile that is infinite is NaN.

    Raises
    ------
    InputError
        If ``rows`` is empty.
    """
    if not rows:
        raise InputError("rows: expected at least one run record, got none")
    end = max(max(r.time_limit_s for r in rows), max((r.progress[-1][0] for r in rows if r.progress), default=0.0))
    grid = np.linspace(0.0, end, points)
    quartiles = {}
    for config in _ordered([r.config for r in rows]):
        curves = np.array([_step_values(r.progress, grid) for r in rows if r.config == config])
        q = np.percentile(curves, [25, 50, 75], axis=0, method="inverted_cdf")
        q[~np.isfinite(q)] = np.nan
        quartiles[config] = q
    return grid, quartiles


def cost_over_time(records: Sequence[RunRecord], path: Path) -> Path | None:
    """Median and quartiles of the best path length over time, optimizing configurations only.

    Statistics are over all runs, an unsolved run counting as infinitely long,
    so each curve is non-increasing and appears once enough runs have a path
    (the median once half of them do); a ring marks each median at the end, so
    a configuration whose cost is known only then (full-budget PRM*) shows too.
    Returns None if no run is optimizing.
    """
    optimizing = [r for r in records if r.optimizing]
    if not optimizing:
        return None
    scenarios = _ordered([r.scenario for r in optimizing])
    fig, axes = _panels(len(scenarios), "Best path length before shortcutting: median and IQR over all runs")
    for ax, scenario in zip(axes, scenarios):
        grid, quartiles = cost_quartiles([r for r in optimizing if r.scenario == scenario])
        drawn = False
        for order, (config, q) in enumerate(quartiles.items()):
            (line,) = ax.plot(grid, q[1], label=config)
            ring = max(4, 11 - 3 * order)  # rings of shrinking size, so equal medians all show
            ax.plot(grid[-1:], q[1][-1:], marker="o", markersize=ring, markerfacecolor="none", color=line.get_color())
            ax.fill_between(grid, q[0], q[2], color=line.get_color(), alpha=0.2)
            drawn = drawn or bool(np.isfinite(q[2]).any())
        if not drawn:
            ax.text(0.5, 0.5, "no solution", transform=ax.transAxes, ha="center", va="center", color="0.4")
        ax.set_xlim(0.0, 1.02 * grid[-1])  # room for the end rings
        ax.set_title(scenario, fontsize=10)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("best path length")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    return _save(fig, path)


def scaling_plots(summaries: Sequence[ConfigSummary], disk_counts: dict[str, int], path: Path) -> Path:
    """Success rate, median time and median length against the number of disks, one line per configuration.

    ``disk_counts`` maps each summary's scenario name to its number of disks.
    """
    fig = Figure(figsize=(13, 3.6))
    axes = fig.subplots(1, 3)
    for config in _ordered([s.config for s in summaries]):
        rows = sorted((s for s in summaries if s.config == config), key=lambda s: disk_counts[s.scenario])
        n = np.array([disk_counts[s.scenario] for s in rows])
        rate = np.array([100 * s.success_rate for s in rows])
        low = np.array([100 * s.success_interval[0] for s in rows])
        high = np.array([100 * s.success_interval[1] for s in rows])
        (line,) = axes[0].plot(n, rate, marker="o", label=config)
        axes[0].fill_between(n, low, high, color=line.get_color(), alpha=0.15)
        axes[1].plot(n, [s.time.median for s in rows], marker="o", color=line.get_color())
        axes[2].plot(n, [s.length.median for s in rows], marker="o", color=line.get_color())
    labels = ("success (%) with Wilson 95%", "median time to first solution (s)", "median path length")
    for ax, label in zip(axes, labels):
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_xlabel("number of disks N")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].set_ylim(0, 105)
    axes[1].set_yscale("log")
    axes[0].legend(fontsize=8)
    fig.suptitle("N-disk scaling")
    return _save(fig, path)
