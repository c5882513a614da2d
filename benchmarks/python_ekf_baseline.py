#!/usr/bin/env python3
"""The spherical EKF step in plain Python/numpy, timed against the C++ one.

What it is
  The baseline a user would otherwise write: a straightforward numpy version
  of the paper's spherical EKF predict (eq 22-23, one RK4 step of the joint
  state + covariance system) and update (eq 24-26, Joseph form, R_k of
  eq 28), run along the same flight as the C++ benchmark
  BM_SphericalEkfStep (benchmarks/estimator_benchmark.cc): object at
  (400, 30, -20) m, UAV from the origin at (15, 0, 0) m/s, no acceleration,
  500 steps of 0.02 s with noisy bearings, range guess 1.3 x the true range,
  restarted after 500 steps. In the same run it runs the C++ benchmark
  binary for the rk4 and cvode rows and prints a Markdown table with the
  Python / C++ ratios and whether the targets hold (Python >= 30x the CVODE
  step, the default propagator, and >= 100x the RK4 step).

Command (from the repository root; Debian's python3 has numpy)
  /usr/bin/python3 benchmarks/python_ekf_baseline.py
  /usr/bin/python3 benchmarks/python_ekf_baseline.py --check --steps 200 \
      --repetitions 1 --no-cpp          # the ctest cli.python_ekf_baseline

  Exit status: 0 done, 1 a failed --check or a failed C++ benchmark run,
  2 bad usage or a missing benchmark binary, 77 numpy not installed (the
  ctest's SKIP_RETURN_CODE).

What it printed on the development machine (2 cores at 2.1 GHz, Python
3.11.2, numpy 1.24.2, build/release/benchmarks/avoidlab_benchmarks as
built on 2026-12-16; another build was running, load average ~2.9):

  Spherical EKF step (predict eq 22-23 by RK4 + update eq 24-26), dt = 0.02 s; Python: median of 5 x 5000 steps (numpy 1.24.2, Python 3.11.2)

  | implementation | us per step | Python / C++ |
  |---|---:|---:|
  | Python/numpy (this script) | 147.0 | - |
  | C++ SphericalEkf, CVODE (default) | 3.67 | 40.1x |
  | C++ SphericalEkf, RK4 | 0.5595 | 262.8x |

  target: Python >= 30x the C++ CVODE step: holds (40.1x)
  target: Python >= 100x the C++ RK4 step: holds (262.8x)

  A run a minute earlier at a lower load printed 92.4 us (Python), 2.779 us
  (CVODE, 33.3x) and 0.4696 us (RK4, 196.8x): the CVODE margin is the
  narrow one (a faster SUNDIALS build makes the CVODE step faster and the
  ratio larger). Both sides slow down together under load.
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time

SKIP = 77  # ctest SKIP_RETURN_CODE: numpy missing

REPO_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_BENCHMARK = os.path.join("build", "release", "benchmarks",
                                 "avoidlab_benchmarks")
BENCHMARK_FILTER = "BM_SphericalEkfStep/(rk4|cvode)"

# The paper's values (estimators/estimator_options.h).
DT = 0.02                      # s, one step
Q_DIAG = (0.2, 0.025, 0.025)   # eq 30, continuous: m^2/s, rad^2/s, rad^2/s
M0, DELTA = 20.0, 0.99         # eq 16-17
W_V = math.radians(120.0)      # width of view [rad]
A1, A2, A3 = 1.0, 2.0, 2.0     # eq 19 weights
E_R_FRACTION = 0.5             # e_R = 0.5 x range guess
STEPS_PER_FLIGHT = 500
OBJECT = (400.0, 30.0, -20.0)  # m
UAV_VELOCITY = (15.0, 0.0, 0.0)  # m/s
SEED = 20120302


def parse_args(argv):
    p = argparse.ArgumentParser(
        description="Time a plain Python/numpy spherical EKF step (predict "
        "eq 22-23 by one RK4 step, update eq 24-26) on the flight of the C++ "
        "benchmark BM_SphericalEkfStep, run that benchmark's rk4 and cvode "
        "rows, and print a Markdown table of microseconds per step and the "
        "Python / C++ ratios (targets: >= 30x CVODE, >= 100x RK4).",
        epilog="Exit status: 0 done; 1 a failed --check or C++ benchmark run; "
        "2 bad usage or a missing benchmark binary; 77 numpy not installed.")
    p.add_argument("--steps", type=int, default=5000, metavar="N",
                   help="timed Python steps per repetition, the flight "
                   "restarting every 500 steps (default: %(default)s)")
    p.add_argument("--repetitions", type=int, default=5, metavar="N",
                   help="Python repetitions; the median is reported "
                   "(default: %(default)s)")
    p.add_argument("--benchmark", metavar="PATH", default=DEFAULT_BENCHMARK,
                   help="the avoidlab_benchmarks binary, relative to the "
                   "repository root unless absolute (default: %(default)s)")
    p.add_argument("--json", metavar="OUT",
                   help="also write the figures to OUT as JSON")
    p.add_argument("--no-cpp", action="store_true",
                   help="Python only: do not run the C++ benchmark")
    p.add_argument("--check", action="store_true",
                   help="first check the numpy filter: its Jacobian against "
                   "central differences, one RK4 step against the exact "
                   "kinematics, and a 500-step run ending with a finite "
                   "estimate and a symmetric positive definite covariance; "
                   "exit 1 on failure")
    args = p.parse_args(argv)
    if args.steps < 1:
        p.error("--steps must be at least 1")
    if args.repetitions < 1:
        p.error("--repetitions must be at least 1")
    return args


# ---------------------------------------------------------------------------
# The filter, written the way a numpy user would.

def wrap(angle):
    """Angle to (-pi, pi], as the C++ WrapAngle."""
    return math.pi - (math.pi - angle) % (2.0 * math.pi)


def dynamics(x, v_rel):
    """x' = f(x, v_rel) for x = (r, theta, phi): eq 8-10 (eq 11)."""
    r, th, ph = x
    ur, vr, wr = v_rel
    st, ct = np.sin(th), np.cos(th)
    sp, cp = np.sin(ph), np.cos(ph)
    return np.array([
        ur * ct * cp + vr * st * cp + wr * sp,           # eq 8
        (-st * ur + ct * vr) / (r * cp),                 # eq 9
        (-ct * sp * ur - st * sp * vr + cp * wr) / r,    # eq 10
    ])


def jacobian(x, v_rel):
    """A = df/dx of eq 11 (used in the covariance equation, eq 23)."""
    r, th, ph = x
    ur, vr, wr = v_rel
    st, ct = np.sin(th), np.cos(th)
    sp, cp = np.sin(ph), np.cos(ph)
    f2 = (-st * ur + ct * vr) / (r * cp)
    f3 = (-ct * sp * ur - st * sp * vr + cp * wr) / r
    return np.array([
        [0.0, -ur * st * cp + vr * ct * cp, -ur * ct * sp - vr * st * sp + wr * cp],
        [-f2 / r, (-ur * ct - vr * st) / (r * cp), f2 * sp / cp],
        [-f3 / r, (ur * st * sp - vr * ct * sp) / r,
         (-ur * ct * cp - vr * st * cp - wr * sp) / r],
    ])


Q = None  # np.diag(Q_DIAG), set once numpy is imported
C = None  # eq 24-25: the bearing is (theta, phi)


def joint_rhs(x, P, v_rel):
    """eq 22-23: x' = f(x, v_rel), P' = A P + P A^T + Q."""
    A = jacobian(x, v_rel)
    return dynamics(x, v_rel), A @ P + P @ A.T + Q


def predict(x, P, uav_velocity, uav_acceleration, dt):
    """One RK4 step of eq 22-23 over dt, v_rel = -V(tau), V = V0 + a tau."""
    v0 = -uav_velocity
    v_half = -(uav_velocity + uav_acceleration * (0.5 * dt))
    v1 = -(uav_velocity + uav_acceleration * dt)
    k1x, k1P = joint_rhs(x, P, v0)
    k2x, k2P = joint_rhs(x + 0.5 * dt * k1x, P + 0.5 * dt * k1P, v_half)
    k3x, k3P = joint_rhs(x + 0.5 * dt * k2x, P + 0.5 * dt * k2P, v_half)
    k4x, k4P = joint_rhs(x + dt * k3x, P + dt * k3P, v1)
    x = x + dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
    P = P + dt / 6.0 * (k1P + 2.0 * k2P + 2.0 * k3P + k4P)
    P = 0.5 * (P + P.T)
    x[1] = wrap(x[1])
    return x, P


def bearing_sigma(r):
    """eq 16-17: sigma = m0 (1 - delta^r) w_v / 100 / 3."""
    return M0 * (1.0 - DELTA ** r) * W_V / 100.0 / 3.0


def update(x, P, z):
    """eq 24-26 with R_k of eq 28 at the estimated range."""
    R = bearing_sigma(x[0]) ** 2 * np.eye(2)                   # eq 28
    nu = np.array([wrap(z[0] - x[1]), z[1] - x[2]])            # eq 25
    S = C @ P @ C.T + R
    K = np.linalg.solve(S, C @ P).T                            # eq 24
    x = x + K @ nu                                             # eq 25
    I_KC = np.eye(3) - K @ C
    P = I_KC @ P @ I_KC.T + K @ R @ K.T                        # eq 26
    P = 0.5 * (P + P.T)
    x[1] = wrap(x[1])
    return x, P


def initialize(first_bearing, range_guess):
    """eq 18-19: range from the guess, angles from the first bearing."""
    x = np.array([range_guess, wrap(first_bearing[0]), first_bearing[1]])
    e_r = E_R_FRACTION * range_guess
    angle = M0 * W_V / 100.0
    P = np.diag([A1 * e_r ** 2, A2 * angle ** 2, A3 * angle ** 2])
    return x, P


# ---------------------------------------------------------------------------
# The flight of BM_SphericalEkfStep.

def bearing_of(rel):
    return np.array([math.atan2(rel[1], rel[0]),
                     math.atan2(rel[2], math.hypot(rel[0], rel[1]))])


def make_flight():
    rng = np.random.default_rng(SEED)
    obj = np.array(OBJECT)

    def measure(position):
        rel = obj - position
        sigma = bearing_sigma(np.linalg.norm(rel))
        return bearing_of(rel) + sigma * rng.standard_normal(2)

    position = np.zeros(3)
    velocity = np.array(UAV_VELOCITY)
    acceleration = np.zeros(3)
    flight = {"first": measure(position),
              "range_guess": 1.3 * np.linalg.norm(obj - position),
              "velocity": [], "acceleration": [], "z": [], "truth": []}
    for _ in range(STEPS_PER_FLIGHT):
        flight["velocity"].append(velocity.copy())
        flight["acceleration"].append(acceleration.copy())
        position = position + velocity * DT + 0.5 * acceleration * DT ** 2
        velocity = velocity + acceleration * DT
        flight["z"].append(measure(position))
        flight["truth"].append(obj - position)
    return flight


def run_steps(flight, n):
    """n predict + update steps, restarting the flight every 500 steps."""
    x, P = initialize(flight["first"], flight["range_guess"])
    vel, acc, zs = flight["velocity"], flight["acceleration"], flight["z"]
    k = 0
    for _ in range(n):
        x, P = predict(x, P, vel[k], acc[k], DT)
        x, P = update(x, P, zs[k])
        k += 1
        if k == STEPS_PER_FLIGHT:
            x, P = initialize(flight["first"], flight["range_guess"])
            k = 0
    return x, P


def time_python(flight, steps, repetitions):
    """Microseconds per step of each repetition."""
    per_step = []
    for _ in range(repetitions):
        t0 = time.perf_counter()
        run_steps(flight, steps)
        per_step.append((time.perf_counter() - t0) / steps * 1e6)
    return per_step


# ---------------------------------------------------------------------------
# --check

def to_spherical(rel):
    b = bearing_of(rel)
    return np.array([np.linalg.norm(rel), b[0], b[1]])


def run_checks(flight):
    failures = []

    def check(name, ok, detail):
        print(f"check: {name}: {'ok' if ok else 'FAILED'} ({detail})")
        if not ok:
            failures.append(name)

    # The Jacobian of eq 11 against central differences of eq 8-10.
    rng = np.random.default_rng(1)
    worst = 0.0
    for _ in range(20):
        x = np.array([rng.uniform(5.0, 500.0), rng.uniform(-3.0, 3.0),
                      rng.uniform(-1.2, 1.2)])
        v = rng.uniform(-20.0, 20.0, 3)
        A = jacobian(x, v)
        A_fd = np.empty((3, 3))
        for j in range(3):
            h = 1e-6 * max(1.0, abs(x[j]))
            e = np.zeros(3)
            e[j] = h
            A_fd[:, j] = (dynamics(x + e, v) - dynamics(x - e, v)) / (2.0 * h)
        scale = np.max(np.abs(A_fd)) + 1e-12
        worst = max(worst, np.max(np.abs(A - A_fd)) / scale)
    check("Jacobian (eq 11) vs central differences, 20 points",
          worst < 1e-6, f"max relative error {worst:.2e}")

    # One RK4 step of eq 8-10 against the exact constant-velocity motion.
    rel = np.array(OBJECT)
    v_rel = -np.array(UAV_VELOCITY) + np.array([0.0, 3.0, -2.0])
    x0 = to_spherical(rel)
    x1, P1 = predict(x0, np.eye(3), -v_rel, np.zeros(3), DT)
    err = np.max(np.abs(x1 - to_spherical(rel + v_rel * DT)))
    check("RK4 step vs exact kinematics", err < 1e-9,
          f"max error {err:.2e}")

    # The whole 500-step flight.
    x, P = run_steps(flight, STEPS_PER_FLIGHT - 1)
    x, P = predict(x, P, flight["velocity"][-1], flight["acceleration"][-1],
                   DT)
    x, P = update(x, P, flight["z"][-1])
    finite = bool(np.all(np.isfinite(x)) and np.all(np.isfinite(P)))
    check("estimate and covariance finite after 500 steps", finite,
          f"x = ({x[0]:.2f} m, {x[1]:.5f} rad, {x[2]:.5f} rad)")
    asym = float(np.max(np.abs(P - P.T)))
    check("covariance symmetric", asym <= 1e-12 * np.max(np.abs(P)),
          f"max |P - P^T| = {asym:.1e}")
    eig = np.linalg.eigvalsh(0.5 * (P + P.T)) if finite else [float("nan")]
    check("covariance positive definite", finite and min(eig) > 0.0,
          f"smallest eigenvalue {min(eig):.3e}")
    # The bearing noise is large at this range (sigma ~0.13 rad at 250 m,
    # eq 16-17): judge the angle errors by the filter's own sigmas.
    truth = to_spherical(flight["truth"][-1])
    err = np.array([wrap(x[1] - truth[1]), x[2] - truth[2]])
    n_sigma = float(np.max(np.abs(err) / np.sqrt(np.diag(P)[1:]))) \
        if finite else float("nan")
    check("bearing estimate within 4 sigma of the truth", n_sigma < 4.0,
          f"{n_sigma:.2f} sigma; errors {err[0]:+.3f}, {err[1]:+.3f} rad; "
          f"range {x[0]:.1f} m vs true {truth[0]:.1f} m")
    return failures


# ---------------------------------------------------------------------------
# The C++ benchmark

TO_US = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}


def run_cpp(binary):
    """Median us per step of the rk4 and cvode rows, or an error string."""
    cmd = [binary, f"--benchmark_filter={BENCHMARK_FILTER}",
           "--benchmark_format=json"]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True)
    except OSError as e:
        return None, f"cannot run {binary}: {e}"
    if proc.returncode != 0:
        return None, (f"{binary} exited with status {proc.returncode}:\n"
                      f"{proc.stderr.strip()}")
    try:
        report = json.loads(proc.stdout)
    except json.JSONDecodeError as e:
        return None, f"{binary}: output is not JSON ({e})"
    rows = {}
    for b in report.get("benchmarks", []):
        name = b.get("name", "")
        median = (b.get("aggregate_name") == "median"
                  or name.endswith("_median"))
        if not median or b.get("error_occurred"):
            continue
        for kind in ("rk4", "cvode"):
            if name.startswith(f"BM_SphericalEkfStep/{kind}/"):
                unit = b.get("time_unit", "ns")
                if unit not in TO_US:
                    return None, f"{binary}: unknown time_unit {unit!r}"
                rows[kind] = {"name": name,
                              "us_per_step": b["real_time"] * TO_US[unit]}
    missing = [k for k in ("rk4", "cvode") if k not in rows]
    if missing:
        return None, (f"{binary}: no median row for BM_SphericalEkfStep/"
                      f"{' or '.join(missing)} (an error in the benchmark, or "
                      f"an older binary?)")
    return rows, None


def main(argv):
    args = parse_args(argv)
    binary = args.benchmark
    if not os.path.isabs(binary):
        binary = os.path.join(REPO_ROOT, binary)
    if not args.no_cpp and not (os.path.isfile(binary)
                                and os.access(binary, os.X_OK)):
        print(f"error: benchmark binary not found or not executable: {binary}\n"
              "  build it (cmake --build build/release --target "
              "avoidlab_benchmarks), pass --benchmark PATH, or use --no-cpp",
              file=sys.stderr)
        return 2

    global np, Q, C
    try:
        import numpy as np
    except ImportError:
        print(f"skip: numpy is not installed for {sys.executable} "
              "(Debian: apt-get install python3-numpy; /usr/bin/python3)")
        return SKIP
    Q = np.diag(Q_DIAG)
    C = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])

    flight = make_flight()
    if args.check:
        failures = run_checks(flight)
        if failures:
            print(f"error: {len(failures)} check(s) failed: "
                  f"{'; '.join(failures)}", file=sys.stderr)
            return 1

    run_steps(flight, min(args.steps, 200))  # warm-up
    reps = time_python(flight, args.steps, args.repetitions)
    py_us = statistics.median(reps)

    cpp = None
    if not args.no_cpp:
        cpp, err = run_cpp(binary)
        if err:
            print(f"error: {err}", file=sys.stderr)
            return 1

    print(f"Spherical EKF step (predict eq 22-23 by RK4 + update eq 24-26), "
          f"dt = {DT} s; Python: median of {args.repetitions} x {args.steps} "
          f"steps (numpy {np.__version__}, Python "
          f"{sys.version.split()[0]})")
    print()
    print("| implementation | us per step | Python / C++ |")
    print("|---|---:|---:|")
    print(f"| Python/numpy (this script) | {py_us:.1f} | - |")
    figures = {"python": {"us_per_step": py_us, "repetitions_us": reps,
                          "steps": args.steps,
                          "numpy": np.__version__,
                          "python": sys.version.split()[0]}}
    if cpp:
        labels = {"cvode": "C++ SphericalEkf, CVODE (default)",
                  "rk4": "C++ SphericalEkf, RK4"}
        targets = {"cvode": 30.0, "rk4": 100.0}
        verdicts = []
        for kind in ("cvode", "rk4"):
            us = cpp[kind]["us_per_step"]
            ratio = py_us / us
            cpp[kind]["ratio"] = ratio
            cpp[kind]["target_ratio"] = targets[kind]
            cpp[kind]["target_holds"] = ratio >= targets[kind]
            print(f"| {labels[kind]} | {us:.4g} | {ratio:.1f}x |")
            verdicts.append(
                f"target: Python >= {targets[kind]:.0f}x the C++ "
                f"{'CVODE' if kind == 'cvode' else 'RK4'} step: "
                f"{'holds' if ratio >= targets[kind] else 'does NOT hold'} "
                f"({ratio:.1f}x)")
        print()
        for v in verdicts:
            print(v)
        figures["cpp"] = cpp
        figures["benchmark"] = binary
    if args.json:
        with open(args.json, "w") as f:
            json.dump(figures, f, indent=2)
            f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
