#!/usr/bin/python3
"""Every plot of an `avoidlab compare` output directory and/or of one run's trace.csv.

For a compare directory: the consistency (against time and time to go),
RMSE against CRLB, success-band and baseline closest-approach plots, in
DIR/plots/. For a run's trace.csv (--trace): the 3-D trajectory,
accelerations and sigma-bound plots, next to it. Without matplotlib it says
so and makes nothing (exit 0).

    avoidlab compare --out results/compare ...
    experiments/plots/make_all.py results/compare
    avoidlab run --run-index 3 --out results/run3
    experiments/plots/make_all.py --trace results/run3/trace.csv
"""
import argparse
import json
import pathlib
import sys
import traceback

HERE = pathlib.Path(__file__).resolve().parent
COMPARE_INPUTS = ("bands.csv", "series_time.csv", "series_tgo.csv")
def check_inputs(args):
    """Every input file, before anything is made."""
    missing = []
    if args.compare_dir is not None:
        if not args.compare_dir.is_dir():
            missing.append(f"{args.compare_dir}: no such directory")
        else:
            missing += [f"{args.compare_dir / f}: no such file (not an `avoidlab compare` output?)"
                        for f in COMPARE_INPUTS if not (args.compare_dir / f).is_file()]
    if args.trace is not None and not args.trace.is_file():
        missing.append(f"{args.trace}: no such file")
    if missing:
        raise SystemExit("error: " + "\nerror: ".join(missing))


def baseline_variant(compare_dir, bands, wanted):
    """--baseline, else the manifest's "baseline", else the first variant of bands.csv."""
    variants = bands.unique("variant")
    if wanted:
        if wanted not in variants:
            raise SystemExit(f"error: --baseline {wanted}: not a variant of {bands.path} "
                             f"(there are: {', '.join(variants)})")
        return wanted, "--baseline"
    manifest = compare_dir / "manifest.json"
    if manifest.is_file():
        try:
            name = json.loads(manifest.read_text()).get("baseline")
        except (ValueError, AttributeError):
            name = None
        if isinstance(name, str) and name:
            return name, "manifest.json"
    return variants[0], "first variant in bands.csv"


def compare_jobs(compare_dir, baseline_name):
    import closest_approach
    import band_bars
    import bound_ratio
    import consistency
    import range_bias
    import rmse_crlb
    from plot_common import Table

    bands = Table(compare_dir / "bands.csv")
    baseline, source = baseline_variant(compare_dir, bands, baseline_name)
    out = compare_dir / "plots"
    out.mkdir(exist_ok=True)
    jobs, notes = [], []
    jobs.append(("band_bars", band_bars.main,
                 [str(compare_dir / "bands.csv"), "-o", str(out / "band_bars.png")]))
    series = {x: Table(compare_dir / f"series_{name}.csv") for x, name in (("t", "time"), ("tgo", "tgo"))}
    for obj in series["t"].unique("object"):
        jobs.append((f"consistency {obj}", consistency.main,
                     [str(compare_dir), "--object", obj, "-o", str(out / f"consistency_time_{obj}.png")]))
    for obj in series["tgo"].unique("object"):
        jobs.append((f"consistency {obj} (tgo)", consistency.main,
                     [str(compare_dir), "--x", "tgo", "--object", obj,
                      "-o", str(out / f"consistency_tgo_{obj}.png")]))
        jobs.append((f"rmse_crlb {obj}", rmse_crlb.main,
                     [str(compare_dir), "--object", obj, "-o", str(out / f"rmse_crlb_{obj}.png")]))
        if "bound_ratio_median" in series["tgo"].columns:
            jobs.append((f"bound_ratio {obj}", bound_ratio.main,
                         [str(compare_dir), "--object", obj, "-o", str(out / f"bound_ratio_{obj}.png")]))
        if "range_err_rel_median" in series["tgo"].columns:
            jobs.append((f"range_bias {obj}", range_bias.main,
                         [str(compare_dir), "--object", obj, "--symlog",
                          "-o", str(out / f"range_bias_{obj}.png")]))
    runs = compare_dir / "variants" / baseline / "runs.csv"
    if not runs.is_file():
        notes.append(f"no closest-approach plot: {runs} not found (baseline '{baseline}', {source})")
    else:
        header = runs.read_text().split("\n", 1)[0].split(",")
        if not any(c.startswith("D") and c.endswith("_over_d") for c in header) or "status" not in header:
            notes.append(f"no closest-approach plot: {runs} has no D<k>_over_d or status column")
        else:
            jobs.append((f"closest_approach {baseline}", closest_approach.main,
                         [str(runs), "-o", str(out / f"closest_approach_{baseline}.png")]))
            notes.append(f"closest approach of the baseline '{baseline}' ({source})")
    return jobs, notes


def run_manifest(trace_path):
    """The manifest.json beside a trace as a dict, or {}."""
    manifest = trace_path.parent / "manifest.json"
    try:
        data = json.loads(manifest.read_text())
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def trace_jobs(trace_path):
    import accelerations
    import sigma_bounds
    import trajectory3d
    from plot_common import Table, trace_objects

    out = trace_path.parent
    manifest = run_manifest(trace_path)
    config = manifest.get("config", {}) if isinstance(manifest.get("config"), dict) else {}
    tracks = manifest.get("tracks", {}) if isinstance(manifest.get("tracks"), dict) else {}
    radius = config.get("scenario", {}).get("safety_radius")
    jobs = [("trajectory3d", trajectory3d.main,
             [str(trace_path), "-o", str(out / "trajectory3d.png")]
             + (["--safety-radius", str(radius)] if isinstance(radius, (int, float)) else [])),
            ("accelerations", accelerations.main, [str(trace_path), "-o", str(out / "accelerations.png")])]
    notes = []
    trace = Table(trace_path)
    for obj in trace_objects(trace):
        if all(f"{obj}_nerr{i}" in trace for i in range(3)):
            # The registration names its native components; the manifest
            # records them for each track's estimator.
            track = tracks.get("destination" if obj == "dest" else "obstacles", {})
            labels = track.get("native_components") if isinstance(track, dict) else None
            components = (",".join(labels) if isinstance(labels, list) and len(labels) == 3
                          and all(isinstance(c, str) and "," not in c for c in labels) else None)
            if not components:
                notes.append(f"sigma bounds of {obj}: {trace_path.parent / 'manifest.json'} names no "
                             "native components, labelled r, theta, phi")
            jobs.append((f"sigma_bounds {obj}", sigma_bounds.main,
                         [str(trace_path), "--object", obj, "-o", str(out / f"sigma_bounds_{obj}.png")]
                         + (["--components", components] if components else [])))
        else:
            notes.append(f"no sigma-bound plot of {obj}: {trace_path} has no {obj}_nerr0..2 columns")
    return jobs, notes


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("compare_dir", nargs="?", type=pathlib.Path,
                        help="output directory of `avoidlab compare`")
    parser.add_argument("--trace", type=pathlib.Path, metavar="TRACE_CSV", help="trace.csv of `avoidlab run`")
    parser.add_argument("--baseline",
                        help="variant whose runs.csv gives the closest-approach histogram "
                             "(default: manifest.json's \"baseline\", else the first in bands.csv)")
    args = parser.parse_args(argv)
    if args.compare_dir is None and args.trace is None:
        parser.error("give a compare output directory, --trace TRACE_CSV, or both")
    check_inputs(args)
    try:
        import matplotlib  # noqa: F401
        import numpy  # noqa: F401
    except ImportError as e:
        print(f"skip: python3-matplotlib not installed ({e.name} missing; scripts/install-deps.sh --plots); "
              "no plots made")
        return 0

    if str(HERE) not in sys.path:
        sys.path.insert(0, str(HERE))
    jobs, notes = [], []
    if args.compare_dir is not None:
        more, why = compare_jobs(args.compare_dir, args.baseline)
        jobs, notes = jobs + more, notes + why
    if args.trace is not None:
        more, why = trace_jobs(args.trace)
        jobs, notes = jobs + more, notes + why
    failures = 0
    for name, run, argv_ in jobs:
        try:
            run(argv_)
        except SystemExit as e:  # a script's own clear error: report it, make the rest
            if e.code not in (None, 0):
                failures += 1
                print(f"failed: {name}: {e.code}", file=sys.stderr)
        except Exception:  # a bug in one script: show it, make the rest
            failures += 1
            print(f"failed: {name}:", file=sys.stderr)
            traceback.print_exc()
    for note in notes:
        print(f"note: {note}")
    made = len(jobs) - failures
    print(f"made {made} of {len(jobs)} plots" + (f"; {failures} failed" if failures else ""))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
