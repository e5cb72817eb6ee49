#!/usr/bin/python3
"""Plots of a batch: distributions of estimation error, catch time and decision time relative to the
apex, and the outcome counts. Usage: plot_batch.py BATCH_DIR (reads summary.csv, writes report.png)."""
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def floats(rows, name):
    out = []
    for r in rows:
        try:
            out.append(float(r[name]))
        except (KeyError, ValueError):
            pass
    return out


def main(directory):
    with open(os.path.join(directory, "summary.csv")) as f:
        rows = list(csv.DictReader(f))
    fig, ax = plt.subplots(2, 2, figsize=(9, 6))
    ax[0][0].hist(floats(rows, "position_rmse_m"), bins=20)
    ax[0][0].set_xlabel("position RMSE (m)")
    ax[0][1].hist(floats(rows, "catch_time_s"), bins=20)
    ax[0][1].set_xlabel("catch time (s)")
    ax[1][0].hist(floats(rows, "decision_minus_apex_s"), bins=20)
    ax[1][0].set_xlabel("decision - apex (s)")
    outcomes = {}
    for r in rows:
        key = r["outcome"] + (" (%s)" % r["outcome_reason"] if r["outcome_reason"] else "")
        outcomes[key] = outcomes.get(key, 0) + 1
    ax[1][1].bar(range(len(outcomes)), list(outcomes.values()))
    ax[1][1].set_xticks(range(len(outcomes)))
    ax[1][1].set_xticklabels(list(outcomes.keys()), rotation=20, fontsize=7)
    ax[1][1].set_ylabel("trials")
    fig.suptitle("%d trials" % len(rows))
    fig.tight_layout()
    tmp = os.path.join(directory, ".report.partial.png")
    fig.savefig(tmp, dpi=90)
    os.replace(tmp, os.path.join(directory, "report.png"))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
