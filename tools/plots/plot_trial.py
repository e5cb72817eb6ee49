#!/usr/bin/python3
"""Plots of one trial: gaze and ball direction with saccades marked; hand speed with its submovements;
estimator error and uncertainty with the decision marked; the ball's eccentricity in the eye image.
Usage: plot_trial.py TRIAL_DIR  (reads trial.json and timeline.csv, writes trial.png)."""
import csv
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def column(rows, name):
    out = []
    for r in rows:
        v = r.get(name, "")
        out.append(float(v) if v not in ("", None) else float("nan"))
    return out


def main(directory):
    with open(os.path.join(directory, "trial.json")) as f:
        trial = json.load(f)
    with open(os.path.join(directory, "timeline.csv")) as f:
        rows = list(csv.DictReader(f))
    t = column(rows, "t_s")
    fig, ax = plt.subplots(4, 1, figsize=(8, 10), sharex=True)

    ax[0].plot(t, column(rows, "gaze_el_deg"), label="gaze elevation")
    ax[0].plot(t, column(rows, "ball_el_deg"), "--", label="ball elevation")
    ax[0].plot(t, column(rows, "gaze_az_deg"), label="gaze azimuth")
    ax[0].plot(t, column(rows, "ball_az_deg"), "--", label="ball azimuth")
    for s in trial["saccades"]:
        ax[0].axvspan(s["onset_s"], s["end_s"], color="orange", alpha=0.3)
    ax[0].set_ylabel("deg")
    ax[0].legend(fontsize=7, loc="best")
    ax[0].set_title("%s: %s" % (trial["scene"], trial["outcome"]))

    ax[1].plot(t, column(rows, "hand_speed"), label="palm speed")
    for s in trial["hand_submovements"]:
        ax[1].axvline(s["onset_s"], color="red" if s.get("final") else "grey", lw=0.8)
    ax[1].set_ylabel("m/s")
    ax[1].legend(fontsize=7)

    ax[2].semilogy(t, column(rows, "est_err_m"), label="|estimate - truth|")
    ax[2].semilogy(t, column(rows, "est_sigma_m"), label="est_sigma_m")
    ax[2].semilogy(t, column(rows, "decision_sigma_m"), label="decision variable")
    if trial.get("decision_time_s") is not None:
        ax[2].axvline(trial["decision_time_s"], color="k", ls=":", label="decision")
    if trial.get("apex_time_s") is not None:
        ax[2].axvline(trial["apex_time_s"], color="g", ls="--", label="apex")
    ax[2].set_ylabel("m")
    ax[2].legend(fontsize=7)

    ax[3].plot(t, column(rows, "ball_ecc_deg"), label="ball eccentricity")
    ax[3].set_ylabel("deg")
    ax[3].set_xlabel("t (s)")
    ax[3].legend(fontsize=7)
    fig.tight_layout()
    out = os.path.join(directory, "trial.png")
    tmp = os.path.join(directory, ".trial.partial.png")
    fig.savefig(tmp, dpi=90)
    os.replace(tmp, out)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
