#!/usr/bin/env python3
"""Plots of a batch for `sectornav report`: reads DIR/runs.jsonl (written by
`sectornav batch`) and writes PNG figures into OUT:

  success.png   success rate and reach rate per scenario and strategy
  errors.png    distribution of the true final error per scenario and strategy
  effort.png    localizations and simulated time per run

Usage: report_plots.py RUNS_JSONL OUT_DIR [SUCCESS_ERROR_M]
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


def main():
    runs_path, out = sys.argv[1], sys.argv[2]
    ok_m = float(sys.argv[3]) if len(sys.argv) > 3 else 3 * 0.0254
    runs = load(runs_path)
    groups = OrderedDict()
    for r in sorted(runs, key=lambda r: (r.get("scenario", ""), r.get("strategy", ""))):
        groups.setdefault((r.get("scenario", "?"), r.get("strategy", "?")), []).append(r)
    labels = [f"{s}\n{m}" for s, m in groups]

    def success(r):
        e = r.get("final_true_error_m")
        return bool(r.get("reached")) and not (r.get("collisions_known") or 0) and e is not None and e <= ok_m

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
