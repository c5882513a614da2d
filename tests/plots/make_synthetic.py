#!/usr/bin/python3
"""Synthetic inputs for the plot scripts, in the layout avoidlab writes.

DIR/run/trace.csv (one obstacle and the destination, about 40 s at 0.02 s)
and DIR/compare/ (bands.csv, series_time.csv, series_tgo.csv and
variants/<variant>/runs.csv for two variants). Standard library only; the
numbers are made up but shaped like real runs (a 10 s pre-run, a range
estimate that converges as parallax builds up, a sidestep of the safety
sphere, an inconsistent inertial ANEES). The runs.csv columns are not
listed here: they are the header of a real one-run study of the given
avoidlab binary (the run record declares them), with the cells the plots
read filled in and the others empty.

    tests/plots/make_synthetic.py /tmp/plots-data --avoidlab build/release/cli/avoidlab
"""
import argparse
import csv
import math
import pathlib
import random
import subprocess
import tempfile

DT = 0.02
PRERUN = 10.0
SAFETY = 20.0
A_LIMIT = 20.0
Z95 = 1.959963984540054


def spherical(rel):
    x, y, z = rel
    r = math.sqrt(x * x + y * y + z * z)
    return r, math.atan2(y, x), math.asin(z / r)


def cartesian(r, theta, phi):
    return (r * math.cos(phi) * math.cos(theta), r * math.cos(phi) * math.sin(theta), r * math.sin(phi))


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def fmt(v):
    return "" if v is None else repr(float(v))


class FakeTrack:
    """Native-coordinate errors sigma(t) * z(t), z a unit AR(1) process per
    component, with a made-up sigma(t): the range is unobservable until the
    UAV has flown some parallax, the angles settle within a second."""

    def __init__(self, rng, range0, inflation):
        self.rng, self.range0, self.inflation = rng, range0, inflation
        self.reset(0.0)
        self.smooth = None

    def reset(self, t):
        self.t0 = t
        self.z = [self.rng.gauss(0, 1) for _ in range(3)]

    def sigmas(self, t, r):
        """(filter sigmas, spread of the actual errors): the restart at the
        end of the pre-run resets P to P0 but starts from the averaged
        estimate, whose bearing is already good."""
        s = t - self.t0
        transient = 0.59 * math.exp(-s / 0.15)
        sr = 0.5 * self.range0 / math.sqrt(3) / (1 + (s / 8.0) ** 4) + 0.004 * r + 0.3
        sa = 0.006 + 0.015 * min(1.0, r / 300.0)
        restart = 0.0 if self.t0 == 0.0 else 1.0
        spread = (sr * (1 - 0.5 * restart), sa + transient * (1 - restart), sa + transient * (1 - restart))
        return (sr, sa + transient, sa + transient), spread

    def step(self, t, truth):
        sig, spread = self.sigmas(t, truth[0])
        for i, rho in enumerate((0.995, 0.97, 0.97)):
            self.z[i] = rho * self.z[i] + math.sqrt(1 - rho * rho) * self.rng.gauss(0, 1)
        err = [self.inflation * s * z for s, z in zip(spread, self.z)]
        est = [max(1.0, truth[0] + err[0]), wrap(truth[1] + err[1]), truth[2] + err[2]]
        nerr = [est[0] - truth[0], wrap(est[1] - truth[1]), est[2] - truth[2]]
        return est, [s * s for s in sig], nerr


def write_trace(path, rng):
    velocity = [12.0, 1.5, 0.4]
    speed = math.sqrt(sum(c * c for c in velocity))
    direction = [c / speed for c in velocity]
    side = [-direction[1], direction[0], 0.0]
    side = [c / math.hypot(side[0], side[1]) for c in side]
    obstacle = [300 * direction[i] + 6.0 * side[i] + (2.0 if i == 2 else 0.0) for i in range(3)]
    destination = [480 * direction[i] + (3.0 if i == 1 else -2.0 if i == 2 else 0.0) for i in range(3)]
    objects = [("ob1", obstacle, FakeTrack(rng, 300.0, 1.15)),
               ("dest", destination, FakeTrack(rng, 480.0, 1.3))]

    header = ["t", "phase", "x", "y", "z", "u", "v", "w", "a_y", "a_z"]
    for p, _, _ in objects:
        header += [f"{p}_{k}_{c}" for k in ("true", "est", "smooth") for c in "xyz"]
        header += [f"{p}_P00", f"{p}_P11", f"{p}_P22", f"{p}_nerr0", f"{p}_nerr1", f"{p}_nerr2"]
    header += ["critical_obstacle", "side", "aim_x", "aim_y", "aim_z", "cone_a", "cone_b",
               "coasting", "saturated"]

    pos, vel, acc = [0.0, 0.0, 0.0], list(velocity), [0.0, 0.0]
    rows, t, arrived, chosen_side = [], 0.0, False, None
    while True:
        closed = t >= PRERUN - 1e-9
        if closed and objects[0][2].t0 == 0.0:
            for _, _, track in objects:  # paper Steps 5-6: restart from the pre-run average
                track.reset(t)
                track.smooth = None
        row = [t, "closed_loop" if closed else "prerun", *pos, *vel, *acc]
        smoothed = {}
        for p, true, track in objects:
            rel = [true[i] - pos[i] for i in range(3)]
            truth = spherical(rel)
            est, var, nerr = track.step(t, truth)
            inertial = [pos[i] + c for i, c in enumerate(cartesian(*est))]
            if closed:
                track.smooth = inertial if track.smooth is None else [
                    0.96 * s + 0.04 * e for s, e in zip(track.smooth, inertial)]
            smoothed[p] = track.smooth
            row += [*true, *inertial] + (list(track.smooth) if closed else [None] * 3) + var + nerr
        # A stand-in for collision-cone guidance: aim beside the obstacle
        # estimate while it is ahead and threatening, then at the destination.
        dist_dest = math.dist(pos, destination)
        arrived = arrived or dist_dest < 10.0
        decision = None
        if closed and not arrived:
            ob = smoothed["ob1"]
            rel = [ob[i] - pos[i] for i in range(3)]
            ahead = rel[0] > 0
            los = math.sqrt(sum(c * c for c in rel))
            vn = math.sqrt(sum(c * c for c in vel))
            miss = math.sqrt(max(0.0, los * los - (sum(rel[i] * vel[i] for i in range(3)) / vn) ** 2))
            if ahead and (miss < SAFETY or chosen_side is not None) and rel[0] > 5:
                if chosen_side is None:
                    chosen_side = 1 if (rel[1] * vel[0] - rel[0] * vel[1]) < 0 else 2
                sgn = 1.0 if chosen_side == 1 else -1.0
                normal = [-rel[1] / math.hypot(rel[0], rel[1]), rel[0] / math.hypot(rel[0], rel[1]), 0.0]
                aim = [ob[i] + sgn * 1.3 * SAFETY * normal[i] for i in range(3)]
                half = math.asin(min(1.0, SAFETY / los))
                decision = (1, chosen_side, aim, half, half * 0.8)
            else:
                if not ahead:
                    chosen_side = None
                decision = (0, 0, list(smoothed["dest"]), 0.0, 0.0)
        saturated = 0
        if decision:
            aim = decision[2]
            dx = max(aim[0] - pos[0], 1.0)
            coasting = 1 if aim[0] - pos[0] < 1.0 else 0
            want_v, want_w = vel[0] * (aim[1] - pos[1]) / dx, vel[0] * (aim[2] - pos[2]) / dx
            acc = [1.5 * (want_v - vel[1]), 1.5 * (want_w - vel[2])]
            if coasting:
                acc = [0.0, 0.0]
            if max(abs(a) for a in acc) > A_LIMIT:
                saturated = 1
                acc = [max(-A_LIMIT, min(A_LIMIT, a)) for a in acc]
            row += [decision[0], decision[1], *aim, decision[3], decision[4], coasting, saturated]
        else:
            acc = [0.0, 0.0]
            row += [None] * 9
        rows.append(row)
        # Integrate, with the paper's process noise on the position.
        vel[1] += acc[0] * DT
        vel[2] += acc[1] * DT
        for i, q in enumerate((0.2, 0.025, 0.025)):
            pos[i] += vel[i] * DT + rng.gauss(0, math.sqrt(q * DT))
        t = round(t + DT, 10)
        if pos[0] > destination[0] + 2 or t > 60:
            break
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        for row in rows:
            w.writerow([c if isinstance(c, str) else "" if c is None
                        else int(c) if isinstance(c, int) else fmt(c) for c in row])
    return len(rows)


def chi2_quantile(k, p_z):
    """Wilson-Hilferty approximation of the chi-square(k) quantile at the
    normal quantile p_z."""
    return k * (1 - 2 / (9 * k) + p_z * math.sqrt(2 / (9 * k))) ** 3


def wilson(successes, n):
    if n == 0:
        return 0.0, 100.0
    p = successes / n
    den = 1 + Z95 ** 2 / n
    centre = (p + Z95 ** 2 / (2 * n)) / den
    half = Z95 * math.sqrt(p * (1 - p) / n + Z95 ** 2 / (4 * n * n)) / den
    return 100 * max(0.0, centre - half), 100 * min(1.0, centre + half)


VARIANTS = {  # name: (D/d mean, D/d spread, inertial NEES inflation, RMSE factor)
    # (the bound differs a little between variants: their flights differ)
    "spherical_ekf": (1.02, 0.28, 6.0, 1.0),
    "cartesian_ekf": (0.97, 0.16, 1.6, 0.8),
}


def runs_csv_header(avoidlab):
    """The columns of a one-obstacle runs.csv with metrics, as avoidlab writes them."""
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([avoidlab, "mc", "--runs", "1", "--quiet", "--set", "metrics.enabled=true",
                        "--out", tmp], check=True, stdout=subprocess.DEVNULL)
        with open(pathlib.Path(tmp) / "runs.csv", newline="") as f:
            return next(csv.reader(f))


def write_compare(root, rng, header, runs=60):
    band_rows, time_rows, tgo_rows = [], [], []
    for variant, (mean, spread, inflation, rmse_factor) in VARIANTS.items():
        vdir = root / "variants" / variant
        vdir.mkdir(parents=True, exist_ok=True)
        table, flights = [], []
        for run in range(1, runs + 1):
            failed = run in (7, 41) and variant == "spherical_ekf"
            flight = rng.uniform(34, 46)
            flights.append(flight)
            ratio = max(0.05, rng.gauss(mean, spread))
            miss = abs(rng.gauss(0, 3.5))
            bands = [int(not failed and abs(ratio - 1) <= 0.1 * k and miss < 10) for k in range(1, 6)]
            table.append({
                "run": run, "status": "failed" if failed else "ok", "final_time_s": fmt(flight),
                "steps": int(flight / DT), "destination_miss_m": fmt(miss),
                "D1_m": fmt(ratio * SAFETY), "D1_over_d": fmt(ratio), "t_closest1_s": fmt(flight * 0.62),
                **{f"S{k}_obstacle1": b for k, b in enumerate(bands, 1)},
                **{f"S{k}_all": b for k, b in enumerate(bands, 1)},
                "saturated_steps": 0, "track_failures": 0,
                "reason": "numerical failure of track obstacle1" if failed else "",
            })
        unknown = sorted(set(table[0]) - set(header))
        if unknown:
            raise SystemExit(f"make_synthetic.py: runs.csv has no column {', '.join(unknown)}")
        with open(vdir / "runs.csv", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=header, restval="", lineterminator="\n")
            w.writeheader()
            w.writerows(table)
        for scope, column in (("obstacle1", "obstacle1"), ("all", "all")):
            for k in range(1, 6):
                s = sum(r[f"S{k}_{column}"] for r in table)
                lo, hi = wilson(s, runs)
                band_rows.append([variant, scope, k, s, runs, fmt(100 * s / runs), fmt(lo), fmt(hi)])

        for obj, t_closest in (("obstacle1", 0.62), ("destination", 1.0)):
            scale = 300 if obj == "obstacle1" else 480
            # Against time: every run contributes until its flight ends.
            for i in range(0, 470):
                t = i * 0.1
                n = sum(1 for f in flights if f >= t)
                tgo = max(0.5, (0.62 * 40 if obj == "obstacle1" else 40) - t)
                time_rows.append([variant, obj, fmt(t), n]
                                 + stats(rng, n, tgo, scale, inflation, rmse_factor, singular=i < 3))
            # Against time to go: runs of shorter flights have no early bins;
            # a few steps after the closest approach remain (tgo < 0).
            for i in range(0, 67):
                tgo = 30.0 - 0.5 * i
                n = sum(1 for f in flights if f * t_closest >= tgo and (tgo >= 0 or obj == "obstacle1"))
                tgo_rows.append([variant, obj, fmt(tgo), n]
                                + stats(rng, n, max(0.3, tgo), scale, inflation, rmse_factor, singular=False))
    with open(root / "bands.csv", "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["variant", "scope", "band", "successes", "trials", "percent", "lo", "hi"])
        w.writerows(band_rows)
    stat_cols = ["rmse_m", "crlb_root_trace_m", "crlb_range_sigma_m", "anees_inertial", "anees_native",
                 "anis", "nees_lo", "nees_hi", "nis_lo", "nis_hi", "range_err_rel_mean",
                 "range_by_updates_mean_m", "range_prediction_excess_mean_m", "range_err_rel_p25",
                 "range_err_rel_median", "range_err_rel_p75"]
    for name, x, rows in (("series_time.csv", "t", time_rows), ("series_tgo.csv", "tgo", tgo_rows)):
        # Variants in the order of VARIANTS (the baseline first, as in
        # bands.csv), the obstacles before the destination.
        rows.sort(key=lambda r: (list(VARIANTS).index(r[0]), r[1] != "obstacle1", float(r[2])))
        with open(root / name, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["variant", "object", x, "runs"] + stat_cols)
            w.writerows(rows)


def stats(rng, n, tgo, scale, inflation, rmse_factor, singular):
    """The statistic cells of one series row, shaped like real ones."""
    if n == 0:
        return [""] * 16
    # The bound falls as the parallax grows toward the closest approach.
    crlb_range = (0.5 * scale / math.sqrt(3) / (1 + (30 / (tgo + 2)) ** 1.5 / 3) + 0.02 * tgo)
    crlb_range *= 1.4 - rmse_factor / 2
    crlb_trace = math.sqrt(crlb_range ** 2 + 2 * (0.004 * (tgo + 3) * 12 * 30) ** 2)
    rmse = rmse_factor * crlb_trace * (1.4 + 0.3 * rng.gauss(0, 1) / math.sqrt(n)) + 0.3
    anees_in = 3 * inflation * (1 + 2 / (tgo + 1)) * math.exp(rng.gauss(0, 1.5 / math.sqrt(n)))
    anees_nat = 3 * (1 + 0.25 * inflation / 6) * math.exp(rng.gauss(0, 1.0 / math.sqrt(n)))
    anis = 2 * math.exp(rng.gauss(0, 0.7 / math.sqrt(n)))
    nees = [chi2_quantile(3 * n, -Z95) / n, chi2_quantile(3 * n, Z95) / n]
    nis = [chi2_quantile(2 * n, -Z95) / n, chi2_quantile(2 * n, Z95) / n]
    crlb = ["", ""] if singular else [fmt(crlb_trace), fmt(crlb_range)]
    # Range bias: an outward drift growing toward the closest approach.
    bias = inflation * 0.3 / (1 + tgo / 10) + 0.05 * rng.gauss(0, 1) / math.sqrt(n)
    spread = 0.2 + 0.1 * inflation
    range_bias = [bias, 40 * bias, 0.1 * rng.gauss(0, 1), bias - spread, bias, bias + 1.5 * spread]
    return [fmt(rmse), *crlb, fmt(anees_in), fmt(anees_nat), fmt(anis), *map(fmt, nees), *map(fmt, nis),
            *map(fmt, range_bias)]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir", type=pathlib.Path)
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--avoidlab", required=True, help="the avoidlab binary (its runs.csv columns)")
    args = parser.parse_args(argv)
    rng = random.Random(args.seed)
    (args.out_dir / "run").mkdir(parents=True, exist_ok=True)
    (args.out_dir / "compare").mkdir(parents=True, exist_ok=True)
    steps = write_trace(args.out_dir / "run" / "trace.csv", rng)
    write_compare(args.out_dir / "compare", rng, runs_csv_header(args.avoidlab))
    print(f"wrote {args.out_dir}/run/trace.csv ({steps} steps) and {args.out_dir}/compare/")


if __name__ == "__main__":
    main()
