#!/usr/bin/env python3
"""FastSLAM's spread over seeds on the MRCLAM dataset-7 logs.

One FastSLAM run is one draw: on these logs the ATE of a robot moves by 0.1 m and more from
seed to seed, so a change is judged on the median over seeds and on how many seeds stay
within the limit (the MRPT EKF reference of the datasets' README with known ids, 1.5x it
with Tankside's own association). Runs from the first truth pose, two at a time.

  tests/core/slam/real_log_seeds.py CLI DATASETS_DIR [--seeds N] [--robots 1,2,...]
                                    [--filter fastslam] [-- extra slam arguments...]
  e.g. tests/core/slam/real_log_seeds.py build/release/core/tankside-cli ../shared/datasets \\
           --seeds 10 -- --set motion.velocity_timing_sigma_s=0.1
"""
import argparse
import json
import statistics
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

# MRPT EKF ATE with known ids, from the datasets' README.
REFERENCE_ATE_M = {1: 0.29, 2: 0.18, 3: 0.54, 4: 0.45, 5: 0.79}
OWN_ASSOCIATION_FACTOR = 1.5


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("cli")
    parser.add_argument("datasets")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--robots", default="1,2,3,4,5")
    parser.add_argument("--filter", default="fastslam")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("extra", nargs="*", help="arguments for every slam run (after --)")
    args = parser.parse_args()
    robots = [int(r) for r in args.robots.split(",")]
    if any(r not in REFERENCE_ATE_M for r in robots):
        sys.exit("robots are 1..5")

    def run(job):
        robot, mode, seed = job
        command = [args.cli, "slam", f"{args.datasets}/mrclam7/mrclam_ds7_r{robot}.rblog", "--filter", args.filter,
                   "--init-from-truth", "--seed", str(seed)] + (["--known-ids"] if mode == "known" else []) + args.extra
        done = subprocess.run(command, capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"{' '.join(command)} failed: {done.stderr.strip()}")
        result = json.loads(done.stdout)
        return job, result["ate_rmse_m"], result["nees_mean"]

    jobs = [(r, m, s) for m in ("known", "own") for r in robots for s in range(1, args.seeds + 1)]
    try:
        with ThreadPoolExecutor(args.jobs) as pool:
            results = list(pool.map(run, jobs))
    except RuntimeError as error:
        sys.exit(str(error))

    print(f"{args.filter}, seeds 1-{args.seeds}, {' '.join(args.extra) or 'defaults'}")
    print("| robot | association | median ATE m | limit m | seeds within | worst m | median NEES | ATE by seed |")
    print("|---|---|---|---|---|---|---|---|")
    for mode in ("known", "own"):
        factor = 1.0 if mode == "known" else OWN_ASSOCIATION_FACTOR
        for robot in robots:
            ate = [a for (r, m, _), a, _ in results if r == robot and m == mode]
            nees = [n for (r, m, _), _, n in results if r == robot and m == mode and n is not None]
            limit = factor * REFERENCE_ATE_M[robot]
            within = sum(1 for a in ate if a is not None and a <= limit)
            valid = [a for a in ate if a is not None]
            print(f"| r{robot} | {mode} | {statistics.median(valid):.3f} | {limit:.3f} | {within}/{len(ate)} | "
                  f"{max(valid):.3f} | {statistics.median(nees) if nees else float('nan'):.0f} | "
                  + " ".join(f"{a:.2f}" for a in valid) + " |")


if __name__ == "__main__":
    main()
