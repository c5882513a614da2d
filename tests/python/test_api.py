"""The Python API against the command line (ctest python.api):
  PYTHONPATH=build/release/python /usr/bin/python3 tests/python/test_api.py AVOIDLAB
"""
import io
import json
import math
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import textwrap
import traceback
import unittest

import avoidlab

AVOIDLAB = sys.argv.pop(1) if len(sys.argv) > 1 else "build/release/cli/avoidlab"


def compare_config(directory, name, estimator):
    """A comparison config in `directory`: variant `name` (obstacles run by
    `estimator`) against the paper's spherical_ekf."""
    path = pathlib.Path(directory, "compare.toml")
    path.write_text(textwrap.dedent(f"""
        [compare]
        baseline = "spherical"
        [[compare.variant]]
        name = "spherical"
        [[compare.variant]]
        name = "{name}"
        set = {{ "estimator.obstacles" = "{estimator}" }}
        """))
    return path


def compare_with_spherical(name, estimator, runs):
    """avoidlab.compare of that comparison."""
    with tempfile.TemporaryDirectory() as tmp:
        return avoidlab.compare(compare_config(tmp, name, estimator),
                                runs=runs, threads=2)


class ConfigTest(unittest.TestCase):
    def test_default_get_set(self):
        c = avoidlab.Config()
        self.assertEqual(c.get("estimator.q_range"), 0.2)
        self.assertEqual(c.get("estimator.obstacles"), "spherical_ekf")
        c.set("estimator.q_range", 0.5).set("guidance.law", "ngg")
        c.set("camera.field_of_view_gate", True)
        self.assertEqual(c.get("estimator.q_range"), 0.5)
        self.assertEqual(c.get("guidance.law"), "ngg")
        self.assertIs(c.get("camera.field_of_view_gate"), True)
        self.assertEqual(c.get("sim")["dt"], 0.02)

    def test_bad_values_raise_value_error_naming_the_key(self):
        c = avoidlab.Config()
        for key, value, text in [
            ("estimator.q_range", -1, "allowed range [0, inf)"),
            ("guidance.law", "pn", "dgg"),
            ("estimator.obstacles", "nope", "spherical_ekf"),
            ("monte_carlo.runs", 0.5, "monte_carlo.runs"),
            ("no.such_key", 1, "no.such_key"),
        ]:
            with self.assertRaises(ValueError) as e:
                c.set(key, value)
            self.assertIn(key, str(e.exception))
            self.assertIn(text, str(e.exception))
        self.assertEqual(c.get("estimator.q_range"), 0.2)  # unchanged
        with self.assertRaises(KeyError):
            c.get("estimator.nope")

    def test_load_overlays_dump_and_keys(self):
        with tempfile.TemporaryDirectory() as tmp:
            base = pathlib.Path(tmp, "base.toml")
            base.write_text("[scenario]\nobstacles = 2\n")
            over = pathlib.Path(tmp, "over.toml")
            over.write_text("[guidance]\nlaw = \"ngg\"\n")
            c = avoidlab.Config.load(base, overlays=[over])
            self.assertEqual(c.get("scenario.obstacles"), 2)
            self.assertEqual(c.get("guidance.law"), "ngg")
            dumped = pathlib.Path(tmp, "dump.toml")
            dumped.write_text(c.dump())
            self.assertEqual(avoidlab.Config.load(dumped).dump(), c.dump())
            with self.assertRaises(ValueError):
                avoidlab.Config.load(pathlib.Path(tmp, "missing.toml"))
        keys = {k["key"]: k for k in avoidlab.Config().keys()}
        q = keys["estimator.q_range"]
        self.assertEqual(q["allowed"], "[0, inf)")
        self.assertIn("log", q["search"])
        self.assertTrue(q["doc"])

    def test_estimators_and_version(self):
        names = [n for n, _ in avoidlab.estimators()]
        self.assertEqual(names[0], "spherical_ekf")
        self.assertIn("estimators: spherical_ekf", avoidlab.version())


class MonteCarloTest(unittest.TestCase):
    def test_write_is_byte_identical_to_the_command_line(self):
        r = avoidlab.monte_carlo(runs=30, seed=3, threads=2)
        self.assertEqual(len(r.runs), 30)
        self.assertFalse(r.interrupted)
        with tempfile.TemporaryDirectory() as tmp:
            r.write(pathlib.Path(tmp, "py"))
            subprocess.run([AVOIDLAB, "mc", "--runs", "30", "--seed", "3",
                            "--threads", "2", "--quiet", "--out",
                            str(pathlib.Path(tmp, "cli"))], check=True,
                           stdout=subprocess.DEVNULL)
            self.assertEqual(pathlib.Path(tmp, "py", "runs.csv").read_bytes(),
                             pathlib.Path(tmp, "cli", "runs.csv").read_bytes())
            # summary.json: the same but for the measured wall time.
            summaries = [json.loads(pathlib.Path(tmp, d, "summary.json")
                                    .read_text()) for d in ("py", "cli")]
            for s in summaries:
                s.pop("wall_seconds")
            self.assertEqual(summaries[0], summaries[1])
            manifest = json.loads(pathlib.Path(tmp, "py", "manifest.json")
                                  .read_text())
            self.assertEqual(manifest["status"], "complete")

    def test_threads_do_not_change_the_runs(self):
        one = avoidlab.monte_carlo(runs=12, seed=5, threads=1)
        two = avoidlab.monte_carlo(runs=12, seed=5, threads=2)
        self.assertEqual(one.files["runs.csv"], two.files["runs.csv"])

    def test_bands_and_summary(self):
        r = avoidlab.monte_carlo(runs=20, seed=1, threads=2)
        bands = r.bands
        s1 = bands[(bands["object"] == "all") & (bands["band"] == "S-1")]
        self.assertEqual(int(s1["runs"].iloc[0]), 20)
        self.assertLessEqual(float(s1["wilson95_lo"].iloc[0]),
                             float(s1["percent"].iloc[0]))
        self.assertEqual(r.summary["runs"], 20)
        ok = int((r.runs["status"] == "ok").sum())
        self.assertEqual(ok, r.summary["ok"])

    def test_progress_callback(self):
        seen = []
        avoidlab.monte_carlo(runs=16, seed=1, threads=2,
                             progress=lambda done, total: seen.append((done, total)))
        self.assertTrue(seen)
        self.assertEqual(seen[-1], (16, 16))
        self.assertEqual([d for d, _ in seen], sorted(d for d, _ in seen))

    def test_bad_input_raises_and_writes_nothing(self):
        with self.assertRaises(ValueError):
            avoidlab.monte_carlo(runs=-3)

    def test_ctrl_c_stops_cleanly_and_raises_keyboard_interrupt(self):
        script = textwrap.dedent("""
            import os, signal, threading, avoidlab
            threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT)).start()
            try:
                avoidlab.monte_carlo(runs=20000, seed=1, threads=2)
                print("finished")
            except KeyboardInterrupt as e:
                r = e.args[1]
                print("interrupted", r.interrupted, len(r.runs),
                      r.summary["runs"])
            """)
        out = subprocess.run([sys.executable, "-c", script], check=True,
                             capture_output=True, text=True, timeout=120,
                             env=os.environ).stdout.split()
        self.assertEqual(out[:2], ["interrupted", "True"], out)
        self.assertGreater(int(out[2]), 0)
        self.assertLess(int(out[2]), 20000)
        self.assertEqual(int(out[2]), int(out[3]))


class TypedResultsTest(unittest.TestCase):
    """DataFrames built from the library's typed results, equal to what
    pandas reads from the same files' bytes."""

    def assertFrameEqualsFile(self, frame, data):
        import pandas
        from_file = pandas.read_csv(io.BytesIO(data),
                                    float_precision="round_trip")
        self.assertEqual(list(frame.columns), list(from_file.columns))
        for name in frame.columns:
            a, b = frame[name], from_file[name]
            if a.dtype.kind == "f":
                self.assertIn(b.dtype.kind, "fi", name)
                b = b.astype(float)
                self.assertTrue(((a == b) | (a.isna() & b.isna())).all(), name)
            elif a.dtype.kind == "i":
                self.assertEqual(list(a), list(b), name)
            else:
                self.assertEqual(list(a), ["" if isinstance(v, float) and v != v
                                           else str(v) for v in b], name)

    def test_numeric_columns_are_float64_with_nan(self):
        import numpy as np
        r = avoidlab.monte_carlo(runs=30, seed=1, threads=2)
        arrival = r.runs["arrival_time_s"]
        self.assertEqual(arrival.dtype, np.float64)
        self.assertTrue(arrival.isna().any())   # runs that never arrived
        self.assertGreater(arrival.mean(), 0)  # a mean, not an error
        self.assertEqual(r.runs["run"].dtype, np.int64)
        self.assertEqual(r.runs["status"].dtype, object)
        self.assertFrameEqualsFile(r.runs, r.files["runs.csv"])

    def test_comparison_tables_and_the_trace_are_typed(self):
        r = compare_with_spherical("cartesian", "cartesian_ekf", runs=6)
        for name in ("bands", "paired", "estimation"):
            self.assertFrameEqualsFile(getattr(r, name), r.files[f"{name}.csv"])
        self.assertFrameEqualsFile(r.runs["cartesian"],
                                   r.files["variants/cartesian/runs.csv"])
        e = avoidlab.run(run_index=2, seed=4)
        trace = e.frame()
        import pandas
        from_file = pandas.read_csv(io.BytesIO(e.files["trace.csv"]),
                                    float_precision="round_trip")
        for name in e.columns:
            a, b = trace[name], from_file[name]
            self.assertTrue(((a == b) | (a.isna() & b.isna())).all(), name)
        self.assertEqual(list(trace["phase"]), list(from_file["phase"]))


class EpisodeTest(unittest.TestCase):
    def test_trace_arrays_are_views_of_one_buffer(self):
        import numpy as np
        e = avoidlab.run(run_index=3, seed=1)
        x, y = e.trace["x"], e.trace["y"]
        self.assertFalse(x.flags.owndata)
        self.assertTrue(np.shares_memory(x, e.values))
        self.assertTrue(np.shares_memory(y, e.values))
        self.assertEqual(len(x), len(e.values))
        self.assertIn("prerun", e.text["phase"])
        self.assertEqual(e.trace["t"][0], 0.0)

    def test_same_flight_as_the_command_line_and_monte_carlo(self):
        e = avoidlab.run(run_index=3, seed=1)
        with tempfile.TemporaryDirectory() as tmp:
            subprocess.run([AVOIDLAB, "run", "--run-index", "3", "--seed", "1",
                            "--quiet", "--out", tmp], check=True,
                           stdout=subprocess.DEVNULL)
            for name in ("trace.csv", "runs.csv"):
                self.assertEqual(e.files[name],
                                 pathlib.Path(tmp, name).read_bytes(), name)
        mc = avoidlab.monte_carlo(runs=4, seed=1, threads=2)
        self.assertEqual(float(mc.runs["D1_m"].iloc[3]),
                         float(e.record["D1_m"].iloc[0]))


class CommandsTest(unittest.TestCase):
    """reproduce, compare, tune and replay: the command line's files."""

    def test_reproduce_matches_the_command_line(self):
        r = avoidlab.reproduce(tables=[2], runs=8, seed=2, threads=2)
        self.assertIn("Table 2", r.tables)
        with tempfile.TemporaryDirectory() as tmp:
            subprocess.run([AVOIDLAB, "reproduce", "--tables", "2", "--runs",
                            "8", "--seed", "2", "--threads", "2", "--quiet",
                            "--out", tmp], check=True,
                           stdout=subprocess.DEVNULL)
            for study in ("table2_dgg", "table2_ngg"):
                self.assertEqual(r.files[f"{study}/runs.csv"],
                                 pathlib.Path(tmp, study, "runs.csv")
                                 .read_bytes())
        self.assertEqual(len(r.studies["table2_dgg"]), 8)
        with self.assertRaises(ValueError) as e:
            avoidlab.reproduce(tables=[5])
        self.assertIn("--tables", str(e.exception))

    def test_compare_two_variants(self):
        r = compare_with_spherical("cartesian", "cartesian_ekf", runs=6)
        self.assertEqual(sorted(r.runs),
                         ["cartesian", "perfect_information", "spherical"])
        self.assertEqual(len(r.runs["cartesian"]), 6)
        self.assertIn("cartesian", set(r.paired["variant"]))
        self.assertEqual(set(r.gap["variant"]), {"cartesian", "spherical"})
        self.assertEqual(list(r.daa["variant"]),
                         ["spherical", "cartesian", "perfect_information"])
        self.assertIn("## Success bands", r.report)

    def test_compare_replay_and_tune_write_the_command_lines_bytes(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = compare_config(tmp, "cartesian", "cartesian_ekf")
            r = avoidlab.compare(path, runs=6, threads=2)
            cli = pathlib.Path(tmp, "cli")
            subprocess.run([AVOIDLAB, "compare", "--config", str(path),
                            "--runs", "6", "--threads", "2", "--quiet",
                            "--out", str(cli)], check=True,
                           stdout=subprocess.DEVNULL)
            r.write(pathlib.Path(tmp, "py"))
            for name in ("bands.csv", "paired.csv", "gap.csv",
                         "estimation.csv", "daa.csv",
                         "series_time.csv", "series_tgo.csv",
                         "variants/spherical/runs.csv",
                         "variants/cartesian/runs.csv"):
                self.assertEqual(r.files[name], (cli / name).read_bytes(), name)
                self.assertEqual(pathlib.Path(tmp, "py", name).read_bytes(),
                                 (cli / name).read_bytes(), name)
            log = pathlib.Path(tmp, "flight.csv")
            subprocess.run([AVOIDLAB, "run", "--quiet", "--record-log",
                            str(log), "--out", str(pathlib.Path(tmp, "run"))],
                           check=True, stdout=subprocess.DEVNULL)
            subprocess.run([AVOIDLAB, "replay", str(log), "--estimator",
                            "cartesian_ekf", "--quiet", "--out",
                            str(pathlib.Path(tmp, "replay"))], check=True,
                           stdout=subprocess.DEVNULL)
            replayed = avoidlab.replay(log, estimator="cartesian_ekf")
            for name in ("trace.csv", "runs.csv"):
                self.assertEqual(replayed.files[name],
                                 pathlib.Path(tmp, "replay", name).read_bytes())
            tune = pathlib.Path(tmp, "tune.toml")
            tune.write_text("[monte_carlo]\nruns = 6\n[tuning]\n"
                            "max_evaluations = 2\nvalidation_runs = 6\n"
                            "parameters = [\"estimator.a1\"]\n")
            t = avoidlab.tune(tune, threads=2)
            subprocess.run([AVOIDLAB, "tune", "--config", str(tune),
                            "--threads", "2", "--quiet", "--out",
                            str(pathlib.Path(tmp, "tuned"))], check=True,
                           stdout=subprocess.DEVNULL)
            for name in ("validation/untuned/runs.csv",
                         "validation/tuned/runs.csv", "tuned.toml"):
                self.assertEqual(t.files[name],
                                 pathlib.Path(tmp, "tuned", name).read_bytes(),
                                 name)

    def test_estimation_terms_per_run(self):
        c = avoidlab.Config().update({
            "tuning.objective": "crlb_outliers + nees_coverage",
            "estimator.obstacles": "cartesian_ekf"})
        losses = avoidlab.objective(c, runs=4, seed=3, threads=2)
        self.assertEqual(len(losses), 4)
        self.assertTrue(all(0.0 <= x <= 2.0 for x in losses))
        # Statistics of the whole batch have no per-run loss.
        c.set("tuning.objective", "s1 + rmse_crlb")
        with self.assertRaisesRegex(ValueError, "rmse_crlb"):
            avoidlab.objective(c, runs=4, seed=3)

    def test_tune_three_evaluations(self):
        c = avoidlab.Config().update({
            "monte_carlo.runs": 8, "tuning.max_evaluations": 3,
            "tuning.validation_runs": 8,
            "tuning.parameters": ["estimator.a1"]})
        r = avoidlab.tune(c, threads=2)
        search = [e for e in r.journal if e.get("phase") == "search"]
        self.assertEqual(len(search), 3)
        best = min(search, key=lambda e: e["objective"])
        self.assertEqual(r.tuned_config().get("estimator.a1"),
                         best["physical"][0])
        self.assertEqual(sorted(r.validation), ["tuned", "untuned"])

    def test_ctrl_c_during_a_command(self):
        script = textwrap.dedent("""
            import json, os, signal, threading, avoidlab
            threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT)).start()
            try:
                avoidlab.reproduce(tables=[2], runs=20000, threads=2)
                print("finished")
            except KeyboardInterrupt as e:
                m = json.loads(e.args[1].files["manifest.json"])
                print("interrupted", m["status"])
            # Python's own handler is back: the next Ctrl-C is Python's.
            try:
                os.kill(os.getpid(), signal.SIGINT)
                print("not raised")
            except KeyboardInterrupt:
                print("python-handler")
            """)
        out = subprocess.run([sys.executable, "-c", script], check=True,
                             capture_output=True, text=True, timeout=120,
                             env=os.environ).stdout.split()
        self.assertEqual(out, ["interrupted", "interrupted", "python-handler"])

    def test_replay_a_recorded_flight(self):
        with tempfile.TemporaryDirectory() as tmp:
            log = pathlib.Path(tmp, "flight.csv")
            subprocess.run([AVOIDLAB, "run", "--quiet", "--record-log",
                            str(log), "--out", str(pathlib.Path(tmp, "run"))],
                           check=True, stdout=subprocess.DEVNULL)
            r = avoidlab.replay(log, estimator="cartesian_ekf")
        self.assertGreater(len(r.trace), 100)
        self.assertEqual(len(r.runs), 1)
        with self.assertRaises(ValueError):
            avoidlab.replay("/nonexistent/flight.csv")


class StaticEstimator(avoidlab.Estimator):
    """The range guess along the first bearing, never moved (a valid but
    useless estimator); `fault` makes it misbehave at the 50th update."""
    fault = None
    random_keys = []  # the beliefs.random_key of every track made

    def initialize(self, uav, b, r):
        import numpy as np
        StaticEstimator.random_keys.append(self.beliefs.random_key)
        u = np.array([np.cos(b.elevation) * np.cos(b.azimuth),
                      np.cos(b.elevation) * np.sin(b.azimuth),
                      np.sin(b.elevation)])
        self.x = uav.position + r * u
        self.P = np.eye(3) * (self.options["sigma"] ** 2)
        self.updates = 0

    def predict(self, motion):
        pass

    def update(self, uav, b):
        self.updates += 1
        if self.updates == 50 and self.fault == "raise":
            raise RuntimeError("the filter gave up\nsecond line of the message")

    def reinitialize(self, uav, point):
        self.x = point.copy()

    def late(self, kind):
        return self.updates >= 50 and self.fault == kind

    def inertial_position(self, uav):
        import numpy as np
        if self.late("nan"):
            return np.full(3, np.nan)
        if self.late("shape"):
            return self.x[:2]
        return self.x

    def inertial_covariance(self, uav):
        import numpy as np
        if self.late("asymmetric"):
            return self.P + np.triu(np.ones((3, 3)), 1)
        if self.late("negative"):
            return -np.eye(3)
        return self.P


class NativeEstimator(StaticEstimator):
    """The static estimator with the optional methods, which misbehave
    (from the start) as `fault` says."""

    def native(self):
        import numpy as np
        P = self.P if self.fault != "native_shape" else self.P[:2, :2]
        return self.x, P, (False, False, False)

    def native_of(self, uav, obj):
        return obj if self.fault != "native_of_shape" else obj[:1]

    def last_innovation(self):
        import numpy as np
        if self.updates == 0:
            return None
        if self.fault == "innovation_shape":
            return np.zeros(3), np.eye(2)
        return np.zeros(2), np.eye(2)


SIGMA = {"sigma": avoidlab.Real(50.0, lo=0, lo_open=True, unit="m",
                                search=("log", 1.0, 1000.0))}


def _fault(kind, base=StaticEstimator):
    return type(f"Fault_{kind}", (base,), {"fault": kind})


for _kind in (None, "raise", "nan", "shape", "asymmetric", "negative"):
    avoidlab.register_estimator(
        f"py_static_{_kind or 'ok'}", _fault(_kind), "test estimator",
        options=SIGMA, reads=("measurement_noise",))
for _kind in (None, "native_shape", "native_of_shape", "innovation_shape"):
    avoidlab.register_estimator(
        f"py_native_{_kind or 'ok'}", _fault(_kind, NativeEstimator),
        "test estimator", options=SIGMA)


class CvKalman(avoidlab.Estimator):
    """A constant-velocity EKF on x = [p; v] in numpy (a moving state);
    `fault` makes it misbehave from the first call as it says."""
    state = "position_velocity"
    fault = None
    restarts = []  # the (position, velocity) of every reinitialize_state

    def _start(self, position, velocity, r):
        import numpy as np
        self.x = np.concatenate([position, velocity])
        self.P = np.diag([(0.5 * r) ** 2] * 3 + [10.0 ** 2] * 3)

    def initialize(self, uav, b, r):
        import numpy as np
        u = np.array([np.cos(b.elevation) * np.cos(b.azimuth),
                      np.cos(b.elevation) * np.sin(b.azimuth),
                      np.sin(b.elevation)])
        self._start(uav.position + r * u, np.zeros(3), r)

    def predict(self, motion):
        import numpy as np
        dt = motion.dt
        F = np.eye(6)
        F[:3, 3:] = dt * np.eye(3)
        q = 0.01
        Q = q * np.block([[dt ** 3 / 3 * np.eye(3), dt ** 2 / 2 * np.eye(3)],
                          [dt ** 2 / 2 * np.eye(3), dt * np.eye(3)]])
        self.x = F @ self.x
        self.P = F @ self.P @ F.T + Q

    def update(self, uav, b):
        import numpy as np
        d = self.x[:3] - uav.position
        rho2 = d[0] ** 2 + d[1] ** 2
        rho = np.sqrt(rho2)
        r2 = rho2 + d[2] ** 2
        h = np.array([np.arctan2(d[1], d[0]), np.arctan2(d[2], rho)])
        H = np.zeros((2, 6))
        H[0, :2] = [-d[1] / rho2, d[0] / rho2]
        H[1, :3] = [-d[0] * d[2] / (rho * r2), -d[1] * d[2] / (rho * r2),
                    rho / r2]
        nu = np.array([b.azimuth - h[0], b.elevation - h[1]])
        nu[0] = (nu[0] + np.pi) % (2 * np.pi) - np.pi
        R = np.eye(2) * self.beliefs.bearing_sigma(np.sqrt(r2)) ** 2
        S = H @ self.P @ H.T + R
        K = self.P @ H.T @ np.linalg.inv(S)
        self.x = self.x + K @ nu
        I_KH = np.eye(6) - K @ H
        P = I_KH @ self.P @ I_KH.T + K @ R @ K.T
        self.P = 0.5 * (P + P.T)

    def reinitialize(self, uav, point):
        import numpy as np
        self._start(point, np.zeros(3), np.linalg.norm(point - uav.position))

    def reinitialize_state(self, uav, position, velocity):
        CvKalman.restarts.append((position.copy(), velocity.copy()))
        self._start(position, velocity,
                    float(((position - uav.position) ** 2).sum() ** 0.5))

    def inertial_position(self, uav):
        return self.x[:3]

    def inertial_covariance(self, uav):
        return self.P[:3, :3]

    def inertial_velocity(self, uav):
        return self.x[3:] if self.fault != "velocity_shape" else self.x[3:5]

    def inertial_state_covariance(self, uav):
        return self.P if self.fault != "state_covariance_shape" else self.P[:3]


avoidlab.register_estimator("py_cv_ok", CvKalman, "test estimator (moving)",
                            reads=("measurement_noise",))
for _kind in ("velocity_shape", "state_covariance_shape"):
    avoidlab.register_estimator(f"py_cv_{_kind}", _fault(_kind, CvKalman),
                                "test estimator (moving)")


class MovingPythonEstimatorTest(unittest.TestCase):
    def intruders(self, name):
        return (avoidlab.Config().set("scenario.family", "intruder")
                .set("scenario.object_motion", "constant_velocity")
                .set("metrics.enabled", True)
                .set("estimator.obstacles", name))

    def test_a_moving_state_is_declared_scored_and_restarted(self):
        CvKalman.restarts.clear()
        r = avoidlab.monte_carlo(self.intruders("py_cv_ok"), runs=3, seed=1)
        self.assertEqual(r.summary["failed"], 0)
        manifest = r.manifest
        self.assertEqual(
            manifest["tracks"]["obstacles"]["native_components"],
            ["x [m]", "y [m]", "z [m]", "vx [m/s]", "vy [m/s]", "vz [m/s]"])
        # The velocity columns hold the filter's velocity error, not the
        # intruder's speed, which is what a still estimate's error is (the
        # same encounters: the intruders fly straight whatever the UAV does).
        still = avoidlab.monte_carlo(self.intruders("py_static_ok"), runs=3,
                                     seed=1)
        for moving, speed in zip(r.runs["ob1_vel_err_tgo5_mps"],
                                 still.runs["ob1_vel_err_tgo5_mps"]):
            self.assertTrue(math.isfinite(float(moving)), moving)
            self.assertGreater(abs(float(moving) - float(speed)), 1e-6)
        # Step 5 of a moving state: one restart per track, with a velocity.
        self.assertEqual(len(CvKalman.restarts), 3)
        for position, velocity in CvKalman.restarts:
            self.assertEqual(position.shape, (3,))
            self.assertGreater(float((velocity ** 2).sum()), 0.0)

    def test_wrong_shapes_fail_the_run_naming_the_method(self):
        for name, text in [
                ("py_cv_velocity_shape",
                 "py_cv_velocity_shape.inertial_velocity returned shape (2,); "
                 "expected (3,)"),
                ("py_cv_state_covariance_shape",
                 "py_cv_state_covariance_shape.inertial_state_covariance "
                 "returned shape (3, 6); expected (6, 6)")]:
            r = avoidlab.monte_carlo(self.intruders(name), runs=2, seed=1)
            self.assertEqual(r.summary["failed"], 2, name)
            for reason in r.runs["reason"]:
                self.assertIn(text, reason)

    def test_a_state_that_is_not_declared_is_refused(self):
        bad = type("BadState", (CvKalman,), {"state": "velocity"})
        with self.assertRaises(ValueError) as e:
            avoidlab.register_estimator("py_cv_bad_state", bad, "x")
        self.assertIn("position_velocity", str(e.exception))
        self.assertNotIn("py_cv_bad_state",
                         [n for n, _ in avoidlab.estimators()])


class PythonEstimatorTest(unittest.TestCase):
    def config(self, name):
        return (avoidlab.Config().set("estimator.obstacles", name)
                .set("estimator.destination", "spherical_ekf"))

    def test_flown_listed_and_tunable(self):
        self.assertIn("py_static_ok", [n for n, _ in avoidlab.estimators()])
        c = self.config("py_static_ok").set("estimator.py_static_ok.sigma", 20)
        keys = {k["key"]: k for k in c.keys()}
        self.assertEqual(keys["estimator.py_static_ok.sigma"]["value"], "20")
        self.assertTrue(keys["estimator.py_static_ok.sigma"]["applies"])
        with self.assertRaises(ValueError) as e:
            c.set("estimator.py_static_ok.sigma", -1)
        self.assertIn("estimator.py_static_ok.sigma", str(e.exception))
        r = avoidlab.monte_carlo(c, runs=4, seed=1, threads=2)
        self.assertEqual(r.summary["runs"], 4)
        manifest = json.loads(r.files["manifest.json"])
        self.assertIn("py_static_ok", json.dumps(manifest))

    def test_each_track_gets_the_key_of_its_own_stream(self):
        StaticEstimator.random_keys.clear()
        avoidlab.run(self.config("py_static_ok"), run_index=3, seed=9)
        self.assertEqual(StaticEstimator.random_keys, [(9, 3, 0)])

    def test_faults_fail_the_run_naming_estimator_method_and_fault(self):
        for name, code, text in [
                ("py_static_raise", "exception",
                 "py_static_raise.update raised RuntimeError: the filter gave "
                 "up ... (traceback in tracebacks.txt)"),
                ("py_static_nan", "non_finite",
                 "py_static_nan.inertial_position returned a non-finite value"),
                ("py_static_shape", "other",
                 "py_static_shape.inertial_position returned shape (2,); "
                 "expected (3,)"),
                ("py_static_asymmetric", "not_positive_definite",
                 "py_static_asymmetric.inertial_covariance is not symmetric"),
                ("py_static_negative", "not_positive_definite",
                 "py_static_negative.inertial_covariance is not positive "
                 "definite"),
                ("py_native_native_shape", "other",
                 "py_native_native_shape.native()[1] returned shape (2, 2); "
                 "expected (3, 3)"),
                ("py_native_native_of_shape", "other",
                 "py_native_native_of_shape.native_of returned shape (1,); "
                 "expected (3,)"),
                ("py_native_innovation_shape", "other",
                 "py_native_innovation_shape.last_innovation()[0] returned "
                 "shape (3,); expected (2,)")]:
            for metrics in (False, True):
                c = self.config(name).set("metrics.enabled", metrics)
                r = avoidlab.monte_carlo(c, runs=3, seed=1, threads=2)
                self.assertEqual(r.summary["failed"], 3, (name, metrics))
                self.assertEqual(set(r.runs["failure_code"]), {code}, name)
                for reason in r.runs["reason"]:
                    self.assertIn(text, reason)
                    self.assertNotIn("\n", reason)
        r = avoidlab.monte_carlo(self.config("py_static_raise"), runs=2, seed=1)
        self.assertIn("Traceback (most recent call last)", r.tracebacks)
        self.assertIn("second line of the message", r.tracebacks)
        self.assertIn("py_static_raise.update raised in run 1", r.tracebacks)
        self.assertIn("tracebacks.txt", r.files)
        ok = avoidlab.monte_carlo(self.config("py_native_ok").set(
            "metrics.enabled", True), runs=2, seed=1)
        self.assertIsNone(ok.tracebacks)
        self.assertEqual(ok.summary["failed"], 0)

    def test_compare_and_tune_fly_it_too(self):
        r = compare_with_spherical("python", "py_static_ok", runs=4)
        self.assertEqual(len(r.runs["python"]), 4)
        c = self.config("py_static_ok").update({
            "monte_carlo.runs": 4, "tuning.max_evaluations": 3,
            "tuning.validation_runs": 4})
        t = avoidlab.tune(c, threads=2)
        search = [e for e in t.journal if e.get("phase") == "search"]
        self.assertEqual(len(search), 3)
        self.assertIn("estimator.py_static_ok.sigma",
                      json.dumps(t.journal[0]["parameters"]))

    def test_reads_decides_the_tuning_space(self):
        # py_static_ok reads only the R_k model: no prior weight, no Q.
        c = self.config("py_static_ok").set("estimator.destination",
                                            "py_static_ok")
        keys = [k for k, *_ in avoidlab.tuning_space(c)]
        self.assertEqual(keys, ["estimator.m0", "estimator.delta",
                                "estimator.py_static_ok.sigma"])
        c.set("estimator.obstacles", "py_native_ok").set(
            "estimator.destination", "py_native_ok")
        self.assertEqual([k for k, *_ in avoidlab.tuning_space(c)],
                         ["estimator.py_native_ok.sigma"])
        manifest = avoidlab.monte_carlo(c, runs=1).manifest
        self.assertEqual(manifest["tracks"]["obstacles"]["reads"], {})
        self.assertEqual(manifest["tracks"]["obstacles"]["native_components"],
                         ["native 0", "native 1", "native 2"])

    def test_a_python_estimator_runs_on_one_worker_and_says_so(self):
        r = avoidlab.monte_carlo(self.config("py_static_ok"), runs=4, threads=2)
        self.assertEqual(r.threads, 1)
        self.assertIn("one worker", r.threads_note)
        self.assertIn("one worker", r.summary["threads_note"])
        self.assertIn("one worker", r.manifest["threads_note"])
        self.assertEqual(avoidlab.monte_carlo(runs=4, threads=2).threads, 2)

    def test_conformance_checks(self):
        passed = avoidlab.testing.check_estimator("cartesian_ekf")
        self.assertTrue(all(ok for _, ok, _ in passed), passed)
        # The static estimator never converges: that check fails, by name.
        with self.assertRaises(AssertionError) as e:
            avoidlab.testing.check_estimator("py_static_ok")
        self.assertIn("noise-free bearings with parallax converge",
                      str(e.exception))
        report = avoidlab.testing.check_estimator(
            _fault("raise"), name="check_raising", raise_on_failure=False,
            options={"sigma": avoidlab.Real(50.0, lo=0, lo_open=True)})
        failed = [c for c, ok, _ in report if not ok]
        self.assertIn("covariance symmetric positive definite every step",
                      failed)

    def test_an_estimator_is_usable_outside_a_study(self):
        import numpy as np
        beliefs = avoidlab.EstimatorBeliefs(
            avoidlab.Config().set("estimator.m0", 10), random_key=(1, 2, 0))
        self.assertEqual(beliefs.m0, 10)
        self.assertEqual(beliefs.random_key, (1, 2, 0))
        self.assertGreater(beliefs.bearing_sigma(range=100.0), 0)
        self.assertEqual(avoidlab.EstimatorBeliefs().m0, 20)
        f = _fault(None)(beliefs, {"sigma": 5.0})
        uav = avoidlab.UavState(position=[0, 0, 0], velocity=(20.0, 0, 0))
        f.initialize(uav, avoidlab.Bearing(0.1, 0.0), 200.0)
        f.predict(avoidlab.UavMotion(uav, acceleration=np.zeros(3), dt=0.02))
        f.update(uav, avoidlab.Bearing(azimuth=0.1, elevation=0.0))
        self.assertEqual(f.inertial_position(uav).shape, (3,))
        with self.assertRaises(ValueError):
            avoidlab.UavState(position=[1, 2])


class RegistrationTest(unittest.TestCase):
    """A bad declaration is refused when it is registered, with the
    registry's message, and nothing is registered."""

    def refused(self, exception, options, text, name="py_bad"):
        with self.assertRaises(exception) as e:
            avoidlab.register_estimator(name, StaticEstimator, "bad",
                                        options=options)
        self.assertIn(text, str(e.exception))
        self.assertNotIn(name, [n for n, _ in avoidlab.estimators()])

    def test_bad_declarations(self):
        self.refused(ValueError, {"q": avoidlab.Real(-1.0, lo=0)},
                     "the default of estimator.py_bad.q: value -1 is out of "
                     "range; allowed range [0, inf)")
        self.refused(ValueError, {"q": avoidlab.Real(1.0, lo=0, hi=10,
                                                     search=("log", 0.5, 100))},
                     "estimator.py_bad.q: search bounds log [0.5, 100] lie "
                     "outside the allowed range [0, 10]")
        self.refused(ValueError, {"q": avoidlab.Real(1.0, lo=0,
                                                     search=("log", 0, 1))},
                     "on a log scale need lo > 0")
        self.refused(ValueError, {"my q": avoidlab.Real(1.0)},
                     "estimator.py_bad.'my q': a field name must be")
        self.refused(TypeError, {"q": 0.5},
                     "options['q'] is a float (0.5); declare it with "
                     "avoidlab.Real(...)")
        with self.assertRaises(ValueError) as e:
            avoidlab.register_estimator("py_bad3", StaticEstimator, "bad",
                                        reads=("prior",))
        self.assertIn("'prior' is not a group of shared beliefs",
                      str(e.exception))
        with self.assertRaises(ValueError):
            avoidlab.Real(1.0, search=("cubic", 1, 2))

    def test_a_taken_name_is_refused(self):
        with self.assertRaises(ValueError) as e:
            avoidlab.register_estimator("cartesian_ekf", StaticEstimator, "x")
        self.assertIn("registered twice", str(e.exception))


class CallbackTest(unittest.TestCase):
    def test_a_raising_callback_propagates_as_itself(self):
        class Stop(Exception):
            pass

        def callback(done, total):
            if done >= 3:
                raise Stop(f"enough at {done}")
        try:
            avoidlab.monte_carlo(runs=200, seed=1, threads=2, progress=callback)
            self.fail("the callback's exception did not propagate")
        except Stop as e:  # not assertRaises: it drops the traceback
            error = e
        result = error.avoidlab_result
        self.assertTrue(result.interrupted)
        self.assertGreaterEqual(len(result.runs), 3)
        self.assertLess(len(result.runs), 200)
        self.assertIn("runs.partial.csv", result.files)
        # The traceback reaches into the callback.
        self.assertTrue(any("raise Stop" in line for line in
                            traceback.format_tb(error.__traceback__)))

    def test_a_callback_of_the_wrong_signature_raises_type_error(self):
        with self.assertRaises(TypeError):
            avoidlab.monte_carlo(runs=20, seed=1, progress=lambda done: None)
        with self.assertRaises(TypeError):
            avoidlab.monte_carlo(runs=20, seed=1, progress=5)


class ImportTest(unittest.TestCase):
    def test_testing_comes_with_the_package_and_it_is_typed(self):
        out = subprocess.run(
            [sys.executable, "-c",
             "import avoidlab; print(avoidlab.testing.check_estimator.__name__)"],
            check=True, capture_output=True, text=True, env=os.environ).stdout
        self.assertEqual(out.strip(), "check_estimator")
        package = pathlib.Path(avoidlab.__file__).parent
        self.assertTrue((package / "py.typed").is_file())


if __name__ == "__main__":
    unittest.main(verbosity=2)
