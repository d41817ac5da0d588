#!/usr/bin/env python3
"""Plots of a batch for `sectornav report`: reads DIR/runs.jsonl (written by
`sectornav batch`) and writes PNG figures into OUT:

  success.png   success rate and reach rate per scenario and strategy
  errors.png    distribution of the true final error per scenario and strategy
  effort.png    localizations and simulated time per run
  values.png    success against each parameter of `batch --set`, with 95 %
                Wilson intervals (only for parameter studies)

Groups are scenario x strategy x parameter values. Success is the rule of
tools/batch/run_stats.hpp: reached, no contact with a known wall, at most one
contact with an unknown obstacle of at most BRIEF_CONTACT_S, true final error
at most SUCCESS_ERROR_M.

Lengths are drawn in UNIT (metres per unit: PER_UNIT), the study's unit.

Usage: report_plots.py RUNS_JSONL OUT_DIR [SUCCESS_ERROR_M [BRIEF_CONTACT_S [UNIT PER_UNIT]]]
Needs matplotlib (Debian: python3-matplotlib)."""
import json
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402


def load(path):
    runs = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            line = line.strip()
            if not line:
                continue
            try:
                runs.append(json.loads(line))
            except json.JSONDecodeError as e:
                sys.exit(f"{path}:{n}:{e.colno}: not a JSON record: {e.msg}")
    if not runs:
        sys.exit(f"{path}: no runs")
    return runs


def value_text(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    return v if isinstance(v, str) else json.dumps(v)


def set_label(r):
    """KEY=VALUE KEY=VALUE of a record's parameter values, keys sorted."""
    values = r.get("set") or {}
    return " ".join(f"{k}={value_text(values[k])}" for k in sorted(values))


def wilson(successes, n, z=1.96):
    """The 95 % Wilson score interval of a success rate, in %."""
    if n == 0:
        return float("nan"), float("nan")
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * (p * (1 - p) / n + z * z / (4 * n * n)) ** 0.5
    return 100.0 * (centre - half), 100.0 * (centre + half)


def values_plot(runs, success, out):
    """Success against each parameter, one line per scenario and strategy,
    pooled over the other parameters' values."""
    keys = sorted({k for r in runs for k in (r.get("set") or {})})
    fig, axes = plt.subplots(1, len(keys), figsize=(5.2 * len(keys), 3.8), squeeze=False)
    for ax, key in zip(axes[0], keys):
        lines = OrderedDict()
        for r in runs:
            if key in (r.get("set") or {}):
                line = lines.setdefault((r.get("scenario", "?"), r.get("strategy", "?")), OrderedDict())
                line.setdefault(value_text(r["set"][key]), [r["set"][key], 0, 0])
                cell = line[value_text(r["set"][key])]
                cell[1] += success(r)
                cell[2] += 1
        numeric = all(isinstance(c[0], (int, float)) and not isinstance(c[0], bool)
                      for line in lines.values() for c in line.values())
        ticks = []
        for line in lines.values():
            for c in line.values():
                if c[0] not in ticks:
                    ticks.append(c[0])
        for (scenario, strategy), line in lines.items():
            cells = sorted(line.values(), key=lambda c: c[0]) if numeric else list(line.values())
            xs = [c[0] if numeric else ticks.index(c[0]) for c in cells]
            ys = [100.0 * c[1] / c[2] for c in cells]
            lo_hi = [wilson(c[1], c[2]) for c in cells]
            err = [[max(0.0, y - lo) for y, (lo, hi) in zip(ys, lo_hi)], [max(0.0, hi - y) for y, (lo, hi) in zip(ys, lo_hi)]]
            ax.errorbar(xs, ys, yerr=err, marker="o", capsize=3, label=f"{scenario}, {strategy}")
        if not numeric:
            ax.set_xticks(range(len(ticks)))
            ax.set_xticklabels([value_text(t) for t in ticks], fontsize=8)
        ax.set_xlabel(key)
        ax.set_ylabel("success (% of runs, 95 % Wilson interval)")
        ax.set_ylim(-2, 105)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(f"{out}/values.png", dpi=110)
    plt.close(fig)


def wrap_label(text, width=14):
    """A tick label in lines of about `width` characters, broken at - , and spaces."""
    lines, cur = [], ""
    for part in text.replace("-", "-\0").replace(" ", " \0").split("\0"):
        if cur and len(cur) + len(part) > width:
            lines.append(cur.rstrip())
            cur = ""
        cur += part
    if cur:
        lines.append(cur.rstrip())
    return "\n".join(lines)


def group_axes(n, height=3.8):
    """A figure sized to the number of groups: about 1.1 inch per group."""
    fig, ax = plt.subplots(figsize=(min(16, max(5.5, 1.1 * n + 1.5)), height))
    return fig, ax


def label_ticks(ax, labels):
    ax.set_xticks(range(len(labels)))
    size = 9 if len(labels) <= 8 else 8 if len(labels) <= 14 else 7
    ax.set_xticklabels(labels, fontsize=size, rotation=0 if len(labels) <= 8 else 35,
                       ha="center" if len(labels) <= 8 else "right")


def main():
    runs_path, out = sys.argv[1], sys.argv[2]
    ok_m = float(sys.argv[3]) if len(sys.argv) > 3 else 3 * 0.0254
    brief_s = float(sys.argv[4]) if len(sys.argv) > 4 else 1.0
    unit = sys.argv[5] if len(sys.argv) > 5 else "m"
    per_unit = float(sys.argv[6]) if len(sys.argv) > 6 else 1.0
    runs = load(runs_path)
    groups = OrderedDict()
    # Scenario, then strategy, then the values in the order of the records.
    for r in sorted(runs, key=lambda r: (r.get("scenario", ""), r.get("strategy", ""))):
        groups.setdefault((r.get("scenario", "?"), r.get("strategy", "?"), set_label(r)), []).append(r)
    labels = [wrap_label(f"{s}, {m}" + (f", {v}" if v else "")) for s, m, v in groups]

    def success(r):
        e = r.get("final_true_error_m")
        brief = (r.get("collisions_unknown") or 0) <= 1 and (r.get("contact_unknown_s") or 0.0) <= brief_s
        return (bool(r.get("reached")) and not (r.get("collisions_known") or 0) and brief
                and e is not None and e <= ok_m)

    if any(r.get("set") for r in runs):
        values_plot(runs, success, out)

    # Success and reach, with 95 % Wilson intervals; the legend above the axes.
    fig, ax = group_axes(len(groups), 4.2)
    x = range(len(groups))
    n = [len(g) for g in groups.values()]
    n_reach = [sum(bool(r.get("reached")) for r in g) for g in groups.values()]
    n_succ = [sum(success(r) for r in g) for g in groups.values()]
    for k, (counts, offset, colour, name) in enumerate([
            (n_reach, -0.2, "#9ecae1", "reached the goal (belief)"),
            (n_succ, 0.2, "#0072b2", f"success (true error <= {ok_m / per_unit:.{2 if unit != 'mm' else 0}f} {unit}, "
                                     "no contact)")]):
        ys = [100.0 * c / t for c, t in zip(counts, n)]
        lo_hi = [wilson(c, t) for c, t in zip(counts, n)]
        err = [[max(0.0, y - lo) for y, (lo, hi) in zip(ys, lo_hi)], [max(0.0, hi - y) for y, (lo, hi) in zip(ys, lo_hi)]]
        ax.bar([i + offset for i in x], ys, 0.4, label=name, color=colour, yerr=err, capsize=3,
               error_kw={"elinewidth": 1, "ecolor": "#333333"})
    label_ticks(ax, labels)
    ax.set_ylabel("% of runs (95 % Wilson interval)")
    ax.set_ylim(0, 105)
    ax.legend(fontsize=8, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=2, frameon=False)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(f"{out}/success.png", dpi=100)
    plt.close(fig)

    # True final error, in the study's unit, on a log axis with plain numbers.
    fig, ax = group_axes(len(groups), 4.0)
    data = [[r["final_true_error_m"] / per_unit for r in g if r.get("final_true_error_m") is not None]
            for g in groups.values()]
    ax.boxplot([d if d else [float("nan")] for d in data], positions=list(x), showfliers=True,
               widths=0.5)
    ax.axhline(ok_m / per_unit, color="#cc3311", lw=1, ls="--", label="success threshold")
    ax.set_yscale("log")
    ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    ax.yaxis.set_minor_formatter(matplotlib.ticker.FuncFormatter(
        lambda v, _: f"{v:g}" if str(f"{v:g}")[0] in "25" else ""))
    ax.tick_params(axis="y", which="minor", labelsize=7)
    ax.set_ylabel(f"true final error ({unit}, log scale)")
    label_ticks(ax, labels)
    ax.legend(fontsize=8, loc="lower center", bbox_to_anchor=(0.5, 1.0), frameon=False)
    ax.grid(axis="y", alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(f"{out}/errors.png", dpi=100)
    plt.close(fig)

    fig, axes = plt.subplots(2, 1, figsize=(min(16, max(5.5, 1.1 * len(groups) + 1.5)), 6.4))
    locs = [[(r.get("localizations") or {}).get("precise", 0) + (r.get("localizations") or {}).get("relaxed", 0)
             for r in g] for g in groups.values()]
    sim = [[r.get("sim_time_s", 0.0) for r in g] for g in groups.values()]
    axes[0].boxplot(locs, positions=list(x), widths=0.5)
    axes[0].set_ylabel("localizations per run")
    axes[1].boxplot(sim, positions=list(x), widths=0.5)
    axes[1].set_ylabel("simulated time per run (s)")
    for a in axes:
        label_ticks(a, labels)
        a.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(f"{out}/effort.png", dpi=100)
    plt.close(fig)


if __name__ == "__main__":
    main()
