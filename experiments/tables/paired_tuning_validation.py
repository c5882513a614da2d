#!/usr/bin/env python3
"""Compares the tuned points of two tuning studies validated on the same
held-out runs: the paired t-test of their per-run validation losses (each
journal's "validation"/"tuned" line keeps its run_losses), A minus B, with
the studies' episodes flown and held-out S-1. Standard library only; the
p-value uses the normal approximation of Student's t, which for the 1000
validation runs of the shipped studies differs from it in the third digit.

    experiments/tables/paired_tuning_validation.py \
        results/tune/table2_spherical_ekf_raced results/tune/table2_runs200

With scenario families (docs/tuning.md), --scenario-a / --scenario-b name
the scenario of each study to compare (e.g. table3_dgg); a study's own
config beside transfer scenarios is "config".

B may also be the file `examples/python/optuna_vs_nlopt.py --save-optuna`
writes: Optuna's tuned point and its per-run losses on the same held-out
runs (the default study's validation runs).
"""
import argparse
import json
import math
import pathlib


def read(study, scenario):
    """The tuned point's validation line and that validation's summary."""
    tuned, summary = None, json.loads((study / "summary.json").read_text())
    label = f"{scenario}:tuned" if scenario else "tuned"
    with open(study / "journal.jsonl") as f:
        for line in f:
            record = json.loads(line)
            if record.get("phase") == "validation" and record.get("label") == label:
                tuned = record
    if tuned is None or "run_losses" not in tuned["details"]:
        raise SystemExit(f"{study}: no validation '{label}' with run_losses")
    if not scenario:
        return tuned, summary["validation"], summary
    for s in summary.get("scenarios", []):
        if s["name"] == scenario:
            return tuned, s["validation"], summary
    raise SystemExit(f"{study}: no scenario {scenario} in summary.json")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a", type=pathlib.Path, help="tuning study directory A")
    parser.add_argument("b", type=pathlib.Path, help="tuning study directory B")
    parser.add_argument("--scenario-a", default="", help="scenario of study A")
    parser.add_argument("--scenario-b", default="", help="scenario of study B")
    args = parser.parse_args()
    ta, va, sa = read(args.a, args.scenario_a)
    la = ta["details"]["run_losses"]
    if args.b.is_file():
        optuna = json.loads(args.b.read_text())
        lb, vb, sb, tb = optuna["held_out_losses"], None, None, None
        if len(la) != len(lb):
            raise SystemExit("the two studies were not validated on the same runs")
    else:
        tb, vb, sb = read(args.b, args.scenario_b)
        lb = tb["details"]["run_losses"]
        if len(la) != len(lb) or va["seed"] != vb["seed"]:
            raise SystemExit("the two studies were not validated on the same runs")
    d = [x - y for x, y in zip(la, lb)]
    n = len(d)
    mean = sum(d) / n
    se = math.sqrt(sum((x - mean) ** 2 for x in d) / (n - 1) / n)
    t = mean / se if se > 0 else math.copysign(math.inf, mean) if mean else 0.0
    p = math.erfc(abs(t) / math.sqrt(2)) if math.isfinite(t) else (0.0 if mean else 1.0)
    for name, v, s, r in ((args.a, va, sa, ta), (args.b, vb, sb, tb)):
        if v is None:
            print(f"{name}: Optuna (seed {optuna['seed']}), held-out objective "
                  f"{sum(lb) / len(lb):.4g}")
            continue
        s1 = v["tuned"]["bands_all_obstacles"]["S-1"]
        print(f"{name}: {s['training_episodes']['flown']} training episodes, "
              f"held-out objective {r['objective']:.4g}, S-1 {s1['percent']:.1f} "
              f"[{s1['wilson95_lo']:.1f}, {s1['wilson95_hi']:.1f}]")
    print(f"A - B on {n} validation runs: mean {mean:+.4g}, standard error {se:.3g}, "
          f"t = {t:.3g}, two-sided p = {p:.3g}")


if __name__ == "__main__":
    main()
