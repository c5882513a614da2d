#!/usr/bin/env bash
# Each computing command writes its files; `config --dump` feeds back in;
# reproduce prints the paper's numbers beside the measured ones.
set -eu
bin="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=check.sh
source "$(dirname "$0")/check.sh"

"$bin" run --run-index 3 --out "$tmp/run" >"$tmp/run.txt"
for f in trace.csv runs.csv summary.json manifest.json; do
  check "run writes $f" test -s "$tmp/run/$f"
done
check "trace has one row per step" test "$(wc -l <"$tmp/run/trace.csv")" -gt 500

"$bin" mc --runs 20 --quiet --out "$tmp/mc" >"$tmp/mc.txt"
for f in runs.csv summary.json manifest.json; do
  check "mc writes $f" test -s "$tmp/mc/$f"
done
check "mc runs.csv has 20 rows" test "$(($(wc -l <"$tmp/mc/runs.csv") - 1))" -eq 20
check "no partial or temp files left" \
  test -z "$(find "$tmp/mc" -name '*.tmp' -o -name 'runs.partial.csv')"
check "manifest records the seed and git" \
  python3 -c "import json,sys; m=json.load(open('$tmp/mc/manifest.json')); sys.exit(0 if m['seed']==1 and m['build']['git'] and m['config']['estimator']['a1']==1 else 1)"

"$bin" config --dump --set estimator.a1=2.5 --set guidance.law=ngg >"$tmp/dump.toml"
"$bin" config --dump --config "$tmp/dump.toml" >"$tmp/dump2.toml"
check "config --dump feeds back in unchanged" cmp -s "$tmp/dump.toml" "$tmp/dump2.toml"
check "dump carries the override" grep -q '^a1 = 2.5$' "$tmp/dump.toml"

"$bin" reproduce --runs 10 --tables 2 --quiet --out "$tmp/rep" >"$tmp/rep.txt"
check "reproduce prints Table 2 with the published 51.3" grep -q "51.3" "$tmp/rep.txt"
check "reproduce writes tables.txt" test -s "$tmp/rep/tables.txt"
check "reproduce writes one folder per study" test -s "$tmp/rep/table2_ngg/runs.csv"
check "--help exits 0" "$bin" --help >/dev/null
checks_done
