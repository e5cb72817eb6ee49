#!/usr/bin/python3
"""Plots of a sweep: catch rate (with its 95% Wilson interval) and the median errors (the estimate's
position, and perception's range where the sweep has it) against each swept setting.
Usage: plot_sweep.py SWEEP_DIR (reads sweep.csv, writes report.png)."""
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FIXED = {"setting", "trials", "caught", "catch_rate", "catch_rate_lo", "catch_rate_hi", "rmse_median_m",
         "decision_minus_apex_median_s", "range_rmse_median_m"}


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def main(directory):
    with open(os.path.join(directory, "sweep.csv")) as f:
        reader = csv.DictReader(f)
        rows = list(reader)
        keys = [k for k in reader.fieldnames if k not in FIXED]
    first = keys[0]
    others = keys[1:]
    groups = {}
    for r in rows:
        groups.setdefault(tuple(r[k] for k in others), []).append(r)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for label, group in groups.items():
        xs = [r[first] for r in group]
        numeric = all(number(x) is not None for x in xs)
        x = [number(v) for v in xs] if numeric else list(range(len(xs)))
        rate = [float(r["catch_rate"]) for r in group]
        lo = [rate[i] - float(group[i]["catch_rate_lo"]) for i in range(len(group))]
        hi = [float(group[i]["catch_rate_hi"]) - rate[i] for i in range(len(group))]
        # One line per combination of the other keys; with none, each panel's legend says what it shows.
        name = ", ".join("%s=%s" % (k, v) for k, v in zip(others, label))
        ax[0].errorbar(x, rate, yerr=[lo, hi], marker="o", capsize=3, label=name or "catch rate (95% interval)")
        rmse = [number(r["rmse_median_m"]) for r in group]
        line, = ax[1].plot(x, rmse, marker="o", label=(name + ": " if name else "") + "position (estimate)")
        ranges = [number(r.get("range_rmse_median_m", "")) for r in group]
        if any(v is not None for v in ranges):
            ax[1].plot(x, ranges, marker="s", linestyle="--", color=line.get_color(),
                       label=(name + ": " if name else "") + "range (perception)")
        if not numeric:
            for a in ax:
                a.set_xticks(x)
                a.set_xticklabels(xs)
        if numeric and min(x) > 0 and max(x) / min(x) > 10:
            for a in ax:
                a.set_xscale("log")
    ax[0].set_ylim(-0.05, 1.05)
    ax[0].set_xlabel(first)
    ax[0].set_ylabel("catch rate")
    ax[0].set_title("catch rate", fontsize=9)
    ax[1].set_xlabel(first)
    ax[1].set_ylabel("median RMSE (m)")
    ax[1].set_title("median RMSE over the flight", fontsize=9)
    for a in ax:
        a.legend(fontsize=7)
    fig.tight_layout()
    tmp = os.path.join(directory, ".report.partial.png")
    fig.savefig(tmp, dpi=90)
    os.replace(tmp, os.path.join(directory, "report.png"))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
