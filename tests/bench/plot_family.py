#!/usr/bin/python3
"""Plots tests/bench/cycle_family.sh's CSV rows: the whole cycle's time, the peak memory, the
planner's nodes and the plan's proven bound against the store's shelves, one line per label
(an algorithm, a build), the median over the seeds; a size where some seed got no answer is
drawn hollow at the median of those that did (its last figures: `git show
710eb8a:BENCHMARKS.md`, "From the paper's store to 100 shelves").

    FAMILY_CSV=/tmp/family.csv ALGORITHM=anytime DEADLINE_MS=10000 \\
        tests/bench/cycle_family.sh build/bin "paper 8/30/8/3 ..." "1 2 3" anytime
    /usr/bin/python3 tests/bench/plot_family.py /tmp/family.csv tests/bench/family.png

Needs Debian's python3-matplotlib (deploy/packages.txt).
"""
import csv
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FIELDS = ["label", "size", "shelves", "seed", "exit", "diagnosis_ms", "exact", "diagnosis_nodes",
          "goal_actions", "planning_ms", "planning_nodes", "cost", "bound", "cycle_ms", "wall_s",
          "peak_mb"]
PANELS = [("cycle_ms", "whole cycle (ms)", True), ("peak_mb", "peak memory (MB)", True),
          ("planning_nodes", "planner's nodes expanded", True), ("bound", "proven bound (cost / lower bound)", False)]


def load(path):
    runs = {}
    with open(path, encoding="utf-8") as f:
        for row in csv.reader(f):
            if not row or row[0] == "label":
                continue
            r = dict(zip(FIELDS, row))
            runs.setdefault(r["label"], {}).setdefault(int(r["shelves"]), []).append(r)
    return runs


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plot_family.py FAMILY.csv OUT.png")
    runs = load(sys.argv[1])
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    for ax, (key, title, log) in zip(axes.flat, PANELS):
        for label, sizes in sorted(runs.items()):
            xs, ys, hollow = [], [], []
            for shelves, rows in sorted(sizes.items()):
                values = [float(r[key]) for r in rows if r[key] not in ("", "None", "?")]
                if not values:
                    continue
                xs.append(shelves)
                ys.append(statistics.median(values))
                hollow.append(len(values) < len(rows))
            line, = ax.plot(xs, ys, "-", label=label)
            for x, y, h in zip(xs, ys, hollow):
                ax.plot([x], [y], "o", color=line.get_color(),
                        markerfacecolor="none" if h else line.get_color())
        ax.set_xlabel("shelves")
        ax.set_title(title)
        if log:
            ax.set_yscale("log")
        ax.grid(True, alpha=0.3)
    axes.flat[0].legend()
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=90)


if __name__ == "__main__":
    main()
