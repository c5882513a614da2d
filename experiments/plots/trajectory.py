#!/usr/bin/python3
"""XY and XZ views of one episode (the paper's Fig 8) from `avoidlab run`'s
trace.csv: the UAV path, the true obstacles with their safety circles, and
the smoothed estimates that guidance saw.

    avoidlab run --run-index 3 --out results/run3
    experiments/plots/trajectory.py results/run3/trace.csv -o run3.png
"""
import argparse
import csv
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("trace_csv", type=pathlib.Path)
    parser.add_argument("-o", "--output", type=pathlib.Path, default=pathlib.Path("trajectory.png"))
    parser.add_argument("--safety-radius", type=float, default=20.0)
    args = parser.parse_args()

    with open(args.trace_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    objects = sorted({c.split("_true_")[0] for c in rows[0] if "_true_" in c})

    def column(name):
        return [float(r[name]) if r[name] != "" else float("nan") for r in rows]

    fig, axes = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    for ax, lateral in zip(axes, ("y", "z")):
        ax.plot(column("x"), column(lateral), "k-", linewidth=1.2, label="UAV")
        for obj in objects:
            tx, tl = column(f"{obj}_true_x")[0], column(f"{obj}_true_{lateral}")[0]
            ax.plot(column(f"{obj}_smooth_x"), column(f"{obj}_smooth_{lateral}"), ".", markersize=1,
                    label=f"{obj} smoothed estimate")
            ax.plot([tx], [tl], "x", markersize=8, label=f"{obj} truth")
            if obj != "dest":
                ax.add_patch(plt.Circle((tx, tl), args.safety_radius, fill=False, linestyle="--"))
        ax.set_ylabel(f"{lateral} [m]")
        ax.set_aspect("equal", adjustable="datalim")
    axes[0].legend(fontsize=7, loc="best")
    axes[1].set_xlabel("x [m]")
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
