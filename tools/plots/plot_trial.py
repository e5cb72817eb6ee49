#!/usr/bin/python3
"""Plots of one trial: gaze and ball direction with saccades marked; palm speed with the minimum-jerk
submovements fitted to it (hand_decomposition.csv, when the trial wrote one), the planned submovement
onsets, the saccade onsets and the grasp; estimator error and uncertainty with the decision variable,
its criterion and the decision marked against the apex; the ball's eccentricity in the eye image; the
scene's occlusion windows (timeline.csv's ball_visible 0) shaded. Usage: plot_trial.py TRIAL_DIR  (reads
trial.json, timeline.csv [, hand_decomposition.*], writes trial.png)."""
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


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def occlusions(t, visible):
    """The windows [(from_s, to_s), ...] in which the ball was hidden (perception.occlusions): each run of
    ticks with ball_visible 0, from its first tick to the next visible one."""
    windows, start = [], None
    for ti, v in zip(t, visible):
        if v == 0 and start is None:
            start = ti
        elif v != 0 and start is not None:
            windows.append((start, ti))
            start = None
    if start is not None:
        windows.append((start, t[-1]))
    return windows


def shade_occlusions(ax, windows):
    for i, (start, end) in enumerate(windows):
        ax.axvspan(start, end, color="grey", alpha=0.25, hatch="//", label="occluded" if i == 0 else None)


def main(directory):
    with open(os.path.join(directory, "trial.json")) as f:
        trial = json.load(f)
    rows = read_csv(os.path.join(directory, "timeline.csv"))
    t = column(rows, "t_s")
    hidden = occlusions(t, column(rows, "ball_visible"))
    fig, ax = plt.subplots(4, 1, figsize=(8, 11), sharex=True)

    # Gaze and ball direction, saccades and occlusions shaded.
    shade_occlusions(ax[0], hidden)
    ax[0].plot(t, column(rows, "gaze_el_deg"), label="gaze elevation")
    ax[0].plot(t, column(rows, "ball_el_deg"), "--", label="ball elevation")
    ax[0].plot(t, column(rows, "gaze_az_deg"), label="gaze azimuth")
    ax[0].plot(t, column(rows, "ball_az_deg"), "--", label="ball azimuth")
    for i, s in enumerate(trial["saccades"]):
        ax[0].axvspan(s["onset_s"], s["end_s"], color="orange", alpha=0.3, label="saccade" if i == 0 else None)
    ax[0].set_ylabel("deg")
    ax[0].legend(fontsize=7, loc="best")
    title = "%s: %s" % (trial["scene"], trial["outcome"])
    if trial.get("outcome_reason"):
        title += " (%s)" % trial["outcome_reason"]
    if trial.get("contact_time_s") is not None:
        title += " at %.3f s" % trial["contact_time_s"]
    ax[0].set_title(title)

    # Palm speed and its fitted submovements; planned onsets (grey, red: final) and saccade onsets.
    fit_path = os.path.join(directory, "hand_decomposition.csv")
    if os.path.exists(fit_path):
        with open(os.path.join(directory, "hand_decomposition.json")) as f:
            fit_meta = json.load(f)
        fit = read_csv(fit_path)
        tf = column(fit, "t_s")
        # The fitted stretch's speed by central differences (timeline.csv's lags half a tick).
        ax[1].plot(tf, column(fit, "recorded_speed"), color="k", lw=1.5, label="palm speed")
        ax[1].plot(tf, column(fit, "fit_total_speed"), color="tab:red", ls="--", lw=1.0,
                   label="fit: %d submovements (RMS %.2g mm)" % (len(fit_meta["submovements"]),
                                                                   1000 * fit_meta["residual"]["rms"]))
        for i in range(len(fit_meta["submovements"])):
            ax[1].plot(tf, column(fit, "sub_%d_speed" % (i + 1)), lw=0.9, alpha=0.8)
    else:
        ax[1].plot(t, column(rows, "hand_speed"), color="k", lw=1.5, label="palm speed")
    for i, s in enumerate(trial["hand_submovements"]):
        ax[1].axvline(s["onset_s"], color="red" if s.get("final") else "grey", lw=0.8,
                      label=("planned onset" if i == 0 else None))
    ymax = ax[1].get_ylim()[1]
    for i, s in enumerate(trial["saccades"]):
        ax[1].plot([s["onset_s"]], [-0.04 * ymax], "^", color="orange", ms=7, clip_on=False,
                   label="saccade onset" if i == 0 else None)
    ax[1].set_ylim(-0.06 * ymax, ymax)
    grasp = ax[1].twinx()
    grasp.plot(t, column(rows, "grasp"), color="tab:purple", lw=0.8, alpha=0.6)
    grasp.set_ylim(-0.05, 1.05)
    grasp.set_ylabel("grasp (0 open, 1 shut)", color="tab:purple", fontsize=8)
    ax[1].set_ylabel("m/s")
    ax[1].legend(fontsize=7, loc="center right", framealpha=0.8)

    # Estimator uncertainty and the decision.
    ax[2].semilogy(t, column(rows, "est_err_m"), label="|estimate - truth|")
    ax[2].semilogy(t, column(rows, "est_sigma_m"), label="est_sigma_m")
    ax[2].semilogy(t, column(rows, "decision_sigma_m"), label="decision variable")
    if trial.get("decision_criterion_m") is not None:
        ax[2].axhline(trial["decision_criterion_m"], color="k", ls="-.", lw=0.8, label="criterion")
    if trial.get("decision_time_s") is not None:
        ax[2].axvline(trial["decision_time_s"], color="k", ls=":", label="decision")
    if trial.get("apex_time_s") is not None:
        ax[2].axvline(trial["apex_time_s"], color="g", ls="--", label="apex")
    ax[2].set_ylabel("m")
    ax[2].legend(fontsize=7)

    for a in ax[1:]:
        shade_occlusions(a, hidden)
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
