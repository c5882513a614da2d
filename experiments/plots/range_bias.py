#!/usr/bin/python3
"""Signed relative range error of one object's estimate over the runs of `avoidlab compare`.

Against time to go to its closest approach: the median over runs of
(r_hat - r) / r (line) and its 25-75 % band (shaded), one colour per
variant. Above 0 the object is believed too far. The spherical EKF's
updates push the range outwards (docs/estimators.md, the range-bias
diagnostic); this is the picture of it.

    avoidlab compare --out results/compare ...
    experiments/plots/range_bias.py results/compare --object obstacle1 -o range_bias.png
"""
import argparse
import pathlib
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from plot_common import (SERIES_X, add_series_arguments, object_rows,  # noqa: E402
                         pretty_object, series_table, variant_curves)

COLUMNS = ("range_err_rel_p25", "range_err_rel_median", "range_err_rel_p75")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("input", type=pathlib.Path,
                        help="compare output directory (its series_tgo.csv is read), or a series_tgo.csv")
    parser.add_argument("-o", "--output", type=pathlib.Path, default=pathlib.Path("range_bias.png"))
    add_series_arguments(parser)
    parser.add_argument("--symlog", action="store_true",
                        help="symmetric log y axis (errors of several times the range)")
    args = parser.parse_args(argv)

    table, x = series_table(args.input, "tgo")
    rows = object_rows(table, args.object)
    missing = [c for c in COLUMNS if c not in rows]
    if missing:
        raise SystemExit(f"error: {table.path}: no column {', '.join(missing)} "
                         "(written by avoidlab compare with metrics, per time-to-go bin)")
    curves = variant_curves(rows, x, args.variants, args.min_runs, list(COLUMNS))

    fig, (ax, runs_ax) = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True,
                                      gridspec_kw={"height_ratios": [4, 1]})
    notes = []
    for c in curves:
        ax.fill_between(c["x"], c["range_err_rel_p25"], c["range_err_rel_p75"], color=c["colour"],
                        alpha=0.18, linewidth=0)
        ax.plot(c["x"], c["range_err_rel_median"], "-", color=c["colour"], linewidth=1.6, label=c["name"])
        runs_ax.step(c["x"], c["runs"], where="mid", color=c["colour"], linewidth=1)
        near = np.isfinite(c["range_err_rel_median"]) & (c["x"] >= 4.5) & (c["x"] <= 5.5)
        if near.any():
            notes.append(f"{c['name']}: {np.median(c['range_err_rel_median'][near]):+.2f} at 5 s to go")
    ax.axhline(0, color="k", linewidth=0.8)
    if args.symlog:
        ax.set_yscale("symlog", linthresh=0.1)
    ax.set_ylabel(r"$(\hat r - r)\,/\,r$: median and 25-75 % of runs")
    runs_ax.set_xlabel(SERIES_X[x][1])
    runs_ax.set_ylabel("runs")
    runs_ax.set_ylim(bottom=0)
    runs_ax.grid(alpha=0.3)
    ax.invert_xaxis()  # time runs left to right toward the closest approach
    for a in (ax, runs_ax):
        a.axvline(0, color="k", linewidth=0.8, linestyle=":")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best", framealpha=0.9)
    title = (f"{pretty_object(args.object)}: signed relative range error over the runs of "
             f"{table.path.parent.name or table.path} (above 0: believed too far)")
    if notes:
        title += "\n" + "\n".join(textwrap.wrap("; ".join(notes), 130))
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    plt.close(fig)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
