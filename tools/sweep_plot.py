#!/usr/bin/env python3
"""The paper's Fig. 11 from `sectornav sweep --csv`: the number of scannable
sectors against the sonar's maximum range, with the sectors split by
visibility number (stacked) and the largest visibility number on a second
axis. Usage: sweep_plot.py SWEEP_CSV OUT_PNG. Needs matplotlib (Debian:
python3-matplotlib)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    path, out = sys.argv[1], sys.argv[2]
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no rows")
    range_key = next(k for k in rows[0] if k.startswith("max_range_"))
    unit = range_key[len("max_range_"):]
    ranges = [float(r[range_key]) for r in rows]
    vis_keys = sorted((k for k in rows[0] if k.startswith("vis_")), key=lambda k: int(k[4:]))
    fig, ax = plt.subplots(figsize=(9, 4.4))
    bottom = [0.0] * len(rows)
    cmap = plt.get_cmap("viridis")
    for i, k in enumerate(vis_keys):
        vals = [float(r[k]) for r in rows]
        if not any(vals):
            continue
        colour = "#dddddd" if k == "vis_0" else cmap(i / max(1, len(vis_keys) - 1))
        ax.bar(ranges, vals, width=0.6 * (ranges[1] - ranges[0]) if len(ranges) > 1 else 1.0,
               bottom=bottom, color=colour, label=f"visibility {k[4:]}")
        bottom = [b + v for b, v in zip(bottom, vals)]
    ax.plot(ranges, [float(r["sectors"]) for r in rows], "k.-", lw=1, label="all sectors")
    ax.set_xlabel(f"sonar max range ({unit})")
    ax.set_ylabel("scannable sectors")
    ax2 = ax.twinx()
    ax2.plot(ranges, [float(r["max_visibility_number"]) for r in rows], "r^--", lw=1,
             label="largest visibility number")
    ax2.set_ylabel("largest visibility number", color="r")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="center left", bbox_to_anchor=(1.1, 0.5))
    ax.set_title("Scannable sectors against sonar range (the paper's Fig. 11)")
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()
