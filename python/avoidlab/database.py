"""The study database from Python: every study the commands recorded in
``avoidlab.sqlite`` (docs/outputs.md, The study database) as pandas
DataFrames, read with the standard library's sqlite3 (read only: nothing
here changes the file).

    db = avoidlab.database.open_database("results/avoidlab.sqlite")
    db.studies(command="mc", where={"guidance.law": "ngg"})
    study = db.study(3)
    study.table("runs")               # runs.csv, typed as the study stored it
    study.evaluations()               # a tuning study's journal
"""

from __future__ import annotations

import json
import math
import os
import pathlib
import sqlite3
from typing import TYPE_CHECKING, Any, Mapping, Optional, Union

if TYPE_CHECKING:
    import pandas

PathLike = Union[str, "os.PathLike[str]"]

#: The schema this package reads; a newer file is refused.
SCHEMA = 1

_STUDY_COLUMNS = ("id", "command", "label", "directory", "status",
                  "started_utc", "finished_utc", "wall_seconds", "config_hash",
                  "git", "git_dirty", "version", "build_type", "host",
                  "threads", "ranks", "seed", "runs", "note")

# CellType of record/table.h: 0 text, 1 integer, 2 real.
_TEXT, _INTEGER, _REAL = 0, 1, 2


class DatabaseError(Exception):
    """A file that is not a study database, a newer schema, no such
    study or table: the message names the file."""


def _sql_column_names(names: list[str]) -> list[str]:
    """The SQL column of each CSV column (SQLite ignores case, so the
    second of two names equal but for case gets "__2"), as the library
    names them."""
    seen: dict[str, int] = {}
    out = []
    for name in names:
        n = seen.get(name.lower(), 0) + 1
        seen[name.lower()] = n
        out.append(name if n == 1 else f"{name}__{n}")
    return out


def _real(value: Any) -> float:
    if value is None:
        return math.nan
    if isinstance(value, str):  # a written nan or inf
        return float(value)
    return float(value)


class StoredStudy:
    """One study of the database.

    id, command, label, directory, status, note: its row;
    manifest, summary: manifest.json and summary.json (summary None when
        the study wrote none);
    config: the resolved config as a dict (the manifest's ``config``).
    """

    def __init__(self, database: "StudyDatabase", row: sqlite3.Row) -> None:
        self._db = database
        self.id = int(row["id"])
        self.command = str(row["command"])
        self.label = str(row["label"])
        self.directory = str(row["directory"])
        self.status = str(row["status"])
        self.note = str(row["note"] or "")
        self.manifest: dict[str, Any] = json.loads(row["manifest"])
        self.summary: Optional[dict[str, Any]] = (
            json.loads(row["summary"]) if row["summary"] else None)

    @property
    def config(self) -> dict[str, Any]:
        config: dict[str, Any] = self.manifest.get("config", {})
        return config

    def tables(self) -> "pandas.DataFrame":
        """The stored tables: name, part, rows."""
        import pandas
        rows = self._db._query(
            "SELECT name, part, rows FROM study_tables WHERE study_id = ? "
            "ORDER BY rowid", (self.id,))
        return pandas.DataFrame([tuple(r) for r in rows],
                                columns=["name", "part", "rows"])

    def table(self, name: str, part: str = "") -> "pandas.DataFrame":
        """A stored table under its CSV column names: reals float64 (NaN
        where empty), integers int64 (Int64 when a cell is empty), texts
        str ("" where empty). ``part``: "" for the study's own, else its
        folder ("variants/ekf", "table2_dgg", "validation/tuned")."""
        import pandas
        found = self._db._query(
            "SELECT schema FROM study_tables WHERE study_id = ? AND name = ? "
            "AND part = ?", (self.id, name, part))
        if not found:
            have = ", ".join(f"{r['name']}" + (f" (part {r['part']})" if r["part"] else "")
                             for r in self._db._query(
                                 "SELECT name, part FROM study_tables WHERE "
                                 "study_id = ?", (self.id,)))
            raise DatabaseError(f"{self._db.path}: study {self.id} has no table "
                                f"{name}{' in part ' + part if part else ''}; "
                                f"it has: {have or 'none'}")
        schema = json.loads(found[0]["schema"])
        columns = schema["columns"]
        names = [c["name"] for c in columns]
        sql = ", ".join('"' + n.replace('"', '""') + '"'
                        for n in _sql_column_names(names))
        table = '"t_' + name.replace('"', '""') + '"'
        rows = self._db._query(
            f"SELECT {sql} FROM {table} WHERE study_id = ? AND part = ? "
            "ORDER BY row", (self.id, part))
        data: dict[str, Any] = {}
        for k, column in enumerate(columns):
            cells = [r[k] for r in rows]
            if column["type"] == _TEXT:
                data[column["name"]] = pandas.Series(
                    ["" if c is None else str(c) for c in cells], dtype=object)
            elif column["type"] == _INTEGER:
                empty = any(c is None for c in cells)
                data[column["name"]] = pandas.Series(
                    cells, dtype="Int64" if empty else "int64")
            else:
                data[column["name"]] = pandas.Series(
                    [_real(c) for c in cells], dtype="float64")
        return pandas.DataFrame(data)

    def files(self) -> dict[str, str]:
        """The stored text files by name (report.md, tuned.toml, ...)."""
        return {str(r["name"]): str(r["content"]) for r in self._db._query(
            "SELECT name, content FROM study_files WHERE study_id = ? "
            "ORDER BY name", (self.id,))}

    def journal_header(self, part: str = "") -> Optional[dict[str, Any]]:
        """The tuning journal's first line (parameter space, objective,
        training and validation runs), or None."""
        name = f"{part}/journal_header.json" if part else "journal_header.json"
        text = self.files().get(name)
        return json.loads(text) if text else None

    def evaluation_records(self, part: str = "") -> list[dict[str, Any]]:
        """The journal's evaluation lines, as dicts, in order."""
        return [json.loads(r["record"]) for r in self._db._query(
            "SELECT record FROM evaluations WHERE study_id = ? AND part = ? "
            "ORDER BY seq", (self.id, part))]

    def evaluations(self, part: str = "") -> "pandas.DataFrame":
        """One row per evaluation: seq, phase, label, index, objective,
        wall_seconds, cpu_us_per_track_step, one column per parameter (its
        key, the physical value) and one per loss term ("term:s1")."""
        import pandas
        header = self.journal_header(part)
        keys = [p["key"] for p in header["parameters"]] if header else []
        rows = []
        for seq, record in enumerate(self.evaluation_records(part)):
            timing = record.get("timing", {})
            row: dict[str, Any] = {
                "seq": seq, "phase": record.get("phase", ""),
                "label": record.get("label", ""),
                "index": record.get("index", 0),
                "objective": _real(record.get("objective")),
                "wall_seconds": _real(timing.get("wall_seconds")),
                "cpu_us_per_track_step": _real(timing.get("cpu_us_per_track_step")),
            }
            physical = record.get("physical", [])
            for i, value in enumerate(physical):
                row[keys[i] if i < len(keys) else f"x{i}"] = _real(value)
            for term, value in (record.get("terms") or {}).items():
                row[f"term:{term}"] = _real(value)
            rows.append(row)
        return pandas.DataFrame(rows)

    def run_losses(self, part: str = "") -> "pandas.DataFrame":
        """The per-run losses of the evaluations: seq, run, loss."""
        import pandas
        rows = self._db._query(
            "SELECT seq, run, loss FROM evaluation_losses WHERE study_id = ? "
            "AND part = ? ORDER BY seq, run", (self.id, part))
        return pandas.DataFrame(
            {"seq": pandas.Series([r[0] for r in rows], dtype="int64"),
             "run": pandas.Series([r[1] for r in rows], dtype="int64"),
             "loss": pandas.Series([_real(r[2]) for r in rows], dtype="float64")})

    def __repr__(self) -> str:
        return (f"<avoidlab study {self.id}: {self.command} {self.label}, "
                f"{self.status}>")


class StudyDatabase:
    """A study database, open for reading (``open_database``)."""

    def __init__(self, path: PathLike) -> None:
        self.path = os.fspath(path)
        if not pathlib.Path(self.path).is_file():
            raise DatabaseError(
                f"{self.path}: no study database there (commands record "
                "their studies in avoidlab.sqlite beside their --out)")
        uri = pathlib.Path(self.path).resolve().as_uri() + "?mode=ro"
        self._connection = sqlite3.connect(uri, uri=True, timeout=20.0)
        self._connection.row_factory = sqlite3.Row
        try:
            found = self._query("SELECT value FROM meta WHERE key = 'schema'")
        except sqlite3.DatabaseError as e:
            self._connection.close()
            raise DatabaseError(
                f"{self.path}: not an avoidlab study database ({e})") from None
        if not found:
            raise DatabaseError(f"{self.path}: not an avoidlab study database")
        schema = int(found[0][0])
        if schema > SCHEMA:
            raise DatabaseError(
                f"{self.path}: schema version {schema} is newer than this "
                f"package's {SCHEMA}; read it with the avoidlab that wrote it")

    def _query(self, sql: str, values: tuple[Any, ...] = ()) -> list[sqlite3.Row]:
        return list(self._connection.execute(sql, values))

    def studies(self, command: Optional[str] = None,
                status: Optional[str] = None,
                where: Optional[Mapping[str, Any]] = None) -> "pandas.DataFrame":
        """The studies, one row each (indexed by id): command, label,
        directory, status, times, config hash, git, build, host, threads,
        seed, runs, note. ``where``: config keys and the values they must
        have ({"guidance.law": "ngg"})."""
        import pandas
        sql = f"SELECT {', '.join(_STUDY_COLUMNS)} FROM studies WHERE 1 = 1"
        values: list[Any] = []
        if command:
            sql += " AND command = ?"
            values.append(command)
        if status:
            sql += " AND status = ?"
            values.append(status)
        for key, value in (where or {}).items():
            if isinstance(value, bool):
                sql += " AND json_type(config_json, ?) = ?"
                values += ["$." + key, "true" if value else "false"]
            else:
                sql += " AND json_extract(config_json, ?) = ?"
                values += ["$." + key, value]
        rows = self._query(sql + " ORDER BY id", tuple(values))
        df = pandas.DataFrame([tuple(r) for r in rows], columns=list(_STUDY_COLUMNS))
        df["git_dirty"] = df["git_dirty"].astype(bool)
        return df.set_index("id")

    def study(self, study_id: int) -> StoredStudy:
        """One study by its id."""
        rows = self._query("SELECT * FROM studies WHERE id = ?", (int(study_id),))
        if not rows:
            raise DatabaseError(f"{self.path}: no study {study_id}")
        return StoredStudy(self, rows[0])

    def close(self) -> None:
        self._connection.close()

    def __enter__(self) -> "StudyDatabase":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def open_database(path: PathLike = "results/avoidlab.sqlite") -> StudyDatabase:
    """The study database at ``path``, for reading."""
    return StudyDatabase(path)
