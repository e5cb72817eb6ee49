#!/usr/bin/python3
"""A noise study through the Python module: the same varied throws at two (or more) acuities, each a
closed loop run to its end; prints the catch rate and the position RMSE per acuity.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/noise_study.py --trials 10
    acuity_arcmin  caught        median RMSE  mean RMSE
    1              10/10 = 100%  0.178 m      0.183 m
    ...

Trial i of every acuity is one throw (the seed i + 1, the flight time and target drawn from one
stream keyed by i), as `eyecatch sweep`'s trials are, so the acuities are compared on the same throws.
The loops run on --jobs threads: the module releases the GIL while the C++ runs."""

import argparse
import concurrent.futures
import json
import statistics

import numpy as np

import eyecatch


def throw(i):
    """Trial i's overrides: its seed and a throw drawn from a stream of its own."""
    rng = np.random.default_rng([2024, i])
    target = np.array([0.3, -0.18, 1.15]) + rng.uniform(-1, 1, 3) * [0.1, 0.15, 0.15]
    return {"seed": i + 1, "ball.launch.flight_time_s": float(rng.uniform(1.0, 1.4)),
            "ball.launch.target": [round(float(x), 6) for x in target]}


def run_trial(acuity, i):
    loop = eyecatch.ClosedLoop(eyecatch.load_scene(set={**throw(i), "perception.acuity_arcmin": acuity}))
    while loop.step():
        pass
    r = loop.result()
    return {"acuity_arcmin": acuity, "trial": i, "caught": r.caught, "outcome": r.outcome,
            "outcome_reason": r.outcome_reason, "position_rmse_m": r.position_rmse_m}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--trials", type=int, default=10, help="throws per acuity")
    p.add_argument("--acuities", default="1,32", help="perception.acuity_arcmin values, comma-separated")
    p.add_argument("--jobs", type=int, default=1, help="closed loops run at once (threads)")
    p.add_argument("--json", help="also write every trial's result to this file")
    args = p.parse_args()
    acuities = [float(a) for a in args.acuities.split(",")]
    jobs = [(a, i) for a in acuities for i in range(args.trials)]
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        results = list(pool.map(lambda job: run_trial(*job), jobs))
    print(f"{'acuity_arcmin':<14} {'caught':<13} {'median RMSE':<12} mean RMSE")
    for a in acuities:
        mine = [r for r in results if r["acuity_arcmin"] == a]
        caught = sum(r["caught"] for r in mine)
        rmse = [r["position_rmse_m"] for r in mine]
        rate = f"{caught}/{len(mine)} = {100 * caught / len(mine):.0f}%"
        print(f"{a:<14g} {rate:<13} {statistics.median(rmse):.3f} m      {statistics.fmean(rmse):.3f} m")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
