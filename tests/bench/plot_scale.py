#!/usr/bin/python3
"""Plots the "scale/" benchmarks of situate-bench-inference: time and nodes expanded per stage
as the store grows, each algorithm beside its baselines (its last figures: `git show 710eb8a:BENCHMARKS.md`, "Inference at scale").

    build/bin/situate-bench-inference --benchmark_filter='^scale/' \
        --benchmark_format=json > /tmp/scale.json
    /usr/bin/python3 tests/bench/plot_scale.py /tmp/scale.json tests/bench/scale.png

Needs Debian's python3-matplotlib (deploy/packages.txt). Runs stopped at their 10 s deadline
or node budget are drawn hollow: their time is the time to the stop, not to an answer.
"""
import json
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NAME = re.compile(r"^scale/(diagnose|decide|plan|cycle)/(?:([a-z_]+)/)?S:(\d+)")


def load(path):
    runs = {}
    with open(path, encoding="utf-8") as f:
        for b in json.load(f)["benchmarks"]:
            m = NAME.match(b["name"])
            if not m or b.get("error_occurred"):
                continue
            stage, alg, shelves = m.group(1), m.group(2) or "cycle", int(m.group(3))
            # CPU time: the machine is shared, so wall time mostly measures the other load.
            ms = b["cpu_time"] * {"ms": 1.0, "us": 1e-3, "ns": 1e-6, "s": 1e3}[b["time_unit"]]
            stopped = "not exact" in b.get("label", "") or "no " in b.get("label", "")
            nodes = b.get("expanded", sum(b.get(k, 0.0) for k in ("dx_expanded", "dm_expanded", "pl_expanded")))
            runs.setdefault((stage, alg), []).append((shelves, ms, nodes, stopped))
    return runs


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    runs = load(sys.argv[1])
    stages = ["diagnose", "decide", "plan", "cycle"]
    fig, axes = plt.subplots(2, 4, figsize=(18, 8))
    for col, stage in enumerate(stages):
        for (st, alg), pts in sorted(runs.items()):
            if st != stage:
                continue
            pts.sort()
            xs = [p[0] for p in pts]
            for row, idx in ((0, 1), (1, 2)):
                ax = axes[row][col]
                (line,) = ax.plot(xs, [max(p[idx], 1e-3) for p in pts], "-", label=alg)
                for p in pts:
                    ax.plot(p[0], max(p[idx], 1e-3), "o", color=line.get_color(),
                            markerfacecolor="none" if p[3] else line.get_color())
        axes[0][col].set_title(stage)
        axes[0][col].set_ylabel("CPU time per run (ms)")
        axes[1][col].set_ylabel("nodes expanded")
        for row in (0, 1):
            axes[row][col].set_yscale("log")
            axes[row][col].set_xlabel("shelves S (items 4S, misplaced S, 3 requests)")
            axes[row][col].grid(True, which="both", alpha=0.3)
        axes[0][col].axhline(10000, color="grey", linestyle=":", linewidth=1)  # the 10 s deadline (wall)
        axes[0][col].legend(fontsize=7)
    fig.suptitle("Situate inference at scale (hollow: stopped at the 10 s deadline or node budget)")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=80)


if __name__ == "__main__":
    main()
