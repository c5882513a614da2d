#!/usr/bin/python3
"""Convergence of a tuning study from its journal.jsonl: the objective of
every search evaluation and the best so far, against the evaluation number,
with the untuned baseline and the held-out validation values marked.

    experiments/plots/convergence.py results/tune/journal.jsonl -o convergence.png
"""
import argparse
import json
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_journal(path):
    header, search, fixed = None, [], {}
    with open(path) as f:
        for line in f:
            if not line.endswith("\n"):
                break  # a torn last line (the study was killed)
            record = json.loads(line)
            if record.get("type") == "header":
                header = record
            elif record["phase"] == "search":
                search.append(record)
            else:
                fixed[(record["phase"], record.get("label", ""))] = record
    return header, search, fixed


def finish_journal_plot(fig, ax, args, title, default_name):
    """Grid, legend and the figure written to -o, or beside the journal."""
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    output = args.output or args.journal.with_name(default_name)
    fig.savefig(output, dpi=120)
    print(f"wrote {output}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("journal", type=pathlib.Path)
    parser.add_argument("-o", "--output", type=pathlib.Path,
                        help="image file (default: convergence.png beside the journal)")
    args = parser.parse_args()
    header, search, fixed = read_journal(args.journal)
    if not search:
        raise SystemExit(f"{args.journal}: no search evaluations")

    index = [r["index"] for r in search]
    value = [r["objective"] for r in search]
    best, running = [], float("inf")
    for v in value:
        running = min(running, v)
        best.append(running)

    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(index, value, ".", color="0.6", markersize=4, label="evaluation")
    ax.step(index, best, where="post", color="C0", label="best so far")
    baseline = fixed.get(("baseline", "untuned"))
    if baseline:
        ax.axhline(baseline["objective"], color="C3", linestyle="--",
                   linewidth=1, label="untuned (training runs)")
    for label, color, marker in (("untuned", "C3", "s"), ("tuned", "C2", "*")):
        record = fixed.get(("validation", label))
        if not record:
            continue
        # The tuned point is the search evaluation at its parameters (the
        # first, the config's values, when nothing beat them).
        x = next((r["index"] for r in search
                  if r["physical"] == record["physical"]), index[0])
        ax.plot([x], [record["objective"]], marker, color=color,
                    markersize=11 if marker == "*" else 7,
                    label=f"{label}, validation runs")
    ax.set_xlabel("search evaluation")
    objective = header.get("objective", "objective") if header else "objective"
    ax.set_ylabel(f"objective (lower is better)\n{objective}", fontsize=8)
    training = header.get("training", {}) if header else {}
    finish_journal_plot(
        fig, ax, args,
        f"{args.journal.parent.name}: {len(search)} evaluations of "
        f"{training.get('runs', '?')} runs (seed {training.get('seed', '?')})",
        "convergence.png")


if __name__ == "__main__":
    main()
