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

# Output hygiene (docs/outputs.md, Empty cells): a value that does not exist
# is an empty cell, so no cell of a successful run is nan or inf; JSON has
# null, never NaN; and under --quiet nothing but avoidlab's own lines
# reaches stderr, even where Ceres (glog) complains in the batch smoother.
ok_rows_finite() {  # ok_rows_finite runs.csv: no nan/inf cell in an ok row
  [[ -s "$1" ]] && ! awk -F, 'NR > 1 && $2 == "ok"' "$1" |
    grep -qiE '(^|,)-?(nan|inf)(,|$)'
}
json_strict() {  # json_strict FILE: parses without NaN or Infinity
  python3 -c "import json,sys
def bad(c): raise ValueError(c)
json.load(open(sys.argv[1]), parse_constant=bad)" "$1"
}
only_own_stderr() {  # only_own_stderr FILE: every stderr line is avoidlab's
  ! grep -qv '^avoidlab' "$1"
}
hyg=0
while read -r name args; do
  hyg=$((hyg + 1))
  # shellcheck disable=SC2086
  "$bin" mc $args --seed 7 --quiet --out "$tmp/hyg$hyg" >/dev/null 2>"$tmp/hyg$hyg.err" || true
  check "$name: ok rows of runs.csv have no nan" ok_rows_finite "$tmp/hyg$hyg/runs.csv"
  check "$name: summary.json has no NaN" json_strict "$tmp/hyg$hyg/summary.json"
  check "$name: nothing else on stderr under --quiet" only_own_stderr "$tmp/hyg$hyg.err"
done <<'EOF_CONFIGS'
truth-belief --runs 6 --set sim.belief=truth
no-prerun --runs 6 --set track.prerun_duration=0
metrics --runs 6 --set metrics.enabled=true --set track.prerun_duration=0
smoother-two-obstacles --runs 6 --estimator batch_smoother --set scenario.obstacles=2 --set track.prerun_duration=0
smoother-ceres-warnings --runs 4 --estimator batch_smoother --set estimator.m0=1e-300
smoother-ceres-errors --runs 4 --estimator batch_smoother --set scenario.speed_u_min=1e150 --set scenario.speed_u_max=1e151
EOF_CONFIGS
check "metrics: series and timing CSVs have no nan" \
  bash -c '! grep -qiE "(^|,)-?(nan|inf)(,|$)" "$1"/series_*.csv "$1"/timing.csv' _ "$tmp/hyg3"
check "run: trace.csv has no nan" \
  bash -c '! grep -qiE "(^|,)-?(nan|inf)(,|$)" "$1"' _ "$tmp/run/trace.csv"
# The progress line (stderr is not a terminal here: one line per tenth)
# gives no rate before a second has passed: the first run of a fast study
# is not "4545454.5 runs/s". The last line has the total time.
"$bin" mc --runs 40 --seed 7 --out "$tmp/progress" >/dev/null 2>"$tmp/progress.err"
check "progress: the first line has no rate" \
  bash -c 'head -1 "$1" | grep -qx "mc: 1/40 runs"' _ "$tmp/progress.err"
check "progress: the last line has the total time" \
  bash -c 'tail -1 "$1" | grep -qE "^mc: 40/40 runs, [0-9.]+ runs/s, done in [0-9]+ s$"' _ "$tmp/progress.err"
check "run: no cone where no obstacle is critical" python3 -c "
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r['critical_obstacle'] == '0']
sys.exit(0 if rows and all(r['cone_a'] == r['cone_b'] == '' for r in rows) else 1)" "$tmp/run/trace.csv"
checks_done
