#!/usr/bin/python3
"""RMSE of one object's estimate against the Cramér-Rao bound over the runs of `avoidlab compare`.

Against time to go to its closest approach: the RMSE (solid), the root trace
of the CRLB (dotted) and the CRLB on the range standard deviation (dashed),
one colour per variant.

    avoidlab compare --out results/compare ...
    experiments/plots/rmse_crlb.py results/compare --object obstacle1 -o rmse_crlb.png
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from plot_common import (SERIES_X, add_series_arguments, label_log_axis,  # noqa: E402
                         object_rows, pretty_object, series_table, variant_curves)

LINES = (  # column, style, legend text
    ("rmse_m", "-", "RMSE of the estimate"),
    ("crlb_root_trace_m", ":", r"$\sqrt{\mathrm{tr}\,\mathrm{CRLB}}$ (position)"),
    ("crlb_range_sigma_m", "--", "CRLB range $\\sigma$ (along the line of sight)"),
)


def same_curve(a, b, column):
    """True when curves a and b agree on column wherever both have a value."""
    common, ia, ib = np.intersect1d(a["x"], b["x"], return_indices=True)
    ya, yb = a[column][ia], b[column][ib]
    ok = np.isfinite(ya) & np.isfinite(yb)
    return bool(ok.any() and np.allclose(ya[ok], yb[ok], rtol=1e-9, atol=0)
                and np.array_equal(np.isfinite(ya), np.isfinite(yb)))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("input", type=pathlib.Path,
                        help="compare output directory (its series_tgo.csv is read), or a series CSV")
    parser.add_argument("-o", "--output", type=pathlib.Path, default=pathlib.Path("rmse_crlb.png"))
    parser.add_argument("--x", choices=tuple(SERIES_X), default="tgo",
                        help="tgo: against time to go (series_tgo.csv, default); "
                             "t: against time (series_time.csv)")
    add_series_arguments(parser)
    parser.add_argument("--linear", action="store_true", help="linear y axis (default: log)")
    args = parser.parse_args(argv)

    table, x = series_table(args.input, args.x)
    rows = object_rows(table, args.object)
    lines = [line for line in LINES if line[0] in rows]
    if not lines:
        raise SystemExit(f"error: {table.path}: none of the columns {', '.join(line[0] for line in LINES)}")

    curves = variant_curves(rows, x, args.variants, args.min_runs, [c for c, _, _ in lines])
    if not args.linear:
        for curve in curves:
            for column, _, _ in lines:
                curve[column] = np.where(curve[column] > 0, curve[column], np.nan)
    # The bound depends on the flown trajectories only; when every variant
    # has the same, draw it once in black.
    bounds = [c for c, _, _ in lines if c != "rmse_m"]
    shared = len(curves) > 1 and all(same_curve(curves[0], c, b) for c in curves[1:] for b in bounds)

    fig, (ax, runs_ax) = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True,
                                      gridspec_kw={"height_ratios": [4, 1]})
    ratio_notes = []
    for c in curves:
        for column, style, _ in lines:
            if column in bounds and shared:
                if c is curves[0]:
                    ax.plot(c["x"], c[column], style, color="k", linewidth=1.1)
                continue
            ax.plot(c["x"], c[column], style, color=c["colour"], linewidth=1.6 if style == "-" else 1.1)
        ax.plot([], [], "-", color=c["colour"], linewidth=4, label=c["name"])
        runs_ax.step(c["x"], c["runs"], where="mid", color=c["colour"], linewidth=1)
        if "rmse_m" in c and "crlb_root_trace_m" in c:
            r = c["rmse_m"] / c["crlb_root_trace_m"]
            ok = np.isfinite(r)
            if ok.any():
                ratio_notes.append(f"{c['name']}: median RMSE / $\\sqrt{{\\mathrm{{tr}}}}$ CRLB "
                                   f"= {np.median(r[ok]):.2f}")
    for column, style, text in lines:
        if column in bounds and shared:
            text += ", the same for every variant"
        ax.plot([], [], style, color="k", linewidth=1.2, label=text)
    if not args.linear:
        ax.set_yscale("log")
        label_log_axis(ax.yaxis)
    runs_ax.set_xlabel(SERIES_X[x][1])
    runs_ax.set_ylabel("runs")
    runs_ax.set_ylim(bottom=0)
    runs_ax.grid(alpha=0.3)
    ax.set_ylabel("position error / bound [m]")
    if x == "tgo":
        ax.invert_xaxis()  # time runs left to right toward the closest approach
        for a in (ax, runs_ax):
            a.axvline(0, color="k", linewidth=0.8, linestyle=":")
    ax.grid(alpha=0.3, which="both" if not args.linear else "major")
    ax.legend(fontsize=8, loc="best", framealpha=0.9)
    title = (f"{pretty_object(args.object)}: estimate error against the Cramér-Rao bound over the runs of "
             f"{table.path.parent.name or table.path}")
    if ratio_notes:
        # Two notes per line, so that four variants fit the figure's width.
        lines = ["; ".join(ratio_notes[i:i + 2]) for i in range(0, len(ratio_notes), 2)]
        title += "\n" + "\n".join(lines)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    plt.close(fig)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
