#!/usr/bin/python3
"""The benchmark's numpy spherical EKF (benchmarks/python_ekf_baseline.py)
as a Python estimator, compared by `compare` with the C++ spherical_ekf on
the same propagator (RK4, one sub-step, joint (x, P) form, as the baseline
integrates) on common random numbers: the same filter, so the paired runs
agree but for rounding-level flips. Prints the bands, the discordant runs
and the cost per step of each.

  /usr/bin/python3 examples/python/numpy_ekf.py [RUNS]
"""
import importlib.util
import pathlib
import sys
import tempfile
import textwrap

import numpy as np

import avoidlab

ROOT = pathlib.Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location(
    "python_ekf_baseline", ROOT / "benchmarks" / "python_ekf_baseline.py")
baseline = importlib.util.module_from_spec(spec)
spec.loader.exec_module(baseline)
baseline.np = np
baseline.Q = np.diag(baseline.Q_DIAG)
baseline.C = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])


def spherical(rel):
    """(r, theta, phi) of a relative vector (eq 7 inverted)."""
    return np.array([np.linalg.norm(rel), np.arctan2(rel[1], rel[0]),
                     np.arctan2(rel[2], np.hypot(rel[0], rel[1]))])


def cartesian_jacobian(s):
    """d(x, y, z)/d(r, theta, phi) at s."""
    r, th, ph = s
    st, ct, sp, cp = np.sin(th), np.cos(th), np.sin(ph), np.cos(ph)
    return np.array([[cp * ct, -r * cp * st, -r * sp * ct],
                     [cp * st, r * cp * ct, -r * sp * st],
                     [sp, 0.0, r * cp]])


class NumpyEkf(avoidlab.Estimator):
    """The paper's EKF in numpy: the baseline's predict and update."""

    def initialize(self, uav, bearing, range_guess):
        self.x, self.P = baseline.initialize(
            (bearing.azimuth, bearing.elevation), range_guess)
        self.P0 = self.P.copy()
        self.nu = None

    def predict(self, motion):
        self.x, self.P = baseline.predict(self.x, self.P, motion.start.velocity,
                                          motion.acceleration, motion.dt)
        if self.x[0] < self.beliefs.min_range:
            raise ValueError(f"range estimate {self.x[0]:.3g} m below "
                             "min_range after predict")

    def update(self, uav, bearing):
        prior = self.P
        z = (bearing.azimuth, bearing.elevation)
        self.nu = np.array([baseline.wrap(z[0] - self.x[1]), z[1] - self.x[2]])
        R = baseline.bearing_sigma(self.x[0]) ** 2 * np.eye(2)
        self.S = baseline.C @ prior @ baseline.C.T + R
        self.x, self.P = baseline.update(self.x, self.P, z)
        if self.x[0] < self.beliefs.min_range:
            raise ValueError(f"range estimate {self.x[0]:.3g} m below "
                             "min_range after update")

    def reinitialize(self, uav, point):
        self.x = spherical(point - uav.position)
        self.P = self.P0.copy()

    def inertial_position(self, uav):
        r, th, ph = self.x
        return uav.position + r * np.array(
            [np.cos(ph) * np.cos(th), np.cos(ph) * np.sin(th), np.sin(ph)])

    def inertial_covariance(self, uav):
        J = cartesian_jacobian(self.x)
        return J @ self.P @ J.T

    def native(self):
        return self.x, self.P, (False, True, False)

    def native_of(self, uav, obj):
        return spherical(obj - uav.position)

    def last_innovation(self):
        return None if self.nu is None else (self.nu, self.S)


COMPARE = """
[compare]
baseline = "cpp"
mode = "closed_loop"
[[compare.variant]]
name = "cpp"
description = "C++ spherical_ekf, RK4 joint, one sub-step"
set = { "estimator.obstacles" = "spherical_ekf", "estimator.destination" = "spherical_ekf" }
[[compare.variant]]
name = "numpy"
description = "the benchmark's numpy EKF as a Python estimator"
set = { "estimator.obstacles" = "numpy_ekf", "estimator.destination" = "numpy_ekf" }
"""


def main():
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    avoidlab.register_estimator(
        "numpy_ekf", NumpyEkf, "the paper's EKF in numpy "
        "(benchmarks/python_ekf_baseline.py)",
        reads=("process_noise", "range_prior", "angle_prior",
               "measurement_noise"),
        native_components=("r [m]", "theta [rad]", "phi [rad]"))
    with tempfile.TemporaryDirectory() as tmp:
        path = pathlib.Path(tmp, "compare.toml")
        path.write_text(textwrap.dedent(COMPARE))
        r = avoidlab.compare(path, runs=runs, threads=2, settings={
            "estimator.propagator": "rk4", "estimator.rk4_substeps": 1,
            "estimator.rk4_covariance": "joint"})
    bands = r.bands
    for name in ("cpp", "numpy"):
        b = bands[(bands.variant == name) & (bands.scope == "all")]
        print(f"{name:6} " + "  ".join(
            f"S-{row.band} {row.percent:.1f} [{row.lo:.1f}, {row.hi:.1f}]"
            for row in b.itertuples()))
    cpp, py = r.runs["cpp"], r.runs["numpy"]
    status_flips = int((cpp["status"] != py["status"]).sum())
    paired = r.paired
    discordant = paired[paired.variant == "numpy"]
    print(f"runs {runs}: status differs in {status_flips}; discordant runs "
          "per band (only C++ / only numpy): " + ", ".join(
              f"S-{row.band} {row.only_baseline}/{row.only_variant}"
              for row in discordant[discordant.scope == "all"].itertuples()))
    d1 = (cpp["D1_m"] - py["D1_m"]).abs()
    print(f"closest approach |D1 C++ - D1 numpy|: median {d1.median():.3g} m, "
          f"max {d1.max():.3g} m")
    timing = {}
    for name in ("cpp", "numpy"):
        t = r.csv(f"variants/{name}/timing.csv")
        timing[name] = t["estimator_s"].sum() / t["track_steps"].sum() * 1e6
    print(f"us per track-step: C++ {timing['cpp']:.2f}, numpy "
          f"{timing['numpy']:.1f} ({timing['numpy'] / timing['cpp']:.0f}x)")


if __name__ == "__main__":
    main()
