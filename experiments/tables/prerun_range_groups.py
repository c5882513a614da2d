#!/usr/bin/env python3
"""Groups the runs of a one-obstacle study by the obstacle's range error
right after the pre-run, as in docs/results.md ("Why the numbers are lower
than the paper's"): above +10 %, within +-10 %, below -10 %; per group the
runs, S-1, S-5, the median D/d and the share of runs with a failed (frozen)
track. Standard library only.

    avoidlab mc --set sim.on_track_failure=freeze_track --out results/freeze
    experiments/tables/prerun_range_groups.py results/freeze/runs.csv
"""
import argparse
import csv
import statistics


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs_csv")
    args = parser.parse_args()
    with open(args.runs_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    groups = {"above +10 %": [], "within ±10 %": [], "below −10 %": []}
    for r in rows:
        cell = r["prerun_range_err_obstacle1"]
        if not cell:
            continue  # not re-initialised: in no group
        e = float(cell)
        key = "above +10 %" if e > 0.1 else "below −10 %" if e < -0.1 else "within ±10 %"
        groups[key].append(r)
    print("| range error after the pre-run | runs | S-1 | S-5 | median D/d | runs with a failed track |")
    print("|---|---|---|---|---|---|")
    for name, g in groups.items():
        n = len(g)
        if n == 0:
            print(f"| {name} | 0 | | | | |")
            continue
        s1 = 100.0 * sum(r["S1_obstacle1"] == "1" for r in g) / n
        s5 = 100.0 * sum(r["S5_obstacle1"] == "1" for r in g) / n
        ratios = [float(r["D1_over_d"]) for r in g if r["D1_over_d"]]
        frozen = 100.0 * sum(int(r["track_failures"]) > 0 for r in g) / n
        median = statistics.median(ratios) if ratios else float("nan")
        print(f"| {name} | {n} | {s1:.1f} % | {s5:.1f} % | {median:.2f} | {frozen:.0f} % |")


if __name__ == "__main__":
    main()
