#!/usr/bin/python3
"""Histogram of the closest approach D/d per obstacle (the paper's Figs 13-14)
from one or more runs.csv files.

    experiments/plots/closest_approach.py results/reproduce/table2_dgg/runs.csv \
        results/reproduce/table2_ngg/runs.csv -o closest.png
"""
import argparse
import csv
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_ratios(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    columns = sorted(c for c in rows[0] if c.startswith("D") and c.endswith("_over_d"))
    ratios = {c: [] for c in columns}
    for row in rows:
        if row["status"] == "failed":
            continue
        for c in columns:
            ratios[c].append(100.0 * float(row[c]))
    return ratios, len(rows)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs_csv", nargs="+", type=pathlib.Path)
    parser.add_argument("-o", "--output", type=pathlib.Path, default=pathlib.Path("closest_approach.png"))
    args = parser.parse_args(argv)

    fig, axes = plt.subplots(1, len(args.runs_csv), figsize=(5 * len(args.runs_csv), 4), squeeze=False)
    for ax, path in zip(axes[0], args.runs_csv):
        ratios, total = read_ratios(path)
        for column, values in ratios.items():
            label = f"obstacle {column[1:column.index('_')]} ({len(values)} of {total} runs completed)"
            ax.hist(values, bins=range(0, 205, 5), alpha=0.6, label=label)
        for edge in (90, 110):
            ax.axvline(edge, color="k", linestyle=":", linewidth=1)
        ax.set_xlabel("closest approach, % of safety radius d")
        ax.set_ylabel("runs")
        ax.set_title(path.parent.name or str(path))
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
