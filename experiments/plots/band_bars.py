#!/usr/bin/python3
"""Success bands S-1..S-5 of every variant of `avoidlab compare` (the paper's Tables 2-4).

Grouped bars from its bands.csv, with the 95 % Wilson interval of each
percentage as error bars.

    avoidlab compare --out results/compare ...
    experiments/plots/band_bars.py results/compare/bands.csv --scope all -o bands.png
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from plot_common import Table, pretty_object, select_variants, variant_colours  # noqa: E402

SCOPE_TEXT = {"all": "every obstacle"}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bands_csv", type=pathlib.Path,
                        help="bands.csv of `avoidlab compare` (or its output directory)")
    parser.add_argument("-o", "--output", type=pathlib.Path, default=pathlib.Path("band_bars.png"))
    parser.add_argument("--scope", default="all",
                        help="all (default; obstacle1 when the file has no 'all' rows), "
                             "obstacle1 or obstacle2")
    parser.add_argument("--variants", help="comma-separated variants to draw, in this order (default: all)")
    parser.add_argument("--no-values", action="store_true", help="do not print the percentage on each bar")
    args = parser.parse_args(argv)

    path = args.bands_csv / "bands.csv" if args.bands_csv.is_dir() else args.bands_csv
    table = Table(path)
    table.require("variant", "scope", "band", "successes", "trials", "percent", "lo", "hi")
    scopes = table.unique("scope")
    scope = args.scope
    if scope not in scopes:
        if scope == "all" and "obstacle1" in scopes:
            print(f"{path}: no scope 'all', showing obstacle1")
            scope = "obstacle1"
        else:
            raise SystemExit(f"error: {path}: no scope '{scope}' (there are: {', '.join(scopes)})")
    rows = table.where(table["scope"] == scope)
    variants = select_variants(rows, args.variants)
    colours = variant_colours(table)
    bands = sorted({int(b) for b in rows["band"]})

    width = 0.8 / len(variants)
    fig, ax = plt.subplots(figsize=(max(8, 3 + 0.6 * len(bands) * len(variants)), 4.8))
    for i, variant in enumerate(variants):
        v = rows.where(rows["variant"] == variant)
        by_band = {int(b): k for k, b in enumerate(v["band"])}
        pct = np.array([v["percent"][by_band[b]] if b in by_band else np.nan for b in bands])
        lo = np.array([v["lo"][by_band[b]] if b in by_band else np.nan for b in bands])
        hi = np.array([v["hi"][by_band[b]] if b in by_band else np.nan for b in bands])
        trials = sorted({int(n) for n in v["trials"] if np.isfinite(n)})
        runs = "/".join(str(n) for n in trials)
        pos = np.arange(len(bands)) + (i - (len(variants) - 1) / 2) * width
        errors = np.clip([pct - lo, hi - pct], 0, None)  # rounding at 0 and 100 %
        ax.bar(pos, pct, width * 0.92, color=colours[variant], label=f"{variant} ({runs} runs)",
               yerr=errors, capsize=3, error_kw={"elinewidth": 1, "ecolor": "k"})
        if not args.no_values:
            for x, p, h in zip(pos, pct, hi):
                if np.isfinite(p):
                    ax.text(x, h + 1.5, f"{p:.1f}", ha="center", va="bottom", fontsize=7)
    ax.set_xticks(np.arange(len(bands)), [f"S-{b}" for b in bands])
    ax.set_xlabel("success band S-k (paper Table 1): closest approach within $\\pm$10k % of the "
                  "safety radius d,\nand destination miss < 10 m")
    ax.set_ylabel("runs in the band [%]")
    ax.set_ylim(0, 110)
    ax.set_yticks(range(0, 101, 20))
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(f"{path.parent.name or path}: success bands, {SCOPE_TEXT.get(scope, pretty_object(scope))} "
                 f"(error bars: 95 % Wilson interval)", fontsize=10)
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    plt.close(fig)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
