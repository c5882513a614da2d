#!/usr/bin/env python3
"""Checks that every column of OLD.csv is in NEW.csv with the same cells.

    scripts/same_columns.py OLD.csv NEW.csv

Used when runs.csv gains a column: the golden files of
tests/data/golden_runs/ are regenerated, and every column they had must come
out byte for byte the same (same rows, same order). Prints the columns NEW
adds; exits 1 naming the first column that differs or is missing.
Standard library only.
"""
import csv
import sys


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    old_header, old_rows = read(sys.argv[1])
    new_header, new_rows = read(sys.argv[2])
    if len(old_rows) != len(new_rows):
        print(f"{sys.argv[2]}: {len(new_rows)} rows, {sys.argv[1]} has {len(old_rows)}")
        return 1
    for column in old_header:
        if column not in new_header:
            print(f"{sys.argv[2]}: no column {column}")
            return 1
        a, b = old_header.index(column), new_header.index(column)
        for i, (x, y) in enumerate(zip(old_rows, new_rows)):
            if x[a] != y[b]:
                print(f"{sys.argv[2]}: column {column}, row {i + 2}: {x[a]!r} became {y[b]!r}")
                return 1
    added = [c for c in new_header if c not in old_header]
    print(f"{sys.argv[2]}: {len(old_header)} columns unchanged in {len(old_rows)} rows; added: {', '.join(added) or 'none'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
