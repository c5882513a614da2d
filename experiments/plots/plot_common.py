"""Shared by the plot scripts of this folder (not a script): reading the CSV
files of `avoidlab run` and `avoidlab compare` into numpy columns, and the
names of the objects in them. Needs numpy only, not matplotlib.
"""
import csv
import pathlib

import numpy as np

G0 = 9.80665  # standard gravity [m/s^2], for accelerations in g

# trace.csv column prefix -> object name in the compare series files.
SERIES_NAME = {"ob1": "obstacle1", "ob2": "obstacle2", "dest": "destination"}
TRACE_PREFIX = {v: k for k, v in SERIES_NAME.items()}
SERIES_X = {"t": ("series_time.csv", "time since the start of the run [s]"),
            "tgo": ("series_tgo.csv", "time to go to the closest approach [s]")}


def pretty_object(name):
    """'ob1' or 'obstacle1' -> 'obstacle 1', 'dest' -> 'destination'."""
    name = SERIES_NAME.get(name, name)
    return name.replace("obstacle", "obstacle ") if name.startswith("obstacle") else name


def trace_prefix(name):
    """The trace.csv prefix of an object given either way (ob1 or obstacle1)."""
    return TRACE_PREFIX.get(name, name)


def series_object(name):
    """The compare series name of an object given either way."""
    return SERIES_NAME.get(name, name)


def require_file(path):
    path = pathlib.Path(path)
    if not path.is_file():
        raise SystemExit(f"error: {path}: no such file")
    return path


# Columns that hold names even when every name looks like a number.
TEXT_COLUMNS = ("variant", "object", "scope", "phase", "status", "reason")


class Table:
    """A CSV file with a header: numeric columns as float arrays (an empty
    cell is NaN), the others (and TEXT_COLUMNS) as arrays of str."""

    def __init__(self, path):
        self.path = require_file(path)
        with open(self.path, newline="") as f:
            reader = csv.reader(f)
            try:
                self.header = next(reader)
            except StopIteration:
                raise SystemExit(f"error: {self.path}: empty file") from None
            rows = [r for r in reader if r]
        if not rows:
            raise SystemExit(f"error: {self.path}: header but no rows")
        width = len(self.header)
        for i, r in enumerate(rows):
            if len(r) != width:
                raise SystemExit(f"error: {self.path}:{i + 2}: {len(r)} cells, "
                                 f"the header has {width}")
        self.columns = {}
        for j, name in enumerate(self.header):
            cells = [r[j] for r in rows]
            if name in TEXT_COLUMNS:
                self.columns[name] = np.array(cells, dtype=object)
                continue
            try:
                self.columns[name] = np.array([float(c) if c != "" else np.nan for c in cells])
            except ValueError:
                self.columns[name] = np.array(cells, dtype=object)
        self.rows = len(rows)

    def __contains__(self, name):
        return name in self.columns

    def __getitem__(self, name):
        try:
            return self.columns[name]
        except KeyError:
            raise SystemExit(f"error: {self.path}: no column '{name}'") from None

    def require(self, *names):
        missing = [n for n in names if n not in self.columns]
        if missing:
            raise SystemExit(f"error: {self.path}: missing column(s) {', '.join(missing)}")

    def where(self, mask):
        """A view of the rows where mask is true."""
        sub = object.__new__(Table)
        sub.path, sub.header = self.path, self.header
        sub.columns = {k: v[mask] for k, v in self.columns.items()}
        sub.rows = int(np.count_nonzero(mask))
        return sub

    def unique(self, name):
        """The distinct values of a column in the order they first appear."""
        seen = {}
        for v in self[name]:
            seen.setdefault(v, None)
        return list(seen)


# Phase of each step -> (label, line style, colour).
PHASES = {
    "prerun": ("pre-run (no control)", "--", "0.45"),
    "destination": ("closed loop, steering to the destination", "-", "C0"),
    "coast": ("closed loop, coasting (no guidance)", ":", "C0"),
}
OBSTACLE_COLOURS = ("C3", "C1", "C4", "C5")


def step_phases(trace):
    """A phase key per step: prerun, avoid<k>, destination or coast."""
    critical = trace["critical_obstacle"] if "critical_obstacle" in trace else np.full(trace.rows, np.nan)
    coasting = trace["coasting"] if "coasting" in trace else np.zeros(trace.rows)
    keys = []
    for phase, c, coast in zip(trace["phase"], critical, coasting):
        if phase == "prerun":
            keys.append("prerun")
        elif np.isnan(c) or coast == 1:
            keys.append("coast")
        elif c >= 1:
            keys.append(f"avoid{int(c)}")
        else:
            keys.append("destination")
    return keys


def phase_style(key):
    """(legend label, line style, colour) of a step_phases key."""
    if key.startswith("avoid"):
        k = int(key[5:])
        colour = OBSTACLE_COLOURS[(k - 1) % len(OBSTACLE_COLOURS)]
        return f"closed loop, steering past obstacle {k}", "-", colour
    return PHASES[key]


def segments(keys):
    """(key, start, stop) runs of equal phase; each segment ends on the first
    step of the next so the drawn path has no gaps."""
    out, start = [], 0
    for i in range(1, len(keys) + 1):
        if i == len(keys) or keys[i] != keys[start]:
            out.append((keys[start], start, min(i + 1, len(keys))))
            start = i
    return out


def trace_objects(table):
    """The object prefixes of a trace.csv in column order (ob1, ob2, dest)."""
    return [c[: -len("_true_x")] for c in table.header if c.endswith("_true_x")]


def series_table(path, x):
    """Series file of `avoidlab compare` for x in SERIES_X, given the
    compare directory or the file itself; returns (table, x column)."""
    path = pathlib.Path(path)
    if path.is_dir():
        path = path / SERIES_X[x][0]
    table = Table(path)
    if x not in table:
        other = [k for k in SERIES_X if k in table]
        if not other:
            raise SystemExit(f"error: {path}: neither a 't' nor a 'tgo' column")
        x = other[0]
    table.require("variant", "object", "runs")
    return table, x


def object_rows(table, name):
    """The rows of one object of a series table, with a clear message naming
    the objects there are when it is absent."""
    name = series_object(name)
    rows = table.where(table["object"] == name)
    if rows.rows == 0:
        raise SystemExit(f"error: {table.path}: no rows for object '{name}' "
                         f"(there are: {', '.join(table.unique('object'))})")
    return rows


def select_variants(table, wanted=None):
    """The variants of a table in file order, or the comma-separated `wanted`
    ones in that order (an unknown name is an error)."""
    present = table.unique("variant")
    if not wanted:
        return present
    names = [w.strip() for w in wanted.split(",") if w.strip()]
    unknown = [w for w in names if w not in present]
    if unknown:
        raise SystemExit(f"error: {table.path}: no variant(s) {', '.join(unknown)} "
                         f"(there are: {', '.join(present)})")
    return names


def add_series_arguments(parser):
    """The options every series plot takes: --object, --variants, --min-runs."""
    parser.add_argument("--object", default="obstacle1", help="obstacle1 (default), obstacle2 or destination")
    parser.add_argument("--variants", help="comma-separated variants to draw, in this order (default: all)")
    parser.add_argument("--min-runs", type=int, default=1,
                        help="leave out points averaged over fewer runs (default 1)")


def variant_curves(rows, x, wanted, min_runs, columns):
    """One curve per selected variant of one object's series rows: its name,
    colour, x and runs sorted by x, and each of `columns` present, NaN where
    fewer than `min_runs` runs contribute."""
    colours = variant_colours(rows)
    curves = []
    for variant in select_variants(rows, wanted):
        v = rows.where(rows["variant"] == variant)
        order = np.argsort(v[x], kind="stable")
        enough = v["runs"][order] >= max(min_runs, 1)
        curve = {"name": variant, "colour": colours[variant], "x": v[x][order], "runs": v["runs"][order]}
        for name in set(columns) & set(v.columns):
            curve[name] = np.where(enough, v[name][order], np.nan)
        curves.append(curve)
    return curves


def variant_colours(table):
    """Colour of each variant by its place in the whole file, so a variant
    keeps its colour in every plot and in any --variants selection."""
    return {v: f"C{i % 10}" for i, v in enumerate(table.unique("variant"))}


def label_log_axis(axis):
    """Plain numbers on a log axis (0.5, 1, 10, not 10^0), with some minor
    ticks (2, 5, and 3 when it spans about a decade) labelled too when it
    spans less than about two decades, which matplotlib leaves bare."""
    import math

    from matplotlib import ticker

    def minor(v, _):
        lo, hi = sorted(axis.get_view_interval())
        if v <= 0 or lo <= 0:
            return ""
        decades = math.log10(hi / lo)
        lead = round(v / 10 ** math.floor(math.log10(v)))
        keep = () if decades > 2.5 else (2, 5) if decades > 1.2 else (2, 3, 5)
        return f"{v:g}" if lead in keep else ""

    axis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(ticker.FuncFormatter(minor))
