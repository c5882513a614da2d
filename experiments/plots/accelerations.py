#!/usr/bin/python3
"""Commanded lateral accelerations a_y, a_z in g against time (the paper's Figs 9-10).

From `avoidlab run`'s trace.csv, with the phases shaded (pre-run, steering
past each obstacle), the saturated steps marked and the closest approach to
each obstacle dotted.

    avoidlab run --run-index 3 --set scenario.obstacles=2 --out results/run3
    experiments/plots/accelerations.py results/run3/trace.csv -o run3_accel.png
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from plot_common import (G0, OBSTACLE_COLOURS, Table, phase_style, pretty_object, segments,  # noqa: E402
                         step_phases, trace_objects)


def closest_approach(trace, obj):
    """(time, distance) of the UAV's closest approach to an object's truth."""
    d = np.sqrt(sum((trace[f"{obj}_true_{c}"] - trace[c]) ** 2 for c in "xyz"))
    if not np.isfinite(d).any():
        return None
    i = int(np.nanargmin(d))
    return trace["t"][i], d[i]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("trace_csv", type=pathlib.Path)
    parser.add_argument("-o", "--output", type=pathlib.Path, default=pathlib.Path("accelerations.png"))
    parser.add_argument("--limit", type=float,
                        help="also draw the acceleration limit +-LIMIT [m/s^2] "
                             "(uav.acceleration_limit, 20 by default)")
    parser.add_argument("--title", help="figure title (default: the trace's folder)")
    args = parser.parse_args(argv)

    trace = Table(args.trace_csv)
    trace.require("t", "phase", "a_y", "a_z")
    t = trace["t"]
    saturated = trace["saturated"] == 1 if "saturated" in trace else np.zeros(trace.rows, bool)
    spans = [(key, t[start], t[min(stop, trace.rows - 1)])
             for key, start, stop in segments(step_phases(trace))
             if key == "prerun" or key.startswith("avoid")]
    events = [(pretty_object(o), closest_approach(trace, o)) for o in trace_objects(trace) if o != "dest"]

    fig, axes = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True)
    for ax, name in zip(axes, ("a_y", "a_z")):
        g = trace[name] / G0
        ax.plot(t, g, color="k", linewidth=1.0)
        if saturated.any():
            ax.plot(t[saturated], g[saturated], "r.", markersize=3,
                    label=f"saturated ({np.count_nonzero(saturated)} steps)")
        labelled = set()
        for key, start, stop in spans:
            label, _, colour = phase_style(key)
            ax.axvspan(start, stop, color="0.88" if key == "prerun" else colour,
                       alpha=1 if key == "prerun" else 0.12, linewidth=0, zorder=0,
                       label=None if label in labelled else label)
            labelled.add(label)
        for k, (label, event) in enumerate(events):
            if event:
                ax.axvline(event[0], color=OBSTACLE_COLOURS[k % len(OBSTACLE_COLOURS)],
                           linestyle=":", linewidth=1.3,
                           label=f"closest approach, {label}: {event[1]:.1f} m at {event[0]:.1f} s")
        if args.limit:
            for sign in (1, -1):
                ax.axhline(sign * args.limit / G0, color="0.35", linestyle="-.", linewidth=0.9,
                           label=f"limit {args.limit:g} m/s$^2$" if sign > 0 else None)
        ax.axhline(0, color="0.5", linewidth=0.5)
        peak = np.nanmax(np.abs(g)) if np.isfinite(g).any() else 0.0
        ax.set_ylabel(f"${name}$ [g]")
        ax.set_title(f"${name}$: peak $|{name}|$ = {peak:.2f} g = {peak * G0:.1f} m/s$^2$", fontsize=10)
        ax.secondary_yaxis("right", functions=(lambda v: v * G0, lambda v: v / G0)).set_ylabel("[m/s$^2$]")
        ax.grid(alpha=0.3)
    # One legend for both panels (the same phases and events), below them.
    handles, labels = axes[0].get_legend_handles_labels()
    extra = [(h, lab) for h, lab in zip(*axes[1].get_legend_handles_labels()) if lab not in labels]
    fig.legend(handles + [h for h, _ in extra], labels + [lab for _, lab in extra],
               fontsize=8, loc="lower center", ncol=2, frameon=False)
    rows = (len(labels) + len(extra) + 1) // 2
    axes[-1].set_xlabel("t [s]")
    axes[-1].set_xlim(t[0], t[-1])
    fig.suptitle(f"{args.title or args.trace_csv.parent.name or args.trace_csv}: "
                 f"commanded lateral accelerations (g = {G0} m/s$^2$)")
    fig.tight_layout(rect=(0, 0.035 * rows, 1, 1))
    fig.savefig(args.output, dpi=120)
    plt.close(fig)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
