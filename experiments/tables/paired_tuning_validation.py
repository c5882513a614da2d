#!/usr/bin/env python3
"""Compares the tuned points of two tuning studies validated on the same
held-out runs: the paired t-test of their per-run validation losses (each
journal's "validation"/"tuned" line keeps its run_losses), A minus B, with
the studies' episodes flown and held-out S-1. Standard library only; the
p-value uses the normal approximation of Student's t, which for the 1000
validation runs of the shipped studies differs from it in the third digit.

    experiments/tables/paired_tuning_validation.py \
        results/tune/table2_spherical_ekf_raced results/tune/table2_runs200
"""
import argparse
import json
import math
import pathlib


def read(study):
    tuned, summary = None, json.loads((study / "summary.json").read_text())
    with open(study / "journal.jsonl") as f:
        for line in f:
            record = json.loads(line)
            if record.get("phase") == "validation" and record.get("label") == "tuned":
                tuned = record
    if tuned is None or "run_losses" not in tuned["details"]:
        raise SystemExit(f"{study}: no validation of the tuned point with run_losses")
    return tuned, summary


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a", type=pathlib.Path, help="tuning study directory A")
    parser.add_argument("b", type=pathlib.Path, help="tuning study directory B")
    args = parser.parse_args()
    (ta, sa), (tb, sb) = read(args.a), read(args.b)
    la, lb = ta["details"]["run_losses"], tb["details"]["run_losses"]
    if len(la) != len(lb) or sa["validation"]["seed"] != sb["validation"]["seed"]:
        raise SystemExit("the two studies were not validated on the same runs")
    d = [x - y for x, y in zip(la, lb)]
    n = len(d)
    mean = sum(d) / n
    se = math.sqrt(sum((x - mean) ** 2 for x in d) / (n - 1) / n)
    t = mean / se if se > 0 else math.copysign(math.inf, mean) if mean else 0.0
    p = math.erfc(abs(t) / math.sqrt(2)) if math.isfinite(t) else (0.0 if mean else 1.0)
    for name, s, r in ((args.a, sa, ta), (args.b, sb, tb)):
        s1 = s["validation"]["tuned"]["bands_all_obstacles"]["S-1"]
        print(f"{name}: {s['training_episodes']['flown']} training episodes, "
              f"held-out objective {r['objective']:.4g}, S-1 {s1['percent']:.1f} "
              f"[{s1['wilson95_lo']:.1f}, {s1['wilson95_hi']:.1f}]")
    print(f"A - B on {n} validation runs: mean {mean:+.4g}, standard error {se:.3g}, "
          f"t = {t:.3g}, two-sided p = {p:.3g}")


if __name__ == "__main__":
    main()
