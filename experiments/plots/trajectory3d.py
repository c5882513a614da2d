#!/usr/bin/python3
"""3-D, XY and XZ views of one episode's flight (the paper's Figs 7-8).

From `avoidlab run`'s trace.csv: the UAV path by phase (pre-run, then closed
loop steering past an obstacle, to the destination, or coasting after
arrival), the true obstacles with their safety spheres, the smoothed
estimates guidance saw, and the destination.

    avoidlab run --run-index 3 --set scenario.obstacles=2 --out results/run3
    experiments/plots/trajectory3d.py results/run3/trace.csv -o run3_3d.png
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from plot_common import (OBSTACLE_COLOURS, Table, phase_style, pretty_object,  # noqa: E402
                         segments, step_phases, trace_objects)


def first_finite(values):
    finite = values[np.isfinite(values)]
    return finite[0] if finite.size else np.nan


def last_finite_row(table, columns):
    ok = np.all([np.isfinite(table[c]) for c in columns], axis=0)
    idx = np.flatnonzero(ok)
    return idx[-1] if idx.size else None


def sphere(ax, centre, radius, colour):
    u, v = np.mgrid[0:2 * np.pi:25j, 0:np.pi:13j]
    ax.plot_wireframe(centre[0] + radius * np.cos(u) * np.sin(v),
                      centre[1] + radius * np.sin(u) * np.sin(v),
                      centre[2] + radius * np.cos(v),
                      color=colour, linewidth=0.4, alpha=0.5)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("trace_csv", type=pathlib.Path)
    parser.add_argument("-o", "--output", type=pathlib.Path, default=pathlib.Path("trajectory3d.png"))
    parser.add_argument("--safety-radius", type=float, default=20.0,
                        help="safety-sphere radius d drawn around each obstacle [m] (default 20)")
    parser.add_argument("--equal-aspect", action="store_true",
                        help="equal scales in the XY and XZ views (the lateral manoeuvre then looks flat)")
    parser.add_argument("--title", help="figure title (default: the trace's folder)")
    args = parser.parse_args(argv)

    trace = Table(args.trace_csv)
    trace.require("t", "phase", "x", "y", "z")
    objects = trace_objects(trace)
    obstacles = [p for p in objects if p != "dest"]
    keys = step_phases(trace)
    xyz = {c: trace[c] for c in "xyz"}

    fig = plt.figure(figsize=(15, 7.5))
    grid = fig.add_gridspec(2, 2, width_ratios=(1.05, 1.0))
    ax3 = fig.add_subplot(grid[:, 0], projection="3d")
    ax_xy = fig.add_subplot(grid[0, 1])
    ax_xz = fig.add_subplot(grid[1, 1], sharex=ax_xy)
    views = ((ax_xy, "y"), (ax_xz, "z"))

    labelled = set()
    for key, start, stop in segments(keys):
        label, style, colour = phase_style(key)
        if label in labelled:
            label = None
        labelled.add(label)
        sl = slice(start, stop)
        ax3.plot(xyz["x"][sl], xyz["y"][sl], xyz["z"][sl], style, color=colour, linewidth=1.8, label=label)
        for ax, lateral in views:
            ax.plot(xyz["x"][sl], xyz[lateral][sl], style, color=colour, linewidth=1.8, zorder=4)

    ax3.plot([xyz["x"][0]], [xyz["y"][0]], [xyz["z"][0]], "ko", markersize=5, label="start")
    for ax, lateral in views:
        ax.plot([xyz["x"][0]], [xyz[lateral][0]], "ko", markersize=5)

    for obj in objects:
        is_dest = obj == "dest"
        number = int(obj[2:]) if obj[2:].isdigit() else 1  # ob<k>: the colour of its avoidance phase
        colour = "C2" if is_dest else OBSTACLE_COLOURS[(number - 1) % len(OBSTACLE_COLOURS)]
        name = pretty_object(obj)
        true = np.array([first_finite(trace[f"{obj}_true_{c}"]) for c in "xyz"])
        smooth = [f"{obj}_smooth_{c}" for c in "xyz"]
        have_smooth = all(c in trace for c in smooth)
        marker = "*" if is_dest else "X"
        size = 14 if is_dest else 9
        ax3.plot(*([v] for v in true), marker, color=colour, markersize=size, markeredgecolor="k",
                 linestyle="none", label=f"{name}, true")
        if not is_dest:
            sphere(ax3, true, args.safety_radius, colour)
        if have_smooth:
            ax3.plot(trace[smooth[0]], trace[smooth[1]], trace[smooth[2]], ".", color=colour,
                     markersize=1, alpha=0.5)
            ax3.plot([], [], ".", color=colour, markersize=5, label=f"{name}, smoothed estimate (every step)")
            last = last_finite_row(trace, smooth)
        for ax, lateral in views:
            li = "xyz".index(lateral)
            ax.plot([true[0]], [true[li]], marker, color=colour, markersize=size,
                    markeredgecolor="k", zorder=5)
            if not is_dest:
                ax.add_patch(plt.Circle((true[0], true[li]), args.safety_radius, fill=False,
                                        color=colour, linestyle="--", linewidth=1))
            if have_smooth:
                ax.plot(trace[smooth[0]], trace[smooth[li]], ".", color=colour, markersize=1.5,
                        alpha=0.35, zorder=2)
                if last is not None:
                    ax.plot([trace[smooth[0]][last]], [trace[smooth[li]][last]], "o", color=colour,
                            markersize=6, markerfacecolor="none", zorder=5)
    # Legend-only entries for the 2-D markers.
    ax_xy.plot([], [], "o", color="0.3", markerfacecolor="none", label="last smoothed estimate")
    if obstacles:
        ax_xy.plot([], [], "--", color="0.3", linewidth=1,
                   label=f"safety circle d = {args.safety_radius:g} m")

    ax3.set_xlabel("x [m]")
    ax3.set_ylabel("y [m]")
    ax3.set_zlabel("z [m]")
    ax3.set_title("3-D view")
    ax3.legend(fontsize=7, loc="upper left", framealpha=0.85)
    for ax, lateral in views:
        ax.set_ylabel(f"{lateral} [m]")
        ax.grid(alpha=0.3)
        if args.equal_aspect:
            ax.set_aspect("equal", adjustable="datalim")
    ax_xy.set_title("XY view (top)")
    ax_xz.set_title("XZ view (side)")
    ax_xz.set_xlabel("x [m]")
    ax_xy.legend(fontsize=7, loc="best")
    closed = np.array([k != "prerun" for k in keys])
    flight = trace["t"][-1]
    prerun = trace["t"][np.argmax(closed)] if closed.any() else flight
    fig.suptitle(f"{args.title or args.trace_csv.parent.name or args.trace_csv}: "
                 f"{flight:.1f} s flight, {prerun:.1f} s pre-run, {len(obstacles)} obstacle(s)")
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    plt.close(fig)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
