#!/usr/bin/env bash
# `avoidlab run --record-log` then `avoidlab replay` of that log with the
# same config reproduces the run's estimates bit for bit (every trace.csv
# column but the nine guidance ones, row for row), for the default
# estimator and the Cartesian EKF. A rejected log exits 2 naming FILE:LINE
# and writes nothing; non-finite bearings are skipped and counted.
set -u
bin="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=check.sh
source "$(dirname "$0")/check.sh"

# The trace.csv columns before the guidance ones (the last nine).
estimate_columns() {  # estimate_columns trace.csv rows
  local n
  n=$(($(head -1 "$1" | tr ',' '\n' | wc -l) - 9))
  head -n "$2" "$1" | cut -d, -f1-"$n"
}

for estimator in "" "--set estimator.obstacles=cartesian_ekf --set estimator.destination=cartesian_ekf"; do
  name="${estimator:+cartesian_ekf}"
  name="${name:-default}"
  # shellcheck disable=SC2086
  "$bin" run --run-index 4 --set scenario.obstacles=2 $estimator \
    --out "$tmp/run_$name" --record-log "$tmp/$name.csv" >/dev/null
  # shellcheck disable=SC2086
  "$bin" replay "$tmp/$name.csv" --set scenario.obstacles=2 $estimator \
    --out "$tmp/replay_$name" >"$tmp/replay_$name.txt"
  rows=$(wc -l <"$tmp/replay_$name/trace.csv")
  steps=$(grep -v '^#' "$tmp/$name.csv" | tail -n +2 | cut -d, -f1 | uniq | wc -l)
  check "$name: replay trace has one row per logged step ($steps)" \
    test "$rows" -eq $((steps + 1))
  check "$name: the log covers hundreds of steps" test "$steps" -gt 500
  check "$name: replayed estimates equal the run's bit for bit" \
    cmp -s <(estimate_columns "$tmp/run_$name/trace.csv" "$rows") \
    <(estimate_columns "$tmp/replay_$name/trace.csv" "$rows")
  check "$name: guidance columns are empty in the replay" \
    test -z "$(tail -n +2 "$tmp/replay_$name/trace.csv" | grep -v ',,,,,,,,,$')"
  check "$name: runs.csv has the track metrics" \
    grep -q "ob1_rmse_m" "$tmp/replay_$name/runs.csv"
done
differ() { ! cmp -s "$1" "$2"; }
check "the estimators differ (the comparison can fail)" \
  differ <(estimate_columns "$tmp/replay_default/trace.csv" 600) \
  <(estimate_columns "$tmp/replay_cartesian_ekf/trace.csv" 600)

# Rejected: exit 2, FILE:LINE: what, no output directory.
log="$tmp/default.csv"  # line 1 comment, line 2 header, data from line 3
expect_rejected() {  # expect_rejected "needle" file
  local status
  "$bin" replay "$2" --set scenario.obstacles=2 --out "$tmp/rejected" \
    >/dev/null 2>"$tmp/stderr"
  status=$?
  check "rejected ($1): exit 2" test "$status" -eq 2
  check "rejected ($1): message" grep -qF -- "$1" "$tmp/stderr"
  check "rejected ($1): nothing written" test ! -e "$tmp/rejected"
}
sed '5s/obstacle[12]/obstacle7/;5s/destination/obstacle7/' "$log" >"$tmp/unknown.csv"
expect_rejected "$tmp/unknown.csv:5: unknown object 'obstacle7'" "$tmp/unknown.csv"
sed '2s/,uav_vz,/,uav_wz,/' "$log" >"$tmp/column.csv"
expect_rejected "$tmp/column.csv:2: unknown column 'uav_wz'" "$tmp/column.csv"
{ head -n 2 "$log"; sed -n '10p' "$log"; sed -n '3p' "$log"; } >"$tmp/backwards.csv"
expect_rejected "$tmp/backwards.csv:4: time goes backwards" "$tmp/backwards.csv"
expect_rejected "$tmp/missing.csv: no such file" "$tmp/missing.csv"
# The log's header (line 1) states scenario.obstacles = 2 and sim.dt: the
# log replays as recorded with no --set, and gives the same estimates.
"$bin" replay "$log" --out "$tmp/as_recorded" >/dev/null 2>"$tmp/stderr"
check "a recorded two-obstacle log replays without --set" \
  test -s "$tmp/as_recorded/trace.csv"
check "... to the same trace as with --set scenario.obstacles=2" \
  cmp -s "$tmp/as_recorded/trace.csv" "$tmp/replay_default/trace.csv"
# A config that disagrees with the header is refused, naming both.
"$bin" replay "$log" --set scenario.obstacles=1 --out "$tmp/rejected" \
  >/dev/null 2>"$tmp/stderr"
check "header vs --set scenario.obstacles: exit 2" test $? -eq 2
check "header vs --set scenario.obstacles: names both" \
  grep -qF "recorded with scenario.obstacles = 2 (its header, line 1), but the config gives scenario.obstacles = 1" "$tmp/stderr"
check "header vs --set: nothing written" test ! -e "$tmp/rejected"
"$bin" replay "$log" --set sim.dt=0.01 --out "$tmp/rejected" \
  >/dev/null 2>"$tmp/stderr"
check "header vs --set sim.dt: names both" \
  grep -qF "recorded with sim.dt = 0.02 (its header, line 1), but the config gives sim.dt = 0.01" "$tmp/stderr"
"$bin" replay "$log" --set scenario.object_motion=constant_velocity \
  --out "$tmp/rejected" >/dev/null 2>"$tmp/stderr"
check "a moving world refuses a log: exit 2" test $? -eq 2
check "a moving world refuses a log: names the key" \
  grep -qF "a bearing log holds still objects only, and the config gives scenario.object_motion = constant_velocity" "$tmp/stderr"
check "a moving world refuses a log: nothing written" test ! -e "$tmp/rejected"
"$bin" replay "$log" --set sim.belief=truth --out "$tmp/rejected" \
  >/dev/null 2>"$tmp/stderr"
check "perfect information in a replay: exit 2" test $? -eq 2
check "perfect information in a replay: names the key" \
  grep -qF 'sim.belief = "truth" (the perfect-information reference) runs no estimator' "$tmp/stderr"
check "perfect information in a replay: nothing written" test ! -e "$tmp/rejected"
"$bin" replay "$log" --set navigation.position_sigma=1 --out "$tmp/rejected" \
  >/dev/null 2>"$tmp/stderr"
check "navigation error in a replay: exit 2" test $? -eq 2
check "navigation error in a replay: names the key" \
  grep -qF 'navigation.* sets a navigation error' "$tmp/stderr"
"$bin" replay "$log" --set camera.latency_s=0.1 --out "$tmp/rejected" \
  >/dev/null 2>"$tmp/stderr"
check "camera latency in a replay: exit 2" test $? -eq 2
check "camera latency in a replay: names the key" \
  grep -qF 'camera.latency_s, detection_probability' "$tmp/stderr"
check "camera latency in a replay: nothing written" test ! -e "$tmp/rejected"
sed '1s/scenario.obstacles = 2/scenario.obstacles = two/' "$log" >"$tmp/bad_header.csv"
expect_rejected "$tmp/bad_header.csv:1: the avoidlab log header's scenario.obstacles = 'two' is not a whole number" "$tmp/bad_header.csv"
# Without the header line the config decides: under the default one
# obstacle, obstacle2 is unknown.
tail -n +2 "$log" >"$tmp/headerless.csv"
"$bin" replay "$tmp/headerless.csv" --out "$tmp/rejected" >/dev/null 2>"$tmp/stderr"
check "a headerless two-obstacle log under scenario.obstacles = 1 is refused" \
  grep -q "unknown object 'obstacle2'; expected obstacle1 or destination" "$tmp/stderr"

# Skipped: a NaN azimuth is a dropped frame, counted in the summary.
awk -F, -v OFS=, 'NR == 7 || NR == 9 { $3 = "nan" } { print }' "$log" >"$tmp/nan.csv"
"$bin" replay "$tmp/nan.csv" --set scenario.obstacles=2 --out "$tmp/nan" >"$tmp/nan.txt"
check "NaN bearings: replay succeeds" test -s "$tmp/nan/trace.csv"
check "NaN bearings: the summary counts them" \
  grep -q "2 row(s) skipped: 2 with a non-finite azimuth or elevation (first at line 7)" "$tmp/nan.txt"
check "NaN bearings: manifest counts them" \
  python3 -c "import json,sys; m=json.load(open('$tmp/nan/manifest.json')); sys.exit(0 if m['skipped_rows']['bearing_not_finite']==2 else 1)"

# Without truth columns: the truth and error cells are empty.
cut -d, -f1-15 "$log" >"$tmp/no_truth.csv"
"$bin" replay "$tmp/no_truth.csv" --set scenario.obstacles=2 --out "$tmp/no_truth" >/dev/null
check "no truth: the estimates are the same" \
  cmp -s <(estimate_columns "$tmp/no_truth/trace.csv" 300 | cut -d, -f1-10) \
  <(estimate_columns "$tmp/replay_default/trace.csv" 300 | cut -d, -f1-10)
check "no truth: ob1_true_x is empty" \
  test -z "$(tail -n +2 "$tmp/no_truth/trace.csv" | cut -d, -f11 | sort -u)"
checks_done
