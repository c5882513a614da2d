#!/usr/bin/python3
"""What a Python estimator costs inside a study, against its bare numpy.

The numpy spherical EKF of benchmarks/python_ekf_baseline.py, registered as
a Python estimator by examples/python/numpy_ekf.py, flies `monte_carlo`
studies (both tracks, RK4 joint propagation as the baseline integrates) with
threads = 1 and 2 requested, metrics off and on. Per study it prints the
workers the runs flew on, the wall time per run and per track-step (the
study's wall time over the track-steps its runs served: the estimator
calls with the crossing into Python, the GIL, the conversions and the checks
of every result, the plant and guidance, and with metrics the calls that
read the native state, the innovation and the truth in native
coordinates), and with metrics the estimator calls alone (timing's
estimator_s / track_steps: the tracks' steps and predictions). Beside them:
the bare predict + update of the same numpy filter in a Python loop, and
the C++ spherical_ekf on the same runs.

  PYTHONPATH=build/release/python /usr/bin/python3 \\
      benchmarks/python_estimator_cost.py [--runs N] [--repetitions K]
"""

import argparse
import importlib.util
import pathlib
import statistics
import sys

import avoidlab

ROOT = pathlib.Path(__file__).resolve().parents[1]


def load(path, name):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def wall_per_track_step(result):
    """The study's wall time over the track-steps its runs served."""
    return 1e6 * result.wall_seconds / result.timing["track_steps"].sum()


def calls_per_track_step(result):
    """The estimator calls' time per track-step (measured with metrics on
    only: the steps and predictions of the tracks, not the metrics' reads)."""
    t = result.timing
    return 1e6 * t["estimator_s"].sum() / t["track_steps"].sum()


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=20)
    p.add_argument("--repetitions", type=int, default=3,
                   help="studies per row; the median is printed")
    args = p.parse_args(argv)
    example = load(ROOT / "examples" / "python" / "numpy_ekf.py", "numpy_ekf")
    baseline = example.baseline
    flight = baseline.make_flight()
    bare = statistics.median(baseline.time_python(flight, 2000, 5))
    avoidlab.register_estimator(
        "numpy_ekf", example.NumpyEkf, "the paper's EKF in numpy",
        reads=("process_noise", "range_prior", "angle_prior",
               "measurement_noise"),
        native_components=("r [m]", "theta [rad]", "phi [rad]"))
    rows = []
    for estimator in ("numpy_ekf", "spherical_ekf"):
        for metrics in (False, True):
            for threads in (1, 2):
                config = avoidlab.Config().update({
                    "estimator.obstacles": estimator,
                    "estimator.destination": estimator,
                    "estimator.propagator": "rk4", "estimator.rk4_substeps": 1,
                    "estimator.rk4_covariance": "joint",
                    "metrics.enabled": metrics})
                studies = [avoidlab.monte_carlo(config, runs=args.runs, seed=1,
                                                threads=threads)
                           for _ in range(args.repetitions)]
                rows.append((estimator, metrics, threads, studies[0].threads,
                             statistics.median(1e3 * s.wall_seconds / args.runs
                                               for s in studies),
                             statistics.median(wall_per_track_step(s)
                                               for s in studies),
                             statistics.median(calls_per_track_step(s)
                                               for s in studies)
                             if metrics else None))
    print(f"Python estimator cost, {args.runs} runs x {args.repetitions} "
          f"studies per row (median), Python {sys.version.split()[0]}\n")
    print("| estimator | metrics | threads asked | workers | wall ms per run | "
          "wall us per track-step | / bare numpy | estimator calls us per "
          "track-step |")
    print("|---|---|---:|---:|---:|---:|---:|---:|")
    for estimator, metrics, asked, workers, ms, wall, calls in rows:
        print(f"| {estimator} | {'on' if metrics else 'off'} | {asked} | "
              f"{workers} | {ms:.1f} | {wall:.2f} | {wall / bare:.2f}x | "
              f"{'-' if calls is None else f'{calls:.2f}'} |")
    print(f"| bare numpy predict + update | - | - | 1 | - | {bare:.2f} | "
          "1.00x | - |")


if __name__ == "__main__":
    main()
