#!/usr/bin/env python3
"""Plots of a batch for `sectornav report`: reads DIR/runs.jsonl (written by
`sectornav batch`) and writes PNG figures into OUT:

  success.png   success rate and reach rate per scenario and strategy
  errors.png    distribution of the true final error per scenario and strategy
  effort.png    localizations and simulated time per run
  values.png    success against each parameter of `batch --set`, with 95 %
                Wilson intervals (only for parameter studies)

Groups are scenario x strategy x parameter values. Success is the rule of
tools/src/run_stats.hpp: reached, no contact with a known wall, at most one
contact with an unknown obstacle of at most BRIEF_CONTACT_S, true final error
at most SUCCESS_ERROR_M.

Usage: report_plots.py RUNS_JSONL OUT_DIR [SUCCESS_ERROR_M [BRIEF_CONTACT_S]]
Needs matplotlib (Debian: python3-matplotlib)."""
import json
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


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
            err = [[y - lo for y, (lo, hi) in zip(ys, lo_hi)], [hi - y for y, (lo, hi) in zip(ys, lo_hi)]]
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


def main():
    runs_path, out = sys.argv[1], sys.argv[2]
    ok_m = float(sys.argv[3]) if len(sys.argv) > 3 else 3 * 0.0254
    brief_s = float(sys.argv[4]) if len(sys.argv) > 4 else 1.0
    runs = load(runs_path)
    groups = OrderedDict()
    # Scenario, then strategy, then the values in the order of the records.
    for r in sorted(runs, key=lambda r: (r.get("scenario", ""), r.get("strategy", ""))):
        groups.setdefault((r.get("scenario", "?"), r.get("strategy", "?"), set_label(r)), []).append(r)
    labels = [f"{s}\n{m}" + (f"\n{v}" if v else "") for s, m, v in groups]

    def success(r):
        e = r.get("final_true_error_m")
        brief = (r.get("collisions_unknown") or 0) <= 1 and (r.get("contact_unknown_s") or 0.0) <= brief_s
        return (bool(r.get("reached")) and not (r.get("collisions_known") or 0) and brief
                and e is not None and e <= ok_m)

    if any(r.get("set") for r in runs):
        values_plot(runs, success, out)

    fig, ax = plt.subplots(figsize=(max(5, 1.4 * len(groups)), 3.6))
    x = range(len(groups))
    reach = [100.0 * sum(bool(r.get("reached")) for r in g) / len(g) for g in groups.values()]
    succ = [100.0 * sum(success(r) for r in g) / len(g) for g in groups.values()]
    ax.bar([i - 0.2 for i in x], reach, 0.4, label="reached the goal (belief)", color="#9ecae1")
    ax.bar([i + 0.2 for i in x], succ, 0.4, label=f"success (true error <= {ok_m * 100:.1f} cm, no contact)",
           color="#3182bd")
    ax.set_xticks(list(x))
    ax.set_xticklabels(labels, fontsize=8)
    ax.set_ylabel("% of runs")
    ax.set_ylim(0, 105)
    ax.legend(fontsize=8, loc="lower left")
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(f"{out}/success.png", dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(max(5, 1.4 * len(groups)), 3.6))
    data = [[100.0 * r["final_true_error_m"] for r in g if r.get("final_true_error_m") is not None]
            for g in groups.values()]
    ax.boxplot([d if d else [float("nan")] for d in data], labels=labels, showfliers=True)
    ax.axhline(100.0 * ok_m, color="#d62728", lw=1, ls="--", label="success threshold")
    ax.set_yscale("log")
    ax.set_ylabel("true final error (cm, log)")
    ax.tick_params(axis="x", labelsize=8)
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(f"{out}/errors.png", dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(1, 2, figsize=(max(7, 2.4 * len(groups)), 3.4))
    locs = [[(r.get("localizations") or {}).get("precise", 0) + (r.get("localizations") or {}).get("relaxed", 0)
             for r in g] for g in groups.values()]
    sim = [[r.get("sim_time_s", 0.0) for r in g] for g in groups.values()]
    axes[0].boxplot(locs, labels=labels)
    axes[0].set_ylabel("localizations per run")
    axes[1].boxplot(sim, labels=labels)
    axes[1].set_ylabel("simulated time per run (s)")
    for a in axes:
        a.tick_params(axis="x", labelsize=7)
        a.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(f"{out}/effort.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
