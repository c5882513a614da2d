#!/usr/bin/python3
"""S-1 against the false-alarm rate and against the detection probability, per data associator.

Reads the bands.csv of one or more `avoidlab compare` outputs whose
variants are named ASSOC_pdP_faR (gnn_pd0.9_fa1, ...), plus "ideal" and
"perfect_pd0.9_fa1" (experiments/studies/clutter_sweep_*.toml). Left:
S-1 against R at P_D 0.9; right: S-1 against P against 1 false alarm per
frame; the 95 % Wilson interval of each point as error bars, the ideal
camera as a dashed line.

    experiments/plots/clutter_sweep.py results/compare/clutter_sweep_bank_tuned=bank \
        results/compare/clutter_sweep_particle_filter=PF -o clutter_sweep.png
"""
import argparse
import pathlib
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from plot_common import Table  # noqa: E402

NAME = re.compile(r"^(gnn|pda|perfect)_pd([0-9.]+)_fa([0-9.]+)$")


def s1_rows(path):
    table = Table(path / "bands.csv" if path.is_dir() else path)
    table.require("variant", "scope", "band", "percent", "lo", "hi")
    scopes = table.unique("scope")
    scope = "all" if "all" in scopes else "obstacle1"
    rows = table.where((table["scope"] == scope) & (table["band"] == 1))
    return {v: (p, lo, hi) for v, p, lo, hi in
            zip(rows["variant"], rows["percent"], rows["lo"], rows["hi"])}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("studies", nargs="+",
                        help="DIR or DIR=LABEL: a compare output (or its bands.csv)")
    parser.add_argument("-o", "--output", type=pathlib.Path, default=pathlib.Path("clutter_sweep.png"))
    args = parser.parse_args(argv)

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    markers = {"gnn": "o", "pda": "s"}
    for k, spec in enumerate(args.studies):
        path, _, label = spec.partition("=")
        label = label or pathlib.Path(path).name
        s1 = s1_rows(pathlib.Path(path))
        colour = f"C{k}"
        for assoc in ("gnn", "pda"):
            fa, pd = [], []
            for v, value in s1.items():
                m = NAME.match(v)
                if not m or m.group(1) != assoc:
                    continue
                p, r = float(m.group(2)), float(m.group(3))
                if p == 0.9:
                    fa.append((r, *value))
                if r == 1.0:
                    pd.append((p, *value))
            for ax, points in ((left, fa), (right, pd)):
                if not points:
                    continue
                x, y, lo, hi = (np.array(c) for c in zip(*sorted(points)))
                ax.errorbar(x, y, yerr=[y - lo, hi - y], marker=markers[assoc], color=colour,
                            linestyle="-" if assoc == "gnn" else "--", capsize=3,
                            label=f"{label}, {assoc}")
        if "ideal" in s1:
            for ax in (left, right):
                ax.axhline(s1["ideal"][0], color=colour, linestyle=":", linewidth=1,
                           label=f"{label}, ideal camera")
    left.set_xlabel("false alarms per frame (P_D 0.9)")
    right.set_xlabel("detection probability P_D (1 false alarm per frame)")
    left.set_ylabel("S-1 [%]")
    for ax in (left, right):
        ax.grid(alpha=0.3)
    right.legend(fontsize=8, loc="lower right")
    fig.suptitle("S-1 under clutter and missed detections, Table 2 scenario")
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
