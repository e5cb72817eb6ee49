#!/usr/bin/python3
"""Plot of a submovement decomposition: the recorded speed, the fitted minimum-jerk submovements and
their sum, with each submovement's onset marked; for a velocity profile also its components.
Usage: plot_decomposition.py DIR STEM  (reads DIR/STEM.json and DIR/STEM.csv, writes DIR/STEM.png)."""
import csv
import json
import os
import sys
import textwrap

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(directory, stem):
    with open(os.path.join(directory, stem + ".json")) as f:
        meta = json.load(f)
    with open(os.path.join(directory, stem + ".csv")) as f:
        rows = list(csv.DictReader(f))
    cols = {k: [float(r[k]) for r in rows] for k in rows[0].keys()}
    return meta, cols


def draw_speed(ax, meta, cols, label="recorded speed"):
    t = cols[meta["time_column"]]
    ax.plot(t, cols["recorded_speed"], color="k", lw=1.5, label=label)
    ax.plot(t, cols["fit_total_speed"], color="tab:red", ls="--", lw=1.2, label="fit (sum)")
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, s in enumerate(meta["submovements"]):
        c = colors[i % len(colors)]
        ax.plot(t, cols["sub_%d_speed" % (i + 1)], color=c, lw=0.9, alpha=0.8)
        ax.axvline(s["onset_s"], color=c, ls=":", lw=0.8)
    ax.set_ylabel("speed")


def main(directory, stem):
    meta, cols = load(directory, stem)
    fitted = meta["signal"]
    vector = len(fitted) > 1 or meta["kind"] == "position"
    fig, ax = plt.subplots(2 if vector else 1, 1, figsize=(8, 6 if vector else 3.5), sharex=True, squeeze=False)
    ax = ax[:, 0]
    draw_speed(ax[0], meta, cols)
    # Two lines, wrapped at the signal list: on one line a long source name or several signals ran past
    # the figure's edges, which tight_layout does not make room for.
    signals = textwrap.fill(",".join(meta["signal"]), 90)
    ax[0].set_title("%s: %d submovements fitted to %s of %s\nRMS residual %.3g, %.2g%% unexplained"
                    % (os.path.basename(meta["source"]), len(meta["submovements"]), meta["kind"], signals,
                       meta["residual"]["rms"], 100 * meta["residual"]["relative"]),
                    fontsize=9)
    ax[0].legend(fontsize=7, loc="upper right")
    t = cols[meta["time_column"]]
    if vector:
        for name in fitted:
            line, = ax[1].plot(t, cols[name], lw=1.2, label=name)
            ax[1].plot(t, cols["fit_" + name], ls="--", lw=1.0, color=line.get_color())
        ax[1].set_ylabel(meta["kind"])
        ax[1].legend(fontsize=7, loc="upper right")
    ax[-1].set_xlabel("%s (s)" % meta["time_column"])
    fig.tight_layout()
    out = os.path.join(directory, stem + ".png")
    tmp = os.path.join(directory, "." + stem + ".partial.png")
    fig.savefig(tmp, dpi=90)
    os.replace(tmp, out)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
