#!/usr/bin/env python3
# Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
"""Per-frame solve-time distribution of `ikopt retarget --stats` files (scripts/bench-retarget).

Prints a Markdown table (per robot: frames, median / p90 / p99 / max wall and thread-CPU time
per frame in microseconds, frames per second of CPU, iterations per frame), writes the same
numbers as JSON and draws the distributions (histogram of wall time per frame) as an SVG.

Usage: retarget_distribution.py [--json F] [--svg F] [--load TEXT] NAME=STATS.csv ...
"""
import argparse
import csv
import json
import math
import sys


def percentile(values, p):
    """Nearest-rank percentile (p in (0, 100])."""
    v = sorted(values)
    k = max(0, min(len(v) - 1, math.ceil(p / 100.0 * len(v)) - 1))
    return v[k]


def summarise(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no frames")
    wall = [float(r["solve_us"]) for r in rows]
    cpu = [float(r["solve_cpu_us"]) for r in rows]
    its = [int(r["iterations"]) for r in rows]
    out = {"frames": len(rows),
           "converged": sum(r["status"] == "converged" for r in rows),
           "iterations_per_frame": sum(its) / len(its),
           "frames_per_cpu_second": 1e6 * len(cpu) / sum(cpu)}
    for name, v in (("wall_us", wall), ("cpu_us", cpu)):
        out[name] = {p: percentile(v, q) for p, q in
                     (("median", 50), ("p90", 90), ("p99", 99), ("max", 100))}
    return out, wall


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--json")
    ap.add_argument("--svg")
    ap.add_argument("--load", default="")
    ap.add_argument("runs", nargs="+", help="NAME=STATS.csv")
    a = ap.parse_args()
    result = {"load_average": a.load, "robots": {}}
    walls = {}
    for run in a.runs:
        name, _, path = run.partition("=")
        result["robots"][name], walls[name] = summarise(path)
    print("| robot | frames | converged | median wall (µs) | p90 | p99 | max | median CPU (µs) "
          "| frames/s (CPU) | iterations/frame |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, s in result["robots"].items():
        w, c = s["wall_us"], s["cpu_us"]
        print(f"| {name} | {s['frames']} | {s['converged']} | {w['median']:.0f} | {w['p90']:.0f} "
              f"| {w['p99']:.0f} | {w['max']:.0f} | {c['median']:.0f} "
              f"| {s['frames_per_cpu_second']:.0f} | {s['iterations_per_frame']:.1f} |")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(result, f, indent=2)
            f.write("\n")
    if a.svg:
        import matplotlib
        matplotlib.use("Agg")
        matplotlib.rcParams["svg.hashsalt"] = "ikopt"
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 3.2))
        top = max(percentile(v, 99) for v in walls.values()) * 1.2
        bins = [top * i / 60 for i in range(61)]
        for name, v in walls.items():
            ax.hist([min(x, top) for x in v], bins=bins, histtype="step", linewidth=1.6,
                    label=f"{name} (median {percentile(v, 50):.0f} µs)")
        ax.axvline(1000, color="#d62728", linestyle="--", linewidth=1, label="1 ms")
        ax.set_xlabel("solve time per frame, wall (µs; the last bin holds the tail)")
        ax.set_ylabel("frames")
        ax.set_title("ikopt retarget: CMU 131_01 (994 frames), one thread")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(a.svg, metadata={"Date": None})
    return 0


if __name__ == "__main__":
    sys.exit(main())
