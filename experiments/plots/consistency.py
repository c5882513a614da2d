#!/usr/bin/python3
"""Filter consistency (ANEES, ANIS) over the runs of `avoidlab compare`.

ANEES (inertial and native coordinates) and ANIS of one object against time,
or against time to go to its closest approach, one line per variant, inside
the two-sided 95 % chi-square acceptance band for the number of runs at each
point; the bottom panel shows that number.

    avoidlab compare --out results/compare ...
    experiments/plots/consistency.py results/compare --object obstacle1 -o consistency.png
    experiments/plots/consistency.py results/compare --x tgo -o consistency_tgo.png
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from plot_common import (SERIES_X, add_series_arguments, label_log_axis,  # noqa: E402
                         object_rows, pretty_object, series_table, variant_curves)

# column, panel title, band columns, degrees of freedom (the expected value)
STATISTICS = (
    ("anees_inertial", "ANEES, inertial position", ("nees_lo", "nees_hi"), 3),
    ("anees_native", "ANEES, native coordinates", ("nees_lo", "nees_hi"), 3),
    ("anis", "ANIS (bearing innovations)", ("nis_lo", "nis_hi"), 2),
)


def differing_band(first, other, lo, hi):
    """other's (lo, hi) band, NaN wherever first has the same band at the same x."""
    out = []
    for edge in (lo, hi):
        mine = dict(zip(first["x"], first[edge]))
        values = other[edge].copy()
        for j, x in enumerate(other["x"]):
            if x in mine and (np.isclose(mine[x], values[j]) or not np.isfinite(values[j])):
                values[j] = np.nan
        out.append(values)
    return out


def choose_log(values, mode):
    """Log scale when asked, or in auto mode when every value is positive
    and they span more than a factor 10."""
    if mode != "auto":
        return mode == "log"
    v = np.concatenate([a[np.isfinite(a)] for a in values]) if values else np.array([])
    return v.size > 0 and v.min() > 0 and v.max() / v.min() > 10


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("input", type=pathlib.Path,
                        help="compare output directory, or a series_time.csv / series_tgo.csv")
    parser.add_argument("-o", "--output", type=pathlib.Path, default=pathlib.Path("consistency.png"))
    parser.add_argument("--x", choices=tuple(SERIES_X), default="t",
                        help="t: against time (series_time.csv, default); "
                             "tgo: against time to go (series_tgo.csv)")
    parser.add_argument("--yscale", choices=("auto", "log", "linear"), default="auto",
                        help="auto (default): log where a panel spans more than a factor 10")
    add_series_arguments(parser)
    args = parser.parse_args(argv)

    table, x = series_table(args.input, args.x)
    rows = object_rows(table, args.object)
    stats = [s for s in STATISTICS if s[0] in rows]
    if not stats:
        raise SystemExit(f"error: {table.path}: none of the columns {', '.join(s[0] for s in STATISTICS)}")
    curves = variant_curves(rows, x, args.variants, args.min_runs,
                            {c for s in stats for c in (s[0], *s[2])})

    fig, axes = plt.subplots(len(stats) + 1, 1, figsize=(10, 2.8 * len(stats) + 2), sharex=True,
                             gridspec_kw={"height_ratios": [3] * len(stats) + [1.2]})
    for ax, (column, title, (lo, hi), dof) in zip(axes, stats):
        have_band = all(lo in c and hi in c for c in curves)
        if have_band:
            # The band depends only on the number of runs at each point: one
            # grey band for the first variant, lines for any that differ.
            first = curves[0]
            ax.fill_between(first["x"], first[lo], first[hi], color="0.82", linewidth=0, step="mid",
                            label="95 % $\\chi^2$ acceptance band"
                                  + (f" ({first['name']}'s runs)" if len(curves) > 1 else ""))
            for c in curves[1:]:
                edges = differing_band(first, c, lo, hi)
                if np.isfinite(edges[0]).any():
                    for k, values in enumerate(edges):
                        ax.step(c["x"], values, where="mid", color=c["colour"], linewidth=0.8, alpha=0.7,
                                linestyle="--", label=f"band for {c['name']}'s runs, where it differs"
                                if k == 0 else None)
        for c in curves:
            label = c["name"]
            if have_band:
                ok = np.isfinite(c[column]) & np.isfinite(c[lo]) & np.isfinite(c[hi])
                inside = np.count_nonzero((c[column][ok] >= c[lo][ok]) & (c[column][ok] <= c[hi][ok]))
                if ok.any():
                    label += f" (inside its band at {100 * inside / np.count_nonzero(ok):.0f} % of points)"
            ax.plot(c["x"], c[column], color=c["colour"], linewidth=1.2, label=label)
        ax.axhline(dof, color="k", linestyle="--", linewidth=0.8, label=f"expected value {dof} (dof)")
        log = choose_log([c[column] for c in curves], args.yscale)
        if log:
            ax.set_yscale("log")
            label_log_axis(ax.yaxis)
        # The y range covers every value and the band where most runs
        # contribute, not the band's flare where only a few remain.
        span = [c[column] for c in curves]
        if have_band:
            most = max(np.nanmax(c["runs"]) for c in curves) / 2
            span += [np.where(c["runs"] >= most, c[k], np.nan) for c in curves for k in (lo, hi)]
        span = np.concatenate([v[np.isfinite(v) & ((v > 0) if log else True)] for v in span] + [[dof]])
        low, high = span.min(), span.max()
        if log:
            ax.set_ylim(low / 1.3, high * 1.3)
        else:
            pad = 0.08 * (high - low)
            ax.set_ylim(min(low - pad, 0) if low >= 0 else low - pad, high + pad)
        ax.set_ylabel(column.replace("_", " "))
        ax.set_title(title, fontsize=10, loc="left")
        ax.grid(alpha=0.3, which="both" if ax.get_yscale() == "log" else "major")
        ax.legend(fontsize=7, loc="best", framealpha=0.9)
    runs_ax = axes[-1]
    for c in curves:
        runs_ax.step(c["x"], c["runs"], where="mid", color=c["colour"], linewidth=1)
    runs_ax.set_ylabel("runs")
    runs_ax.set_ylim(bottom=0)
    runs_ax.grid(alpha=0.3)
    runs_ax.set_xlabel(SERIES_X[x][1])
    if x == "tgo":
        runs_ax.invert_xaxis()  # time runs left to right toward the closest approach
        for ax in axes:
            ax.axvline(0, color="k", linewidth=0.8, linestyle=":")
        axes[0].text(0, 1.01, " closest approach", transform=axes[0].get_xaxis_transform(), fontsize=7,
                     ha="left", va="bottom")
    fig.suptitle(f"{pretty_object(args.object)}: filter consistency over the runs of "
                 f"{table.path.parent.name or table.path}")
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    plt.close(fig)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
