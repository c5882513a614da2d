#!/usr/bin/python3
"""Sigma-bound test of one object's estimate in one run (the paper's Figs 11-12).

From `avoidlab run`'s trace.csv: each native state error (estimate minus
truth, angles wrapped) against time inside the +-1, 2, 3 sigma envelopes of
the filter's own covariance (sqrt of P_ii), with the share of steps inside
each.

    avoidlab run --run-index 3 --set scenario.obstacles=2 --out results/run3
    experiments/plots/sigma_bounds.py results/run3/trace.csv --object ob1 -o run3_sigma_ob1.png
"""
import argparse
import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from plot_common import Table, pretty_object, trace_objects, trace_prefix  # noqa: E402

DEFAULT_COMPONENTS = "r [m],theta [rad],phi [rad]"
SHADES = ((3, "0.88"), (2, "0.76"), (1, "0.62"))  # outermost first


def gaussian_inside(k):
    """Probability that a normal variable lies within k sigma."""
    return math.erf(k / math.sqrt(2))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("trace_csv", type=pathlib.Path)
    parser.add_argument("-o", "--output", type=pathlib.Path, default=pathlib.Path("sigma_bounds.png"))
    parser.add_argument("--object", default="ob1",
                        help="object prefix of the trace: ob1 (default), ob2 or dest "
                             "(obstacle1, obstacle2, destination also accepted)")
    parser.add_argument("--components", default=DEFAULT_COMPONENTS,
                        help="comma-separated labels of the native components "
                             f"(default: '{DEFAULT_COMPONENTS}': the spherical EKF's range, "
                             "azimuth, elevation)")
    parser.add_argument("--phase", choices=("all", "closed_loop", "prerun"), default="all",
                        help="steps to plot and count (default: all)")
    parser.add_argument("--ylim-quantile", type=float, default=0.95, metavar="Q",
                        help="y range of each panel: 1.1 times the Q quantile over the steps of "
                             "max(|error|, 3 sigma), so the first steps' large sigma does not flatten "
                             "the rest (default 0.95; 1: everything)")
    parser.add_argument("--log", action="store_true",
                        help="plot |error| and the k sigma bounds on a log axis "
                             "(shows the late, small errors)")
    parser.add_argument("--title", help="figure title (default: the trace's folder and the object)")
    args = parser.parse_args(argv)

    trace = Table(args.trace_csv)
    obj = trace_prefix(args.object)
    if obj not in trace_objects(trace):
        raise SystemExit(f"error: {args.trace_csv}: no object '{args.object}' "
                         f"(there are: {', '.join(trace_objects(trace))})")
    labels = [c.strip() for c in args.components.split(",")]
    if len(labels) != 3:
        raise SystemExit(f"error: --components needs 3 comma-separated labels, got {len(labels)}")
    errors = [f"{obj}_nerr{i}" for i in range(3)]
    variances = [f"{obj}_P{i}{i}" for i in range(3)]
    missing = [c for c in errors + variances if c not in trace]
    if missing:
        raise SystemExit(f"error: {args.trace_csv}: missing column(s) {', '.join(missing)} "
                         "(the native errors are written by newer avoidlab runs)")

    t = trace["t"]
    keep = np.ones(trace.rows, bool) if args.phase == "all" else trace["phase"] == args.phase
    if not keep.any():
        raise SystemExit(f"error: {args.trace_csv}: no {args.phase} steps")
    reinit = np.flatnonzero((trace["phase"][1:] == "closed_loop") & (trace["phase"][:-1] == "prerun"))

    fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    summary = []
    for ax, label, err_col, var_col in zip(axes, labels, errors, variances):
        err = np.where(keep, trace[err_col], np.nan)
        sigma = np.sqrt(np.where(keep, trace[var_col], np.nan))
        valid = np.isfinite(err) & np.isfinite(sigma)
        n = int(np.count_nonzero(valid))
        inside = {k: np.count_nonzero(np.abs(err[valid]) <= k * sigma[valid]) / n if n else float("nan")
                  for k in (1, 2, 3)}
        summary.append(f"{label}: " + " ".join(f"{100 * inside[k]:.1f}%" for k in (1, 2, 3)))
        floor = 1e-3 * np.min(sigma[valid]) if args.log and n else 0.0
        for k, shade in SHADES:
            bound = f"{k}$\\sigma$" if args.log else f"$\\pm{k}\\sigma$"
            ax.fill_between(t, floor if args.log else -k * sigma, k * sigma, where=np.isfinite(sigma),
                            color=shade, linewidth=0,
                            label=f"{bound}: {100 * inside[k]:.1f} % inside "
                                  f"(Gaussian {100 * gaussian_inside(k):.1f} %)")
        if args.log:
            ax.plot(t, np.abs(err), color="C3", linewidth=0.9, label="|error| (estimate - truth)")
            ax.set_yscale("log")
        else:
            ax.plot(t, err, color="C3", linewidth=0.9, label="error (estimate - truth)")
            ax.axhline(0, color="k", linewidth=0.5)
        for i in reinit:
            ax.axvline(t[i + 1], color="k", linestyle="--", linewidth=0.8,
                       label="end of pre-run (estimator restarted)" if i == reinit[0] else None)
        top = 0.0
        if n and args.ylim_quantile < 1:
            top = 1.1 * np.quantile(np.maximum(np.abs(err[valid]), 3 * sigma[valid]), args.ylim_quantile)
        bottom = max(1e2 * floor, np.quantile(np.abs(err[valid]), 0.01)) if n else 0.0
        if top > 0 and not args.log:
            ax.set_ylim(-top, top)
        elif top > bottom > 0:
            ax.set_ylim(bottom, top)
        ax.set_ylabel(f"{'|error|' if args.log else 'error'} in {label}")
        ax.set_title(f"{label}: {n} steps", fontsize=9, loc="left")
        ax.grid(alpha=0.3)
        # The error, then the envelopes innermost first, then the restart.
        entries = sorted(zip(*ax.get_legend_handles_labels()),
                         key=lambda e: (0, "") if "error" in e[1] else (1, e[1]))
        ax.legend(*zip(*entries), fontsize=7, loc="best" if args.log else "upper right", framealpha=0.9)
    axes[-1].set_xlabel("t [s]")
    axes[-1].set_xlim(t[keep][0], t[keep][-1])
    fig.suptitle(f"{args.title or (args.trace_csv.parent.name or str(args.trace_csv))}: "
                 f"sigma-bound test of the {pretty_object(obj)} estimate"
                 + ("" if args.phase == "all" else f" ({args.phase} steps)"))
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    plt.close(fig)
    print(f"wrote {args.output}; inside 1/2/3 sigma: " + "; ".join(summary))


if __name__ == "__main__":
    main()
