"""The study database from Python, and a tuning journal in Optuna (ctest
python.database):
  PYTHONPATH=build/release/python /usr/bin/python3 tests/python/test_database.py AVOIDLAB

The command line records an mc, a compare and a tune study; the package
reads them back as DataFrames equal to the CSV files; the tune study's
journal becomes an Optuna study (in Optuna's own SQLite storage) that
Optuna's matplotlib visualisations draw.
"""
import json
import math
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import textwrap
import unittest

import pandas

import avoidlab
from avoidlab.database import DatabaseError, open_database
from avoidlab.optuna_storage import journal_to_optuna

AVOIDLAB = sys.argv.pop(1) if len(sys.argv) > 1 else "build/release/cli/avoidlab"
TMP = pathlib.Path(tempfile.mkdtemp(prefix="avoidlab_db_py_"))
RESULTS = TMP / "results"


def setUpModule():
    def cli(*args):
        subprocess.run([AVOIDLAB, *args, "--quiet"], check=True,
                       stdout=subprocess.DEVNULL)
    cli("mc", "--runs", "10", "--seed", "2", "--set", "metrics.enabled=true",
        "--out", str(RESULTS / "mc"))
    (TMP / "cmp.toml").write_text(textwrap.dedent("""
        [monte_carlo]
        runs = 6
        [compare]
        baseline = "a"
        [[compare.variant]]
        name = "a"
        [[compare.variant]]
        name = "b"
        set = { "estimator.obstacles" = "cartesian_ekf" }
        """))
    cli("compare", "--config", str(TMP / "cmp.toml"), "--out", str(RESULTS / "cmp"))
    cli("tune", "--runs", "6", "--seed", "3", "--set", "estimator.propagator=rk4",
        "--set", "tuning.max_evaluations=12", "--set", "tuning.validation_runs=6",
        "--set", "scenario.safety_radius=30", "--out", str(RESULTS / "tune"))


def tearDownModule():
    shutil.rmtree(TMP, ignore_errors=True)


def read_csv(path):
    """A CSV as pandas reads it exactly: round-trip floats, only an empty
    cell missing."""
    return pandas.read_csv(path, keep_default_na=False, na_values=[""],
                           float_precision="round_trip")


def assert_frames_equal(test, ours, csv):
    """Equal values column by column (NaN equal to NaN, "" to an empty
    text cell)."""
    test.assertEqual(list(ours.columns), list(csv.columns))
    test.assertEqual(len(ours), len(csv))
    for name in csv.columns:
        for a, b in zip(ours[name], csv[name]):
            if isinstance(b, float) and math.isnan(b):
                test.assertTrue(a is pandas.NA or a == "" or math.isnan(float(a)),
                                f"{name}: {a!r} vs empty")
            elif isinstance(a, str):
                test.assertEqual(a, str(b), name)
            else:
                test.assertEqual(float(a), float(b), name)


class StudyDatabaseTest(unittest.TestCase):
    def setUp(self):
        self.db = open_database(RESULTS / "avoidlab.sqlite")

    def tearDown(self):
        self.db.close()

    def test_studies_as_a_data_frame(self):
        studies = self.db.studies()
        self.assertEqual(list(studies["command"]), ["mc", "compare", "tune"])
        self.assertTrue((studies["status"] == "complete").all())
        self.assertEqual(list(self.db.studies(command="tune").index), [3])
        self.assertEqual(len(self.db.studies(where={"metrics.enabled": True})), 1)
        self.assertEqual(list(self.db.studies(where={"scenario.safety_radius": 30}).index), [3])

    def test_tables_read_back_as_their_csv(self):
        study = self.db.study(1)
        self.assertEqual(study.command, "mc")
        self.assertEqual(study.config["monte_carlo"]["seed"], 2)
        runs = study.table("runs")
        self.assertEqual(runs["run"].dtype, "int64")
        self.assertEqual(runs["D1_m"].dtype, "float64")
        self.assertIn("d1_m", runs.columns)  # the CSV's name, not the SQL one
        assert_frames_equal(self, runs, read_csv(RESULTS / "mc" / "runs.csv"))
        series = study.table("series_tgo")
        assert_frames_equal(self, series, read_csv(RESULTS / "mc" / "series_tgo.csv"))
        compare = self.db.study(2)
        self.assertEqual(set(compare.tables()["name"]),
                         {"bands", "paired", "gap", "estimation", "daa",
                          "runs", "timing", "series_time", "series_tgo"})
        assert_frames_equal(self, compare.table("runs", part="variants/b"),
                            read_csv(RESULTS / "cmp" / "variants" / "b" / "runs.csv"))
        assert_frames_equal(self, compare.table("paired"),
                            read_csv(RESULTS / "cmp" / "paired.csv"))

    def test_evaluations_and_their_per_run_losses(self):
        tune = self.db.study(3)
        journal = (RESULTS / "tune" / "journal.jsonl").read_text().splitlines()
        evaluations = tune.evaluations()
        self.assertEqual(len(evaluations), len(journal) - 1)
        self.assertIn("estimator.q_range", evaluations.columns)
        self.assertIn("term:s1", evaluations.columns)
        first = json.loads(journal[1])
        self.assertEqual(evaluations["objective"][0], first["objective"])
        losses = tune.run_losses()
        self.assertEqual(sorted(set(losses["seq"])), list(range(len(journal) - 1)))
        self.assertEqual(len(losses), 6 * (len(journal) - 1))
        self.assertIn("tuned.toml", tune.files())

    def test_bad_input_is_a_clear_error_naming_the_file(self):
        with self.assertRaisesRegex(DatabaseError, "no study 99"):
            self.db.study(99)
        with self.assertRaisesRegex(DatabaseError, "has no table nope"):
            self.db.study(1).table("nope")
        with self.assertRaisesRegex(DatabaseError, "no study database there"):
            open_database(TMP / "missing.sqlite")
        text = TMP / "text.sqlite"
        text.write_text("not a database\n")
        with self.assertRaisesRegex(DatabaseError, "text.sqlite: not an avoidlab study database"):
            open_database(text)
        self.assertEqual(text.read_text(), "not a database\n")


class OptunaTest(unittest.TestCase):
    def test_a_journal_in_optunas_storage_drawn_by_optuna(self):
        import matplotlib
        matplotlib.use("Agg")
        import optuna
        from optuna.visualization import matplotlib as plots

        storage = f"sqlite:///{TMP / 'optuna.db'}"
        study = journal_to_optuna(RESULTS / "tune" / "journal.jsonl", storage=storage)
        journal = [json.loads(line) for line in
                   (RESULTS / "tune" / "journal.jsonl").read_text().splitlines()[1:]]
        trials = [r for r in journal if r["phase"] in ("baseline", "search")]
        # Read back from Optuna's own storage.
        loaded = optuna.load_study(study_name=study.study_name, storage=storage)
        self.assertEqual(len(loaded.trials), len(trials))
        self.assertEqual(loaded.trials[0].user_attrs["phase"], "baseline")
        finite = [r["objective"] for r in trials if math.isfinite(r["objective"])]
        self.assertAlmostEqual(loaded.best_value, min(finite))
        self.assertIn("validation_tuned", loaded.user_attrs)
        # The same from the study database.
        with open_database(RESULTS / "avoidlab.sqlite") as db:
            from_db = journal_to_optuna(db.study(3))
        self.assertEqual([t.params for t in from_db.trials],
                         [t.params for t in loaded.trials])
        # Optuna's own figures of our study.
        for name, draw in [("history", plots.plot_optimization_history),
                           ("parallel", plots.plot_parallel_coordinate),
                           ("slice", plots.plot_slice)]:
            axes = draw(loaded)
            figure = (axes.flat[0] if hasattr(axes, "flat") else axes).figure
            png = TMP / f"{name}.png"
            figure.savefig(png)
            self.assertGreater(png.stat().st_size, 5000, name)
            matplotlib.pyplot.close("all")


if __name__ == "__main__":
    unittest.main(verbosity=2)
