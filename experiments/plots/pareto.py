#!/usr/bin/python3
"""Pareto front of a tuning study from its journal.jsonl: every candidate
flown on all training runs as a point of two criteria (objective terms, the
objective itself, or the estimators' us per track-step), the points no
other one beats on both, and those on the front of every term and the cost
at once (report.md, Pareto front). Raced candidates that stopped early are
drawn apart: their terms are over fewer runs.

    experiments/plots/pareto.py results/tune/journal.jsonl \
        --x s1 --y failure_rate -o pareto.png
"""
import argparse
import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from convergence import finish_journal_plot, read_journal  # noqa: E402

COST = "cpu_us_per_track_step"


def value(record, name):
    if name == "objective":
        return record["objective"]
    if name == COST:
        v = record.get("timing", {}).get("cpu_us_per_track_step")
        return math.nan if v is None else v
    return record["terms"].get(name, math.nan)


def flown_on_every_run(record):
    details = record.get("details", {})
    race = details.get("race") or {}
    return not (details.get("invalid") or details.get("same_as_baseline") or
                race.get("stopped"))


def dominated(p, q):
    """q dominates p: no worse on every criterion, better on one."""
    worst = [math.inf if math.isnan(x) else x for x in p]
    other = [math.inf if math.isnan(x) else x for x in q]
    return (all(b <= a for a, b in zip(worst, other)) and
            any(b < a for a, b in zip(worst, other)))


def front(points):
    return [i for i, p in enumerate(points)
            if not any(dominated(p, q) for j, q in enumerate(points) if j != i)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("journal", type=pathlib.Path)
    parser.add_argument("--x", default="s1",
                        help=f"criterion on x: a term, objective or {COST} (default s1)")
    parser.add_argument("--y", default="failure_rate",
                        help="criterion on y (default failure_rate)")
    parser.add_argument("-o", "--output", type=pathlib.Path,
                        help="image file (default: pareto.png beside the journal)")
    args = parser.parse_args()
    header, search, fixed = read_journal(args.journal)
    baseline = fixed.get(("baseline", "untuned"))
    records = ([baseline] if baseline else []) + search
    full = [r for r in records if flown_on_every_run(r)]
    stopped = [r for r in records if not flown_on_every_run(r) and
               not r.get("details", {}).get("same_as_baseline") and
               not r.get("details", {}).get("invalid")]
    if not full:
        raise SystemExit(f"{args.journal}: no evaluation flown on every run")
    names = list(full[0]["terms"]) + [COST]
    for axis in (args.x, args.y):
        if axis not in names + ["objective"]:
            raise SystemExit(f"--x/--y {axis}: not a criterion; use one of "
                             f"{', '.join(names + ['objective'])}")

    xy = [(value(r, args.x), value(r, args.y)) for r in full]
    on_pair = front(xy)
    on_all = set(front([[value(r, n) for n in names] for r in full]))

    fig, ax = plt.subplots(figsize=(7, 5))
    if stopped:
        ax.plot([value(r, args.x) for r in stopped],
                [value(r, args.y) for r in stopped], "x", color="0.75",
                markersize=4, label=f"stopped by the race ({len(stopped)}, fewer runs)")
    ax.plot([p[0] for p in xy], [p[1] for p in xy], ".", color="0.45",
            label=f"flown on every run ({len(full)})")
    ax.plot([xy[i][0] for i in on_all], [xy[i][1] for i in on_all], "o",
            mfc="none", color="C1", label=f"front of all terms and cost ({len(on_all)})")
    pair = sorted(xy[i] for i in on_pair)
    ax.step([p[0] for p in pair], [p[1] for p in pair], "-o", where="post",
            color="C0", markersize=4, label=f"front of {args.x} and {args.y}")
    if baseline and flown_on_every_run(baseline):
        ax.plot([value(baseline, args.x)], [value(baseline, args.y)], "s",
                color="C3", label="untuned")
    ax.set_xlabel(f"{args.x} (lower is better)")
    ax.set_ylabel(f"{args.y} (lower is better)")
    training = header.get("training", {}) if header else {}
    finish_journal_plot(
        fig, ax, args,
        f"{args.journal.parent.name}: training runs 0..{training.get('runs', 0) - 1} "
        f"(seed {training.get('seed', '?')})", "pareto.png")


if __name__ == "__main__":
    main()
