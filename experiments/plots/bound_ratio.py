#!/usr/bin/python3
"""Per-run efficiency and NEES coverage of one object's estimate over the runs of `avoidlab compare`.

Against time to go to its closest approach, one colour per variant: the
median over runs of each run's error / sqrt(trace CRLB) (solid) with its
90th percentile (dotted) and the classic RMSE / sqrt(mean trace CRLB)
(dashed), which a few lost runs dominate; below, the share of runs whose
own NEES lies inside its 95 % chi-square(3) interval (a consistent filter:
95 %).

    avoidlab compare --out results/compare ...
    experiments/plots/bound_ratio.py results/compare --object obstacle1 -o bound_ratio.png
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from plot_common import (add_series_arguments, label_log_axis, object_rows,  # noqa: E402
                         pretty_object, series_table, variant_curves)

COLUMNS = ("bound_ratio_median", "bound_ratio_p90", "rmse_m", "crlb_root_trace_m", "nees_coverage")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("input", type=pathlib.Path,
                        help="compare output directory (its series_tgo.csv is read), or a series CSV")
    parser.add_argument("-o", "--output", type=pathlib.Path, default=pathlib.Path("bound_ratio.png"))
    add_series_arguments(parser)
    args = parser.parse_args(argv)

    table, x = series_table(args.input, "tgo")
    rows = object_rows(table, args.object)
    missing = [c for c in COLUMNS if c not in rows]
    if missing:
        raise SystemExit(f"error: {table.path}: no column {', '.join(missing)} "
                         "(written by avoidlab compare since the per-run ratios)")
    curves = variant_curves(rows, x, args.variants, args.min_runs, list(COLUMNS))

    fig, (ax, cov_ax) = plt.subplots(2, 1, figsize=(10, 7), sharex=True,
                                     gridspec_kw={"height_ratios": [3, 2]})
    notes = []
    for c in curves:
        classic = c["rmse_m"] / c["crlb_root_trace_m"]
        for values, style, width in ((c["bound_ratio_median"], "-", 1.7),
                                     (c["bound_ratio_p90"], ":", 1.1), (classic, "--", 1.1)):
            ax.plot(c["x"], np.where(values > 0, values, np.nan), style, color=c["colour"], linewidth=width)
        ax.plot([], [], "-", color=c["colour"], linewidth=4, label=c["name"])
        cov_ax.plot(c["x"], 100.0 * c["nees_coverage"], "-", color=c["colour"], linewidth=1.4)
        ok = np.isfinite(c["bound_ratio_median"])
        if ok.any():
            notes.append(f"{c['name']}: {np.median(c['bound_ratio_median'][ok]):.2f}")
    for style, text in (("-", "median over runs of error / $\\sqrt{\\mathrm{tr\\,CRLB}}$"),
                        (":", "its 90th percentile"),
                        ("--", "RMSE / $\\sqrt{\\mathrm{mean\\ tr\\,CRLB}}$")):
        ax.plot([], [], style, color="k", linewidth=1.2, label=text)
    ax.axhline(1.0, color="k", linewidth=0.8)
    ax.set_yscale("log")
    label_log_axis(ax.yaxis)
    ax.set_ylabel("error / bound")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="best", framealpha=0.9)
    cov_ax.axhline(95.0, color="k", linewidth=0.8, linestyle="--")
    cov_ax.set_ylim(0, 100)
    cov_ax.set_ylabel("NEES inside its\n95 % interval [% of runs]")
    cov_ax.set_xlabel("time to go [s]")
    cov_ax.grid(alpha=0.3)
    ax.invert_xaxis()  # time runs left to right toward the closest approach
    for a in (ax, cov_ax):
        a.axvline(0, color="k", linewidth=0.8, linestyle=":")
    title = (f"{pretty_object(args.object)}: per-run efficiency and NEES coverage over the runs of "
             f"{table.path.parent.name or table.path}")
    if notes:
        title += "\nmedian ratio over the bins: " + "; ".join(notes)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    plt.close(fig)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
