#!/usr/bin/env bash
# Every config and flag error path: exit status 2, a message naming the key
# or flag (and the allowed range where there is one, quoting the text given),
# and no output directory left behind. Then the round trip of reals through
# `config --dump`.
set -u
bin="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=check.sh
source "$(dirname "$0")/check.sh"
cases=0
bad_failures=0  # of the expect_bad cases (check.sh counts the checks)

# Args are shown cut to 120 characters (some are 100 kB).
shown() { local a="$*"; echo "${a:0:120}"; }

report_bad() {  # report_bad status needle created args...
  local status="$1" needle="$2" created="$3"
  shift 3
  if [[ $status -ne 2 ]]; then
    echo "FAIL [$(shown "$@")]: exit status $status, expected 2"
    bad_failures=$((bad_failures + 1))
  elif ! grep -qF -- "$needle" "$tmp/stderr"; then
    echo "FAIL [$(shown "$@")]: stderr lacks '$needle':"
    head -c 400 "$tmp/stderr"; echo
    bad_failures=$((bad_failures + 1))
  elif [[ -n "$created" ]]; then
    echo "FAIL [$(shown "$@")]: $created was created"
    bad_failures=$((bad_failures + 1))
  else
    echo "ok   [$(shown "$@")] -> $(head -c 200 "$tmp/stderr")"
  fi
}

expect_bad() {  # expect_bad "needle" args...
  local needle="$1"
  shift
  cases=$((cases + 1))
  local out="$tmp/out$cases"
  timeout 60 "$bin" "$@" --out "$out" --quiet >"$tmp/stdout" 2>"$tmp/stderr"
  local status=$?
  report_bad $status "$needle" "$([[ -e "$out" ]] && echo "$out")" "$@"
}

# Without --out, in an empty directory that must stay empty (no results/).
expect_bad_here() {  # expect_bad_here "needle" args...
  local needle="$1"
  shift
  cases=$((cases + 1))
  local here="$tmp/here$cases"
  mkdir "$here"
  (cd "$here" && timeout 60 "$bin" "$@") >"$tmp/stdout" 2>"$tmp/stderr"
  local status=$?
  report_bad $status "$needle" "$(ls -A "$here" | head -1)" "$@"
}

# The allowed range of an integer key, from `config --keys`: "[lo, hi]".
key_range() {
  "$bin" config --keys | grep -F "| \`$1\` |" | cut -d'|' -f4 | tr -d ' '
}
range_hi() { local r; r="$(key_range "$1")"; r="${r%]}"; echo "${r#*,}"; }

printf '[estimator]\nq_rnage = 1.0\n' >"$tmp/unknown.toml"
printf '[estimator]\na1 = "large"\n' >"$tmp/type.toml"
printf '[estimator]\na1 = nan\n' >"$tmp/nan.toml"
printf '[camera]\ndelta = 1.5\n' >"$tmp/range.toml"
printf '[guidance]\nlaw = "pn"\n' >"$tmp/choice.toml"
printf '[scenario\n' >"$tmp/syntax.toml"

for cmd in mc run reproduce; do
  expect_bad "unknown key 'estimator.q_rnage'" $cmd --config "$tmp/unknown.toml"
  expect_bad "estimator.a1: expected a number" $cmd --config "$tmp/type.toml"
  expect_bad "estimator.a1: value is NaN" $cmd --config "$tmp/nan.toml"
  expect_bad "camera.delta: value 1.5 is out of range; allowed range (0, 1)" \
    $cmd --config "$tmp/range.toml"
done
expect_bad "guidance.law" mc --config "$tmp/choice.toml"
expect_bad "TOML syntax error" mc --config "$tmp/syntax.toml"
expect_bad "unknown key 'estimator.q_rnage'" mc --overlay "$tmp/unknown.toml"
expect_bad "cannot open config file" mc --config "$tmp/missing.toml"
expect_bad "unknown key 'guidance.gain'" mc --set guidance.gain=3
expect_bad "estimator.a1: expected a number" mc --set estimator.a1=abc
expect_bad "estimator.q_range: value is NaN" mc --set estimator.q_range=nan
# A number beyond a double or a 64-bit integer is not the bare word "1e400".
expect_bad "estimator.q_range: 1e400 is beyond the range of a 64-bit float (|x| <= 1.8e308); allowed range [0, inf)" \
  mc --set estimator.q_range=1e400
expect_bad "estimator.a1: -1e999 is beyond the range of a 64-bit float" \
  mc --set estimator.a1=-1e999
expect_bad "monte_carlo.runs: 99999999999999999999 is beyond the range of a 64-bit integer (|x| <= 9.2e18); allowed range [1," \
  mc --set monte_carlo.runs=99999999999999999999
expect_bad "sim.dt: value 0 is out of range" mc --set sim.dt=0
# The moving world (docs/world.md): contradicting settings name the key.
expect_bad "scenario.object_motion_q = 0.5 is the noise of nearly_constant_velocity motion" \
  mc --set scenario.object_motion_q=0.5
expect_bad "scenario.object_motion = static: the intruder family moves its obstacles" \
  mc --set scenario.family=intruder
expect_bad "scenario.intruder.speed_min = 30 must not exceed scenario.intruder.speed_max = 15" \
  mc --set scenario.family=intruder --set scenario.object_motion=constant_velocity \
  --set scenario.intruder.speed_min=30
# A section's check across its fields (the velocity prior's speed range).
expect_bad "estimator.moving_object.speed_min = 20 must not exceed estimator.moving_object.speed_max = 15" \
  mc --set estimator.obstacles=cv_particle_filter \
  --set estimator.moving_object.speed_min=20
# Uncertainty-aware guidance: a z-score below zero, and the velocity's
# with an estimator of a still object (it has no velocity covariance).
expect_bad "guidance.z_position: value -1 is out of range" mc --set guidance.z_position=-1
expect_bad "guidance.z_velocity: value inf is out of range" mc --set guidance.z_velocity=inf
expect_bad "guidance.z_velocity = 1 needs an estimate of the velocity" \
  mc --set guidance.z_velocity=1 --set estimator.obstacles=cartesian_ekf
# The camera's detection probability and pixels.
expect_bad "camera.detection_probability: value 1.5 is out of range; allowed range [0, 1]" \
  mc --set camera.detection_probability=1.5
expect_bad "camera.detection_range_m: value -5 is out of range" \
  mc --set camera.detection_range_m=-5
expect_bad "camera.image_pixels: value -1 is out of range" mc --set camera.image_pixels=-1
# A latency below zero, of no whole number of steps, or as long as the flight.
expect_bad "camera.latency_s: value -0.1 is out of range" mc --set camera.latency_s=-0.1
expect_bad "camera.latency_s = 0.03: latency_s / sim.dt = 1.5 must be a whole number of steps" \
  mc --set camera.latency_s=0.03
expect_bad "camera.latency_s = 500 must be below sim.time_limit" mc --set camera.latency_s=500
# A negative false-alarm rate, an M of N with M > N, an unknown associator.
expect_bad "camera.false_alarm_rate: value -1 is out of range" \
  mc --set camera.false_alarm_rate=-1
expect_bad "association.confirm_hits = 5 must be at most association.confirm_frames = 4" \
  mc --set association.confirm_hits=5 --set association.confirm_frames=4
expect_bad "association.method" mc --set 'association.method="mht"'
expect_bad "navigation.position_sigma: value -1 is out of range" mc --set navigation.position_sigma=-1
# More obstacles than the placement rule can place.
expect_bad "scenario.obstacles: value 9 is out of range; allowed range [1, 8]" \
  mc --set scenario.obstacles=9
expect_bad "scenario.obstacle_spacing_max = 110 is too large for scenario.obstacles = 8" \
  mc --set scenario.obstacles=8
expect_bad "scenario.scripted.heading_time[2] = 700 is not after heading_time[1] = 900" \
  mc --set scenario.family=scripted --set scenario.object_motion=constant_velocity \
  --set 'scenario.scripted.heading_time=[0, 900, 700]' --set 'scenario.scripted.heading_deg=[10, 20, 30]'
expect_bad "scenario.scripted.object[0] has a velocity" \
  mc --set scenario.family=scripted
expect_bad "--record-log: a bearing log holds still objects only" \
  run --set scenario.family=intruder --set scenario.object_motion=constant_velocity \
  --record-log /tmp/avoidlab-never-written.csv
expect_bad "key.path=value" mc --set estimator.a1
expect_bad "monte_carlo.runs: value 0 is out of range" mc --runs 0
expect_bad "monte_carlo.threads" mc --threads -1
expect_bad "--runs" mc --runs many
expect_bad "camera.rate_hz" mc --set camera.rate_hz=30
expect_bad "--tables '5': '5' is not one of 2, 3, 4" reproduce --tables 5
expect_bad "--run-index '-3': value -3 is out of range" run --run-index -3

# ---- Flags: empty values ----
expect_bad "--threads '': empty value; expected a decimal integer in" \
  mc --threads ''
expect_bad "--seed '': empty value" mc --seed ''
expect_bad "--runs '': empty value; expected a decimal integer in [1," \
  mc --runs ''
# "--flag=" is an empty value too, not "take the next argument".
expect_bad "--runs '': empty value" mc --runs=
expect_bad "--config '': empty value" mc --config= --seed 3
expect_bad "--set '': empty value; expected key.path=value" mc --set ''
expect_bad_here "--out '': empty value" reproduce --tables 2 --out= --quiet
expect_bad "--run-index '': empty value" run --run-index ''
expect_bad "--estimator '': empty value; expected one of spherical_ekf" \
  mc --estimator ''
expect_bad "--config '': empty value; expected a TOML config file" \
  mc --config ''
expect_bad "--overlay '': empty value" mc --overlay ''
expect_bad "--tables '': empty value; expected a comma-separated list" \
  reproduce --tables ''
expect_bad "--tables '2,,3': empty item" reproduce --tables 2,,3
expect_bad "--tables ' 2': ' 2' is not one of 2, 3, 4" reproduce --tables ' 2'
expect_bad "--resume '': empty value; expected a directory" tune --resume ''
for cmd in mc run config; do
  expect_bad_here "--out '': empty value; expected a directory" $cmd --out ''
done

# ---- Flags: decimal integers only, the text quoted as given ----
for text in 0x10 1e3 1.5 ' 5' '5 ' +5 010 1_000 five; do
  expect_bad "--runs '$text': not a decimal integer" mc --runs "$text"
done
expect_bad "--seed '0x10': not a decimal integer" mc --seed 0x10
expect_bad "--threads '2.0': not a decimal integer" mc --threads 2.0
expect_bad "--run-index '1e3': not a decimal integer" run --run-index 1e3
expect_bad "--run-index '9223372036854775808': value 9223372036854775808 is out of range; allowed range [0, 9223372036854775807]" \
  run --run-index 9223372036854775808
expect_bad "--run-index '99999999999999999999': value 99999999999999999999 is out of range; allowed range [0, 9223372036854775807]" \
  run --run-index 99999999999999999999
# The ranges are the config keys' own (read back from `config --keys`).
runs_hi="$(range_hi monte_carlo.runs)"
seed_hi="$(range_hi monte_carlo.seed)"
threads_hi="$(range_hi monte_carlo.threads)"
expect_bad "--runs '0': monte_carlo.runs: value 0 is out of range; allowed range $(key_range monte_carlo.runs | sed 's/,/, /')" \
  mc --runs 0
expect_bad "--runs '$((runs_hi + 1))': monte_carlo.runs: value $((runs_hi + 1)) is out of range" \
  mc --runs $((runs_hi + 1))
expect_bad "--runs '99999999999999999999': monte_carlo.runs: value 99999999999999999999 is out of range" \
  mc --runs 99999999999999999999
expect_bad "--seed '$((seed_hi + 1))': monte_carlo.seed: value $((seed_hi + 1)) is out of range; allowed range [0, $seed_hi]" \
  mc --seed $((seed_hi + 1))
expect_bad "--seed '-1': monte_carlo.seed: value -1 is out of range" \
  mc --seed -1
expect_bad "--threads '$((threads_hi + 1))': monte_carlo.threads: value $((threads_hi + 1)) is out of range; allowed range [0, $threads_hi]" \
  mc --threads $((threads_hi + 1))
expect_bad "--threads '-1': monte_carlo.threads: value -1 is out of range" \
  mc --threads -1
expect_bad "--threads '4294967296': monte_carlo.threads: value 4294967296 is out of range" \
  mc --threads 4294967296

# ---- Subcommands ----
expect_bad "unknown subcommand 'bogus'; expected one of: run, mc, reproduce, tune, compare, config, estimators" \
  bogus
expect_bad_here "unknown subcommand 'bogus'" bogus
expect_bad_here "A subcommand is required"

# ---- Config files: regular files of at most 4 MiB ----
mkfifo "$tmp/fifo.toml"
mkdir "$tmp/dir.toml"
for cmd in mc config compare; do
  expect_bad "$tmp/dir.toml: not a regular file (a directory)" \
    $cmd --config "$tmp/dir.toml"
  expect_bad "$tmp/fifo.toml: not a regular file (a FIFO)" \
    $cmd --config "$tmp/fifo.toml"
  expect_bad "$tmp/missing.toml: cannot open config file (No such file or directory)" \
    $cmd --config "$tmp/missing.toml"
done
for dev in /dev/zero /dev/urandom; do
  expect_bad "$dev: not a regular file (a character device)" mc --config $dev
  expect_bad "$dev: not a regular file (a character device)" mc --overlay $dev
done
expect_bad "$tmp/dir.toml: not a regular file (a directory)" \
  run --overlay "$tmp/dir.toml"
{ printf '#'; head -c $((4 * 1024 * 1024 - 2)) /dev/zero | tr '\0' x; echo; } \
  >"$tmp/at_limit.toml"
{ printf '#'; head -c $((4 * 1024 * 1024 - 1)) /dev/zero | tr '\0' x; echo; } \
  >"$tmp/over_limit.toml"
quietly() { "$@" >/dev/null 2>&1; }
check "a config file of exactly 4 MiB is read" \
  quietly "$bin" config --config "$tmp/at_limit.toml" --dump
expect_bad "$tmp/over_limit.toml: 4194305 bytes; a config file may have at most 4194304 bytes (4 MiB)" \
  mc --config "$tmp/over_limit.toml"

# ---- Nesting: dotted-key parts and arrays / inline tables ----
many() { printf "$1%.0s" $(seq "$2"); }  # many TEXT N: TEXT N times
deep_key="a$(many .a 49999)"
printf '[sim]\ndt = 0.02\n%s = 1\n' "$deep_key" >"$tmp/deep_key.toml"
printf '[%s]\n' "$deep_key" >"$tmp/deep_header.toml"
printf 'x = %s1%s\n' "$(many '[' 50000)" "$(many ']' 50000)" \
  >"$tmp/deep_array.toml"
printf 'x = %s1%s\n' "$(many '{a=' 50000)" "$(many '}' 50000)" \
  >"$tmp/deep_table.toml"
printf '[sim]\nx = { %s = 1 }\n' "$deep_key" >"$tmp/deep_inline.toml"
parts="a dotted key or table header with more than 32 parts (the limit is 32)"
nested="arrays and inline tables nested more than 32 deep (the limit is 32)"
expect_bad "$tmp/deep_key.toml:3: $parts" mc --config "$tmp/deep_key.toml"
expect_bad "$tmp/deep_header.toml:1: $parts" mc --config "$tmp/deep_header.toml"
expect_bad "$tmp/deep_array.toml:1: $nested" mc --config "$tmp/deep_array.toml"
expect_bad "$tmp/deep_table.toml:1: $nested" mc --config "$tmp/deep_table.toml"
expect_bad "$tmp/deep_inline.toml:2: $parts" mc --config "$tmp/deep_inline.toml"
expect_bad "$tmp/deep_key.toml:3: $parts" mc --overlay "$tmp/deep_key.toml"
expect_bad "$tmp/deep_key.toml:3: $parts" compare --config "$tmp/deep_key.toml"
expect_bad "a key with more than 32 parts (the limit is 32)" \
  mc --set "$deep_key=1"
expect_bad "--set a$(many .a 32)=1: a key with more than 32 parts" \
  mc --set "a$(many .a 32)=1"
expect_bad "--set x=[[[[" mc --set "x=$(many '[' 50000)1$(many ']' 50000)"
expect_bad "$nested" mc --set "x=$(many '[' 50000)1$(many ']' 50000)"
expect_bad "$parts" mc --set "x={$deep_key=1}"

# ---- Bytes: NUL and invalid UTF-8 are syntax errors with a line ----
printf '[sim]\ndt = 0.02\0\n' >"$tmp/nul.toml"
printf '[sim]\nx = "a\0b"\n' >"$tmp/nul_string.toml"
printf '[sim]\nx = "\xff\xfe"\n' >"$tmp/utf8.toml"
printf '[sim]\n# \xc3\x28\n' >"$tmp/utf8_comment.toml"
expect_bad "$tmp/nul.toml:2: TOML syntax error" mc --config "$tmp/nul.toml"
expect_bad "$tmp/nul_string.toml:2: TOML syntax error" \
  mc --config "$tmp/nul_string.toml"
expect_bad "$tmp/utf8.toml:2: TOML syntax error" mc --config "$tmp/utf8.toml"
expect_bad "$tmp/utf8_comment.toml:2: TOML syntax error" \
  mc --config "$tmp/utf8_comment.toml"
expect_bad "cannot parse value" mc --set "$(printf 'guidance.law=\xff')"

# ---- Round trip: every real validation accepts reads back from the dump ----
round_trip() {  # round_trip key value
  "$bin" config --dump --set "$1=$2" >"$tmp/x.toml" &&
    "$bin" config --config "$tmp/x.toml" --dump >"$tmp/y.toml" &&
    cmp -s "$tmp/x.toml" "$tmp/y.toml"
}
for v in 5e-324 2.2250738585072009e-308 1e308 1.7976931348623157e308 -0.0 \
  0.0 0.1 0.30000000000000004 1e16 123456789.123; do
  check "sim.arrival_radius=$v reads back from config --dump" \
    round_trip sim.arrival_radius "$v"
done
check "-0.0 is dumped as -0.0 (TOML -0 is the integer 0)" \
  grep -qx 'arrival_radius = -0.0' <("$bin" config --dump --set sim.arrival_radius=-0.0)
check "estimator.q_range=5e-324 reads back" round_trip estimator.q_range 5e-324
# Text values with a newline, a tab and a control character are escaped.
check "a text value with control characters reads back" \
  round_trip tuning.local_algorithm "$(printf '"a\\nb\\tc\\u0001"')"

echo "$((cases - bad_failures)) of $cases error cases passed"
checks_done && [[ $bad_failures -eq 0 ]]
