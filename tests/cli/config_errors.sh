#!/usr/bin/env bash
# Every config error path: exit status 2, a message naming the key (and the
# allowed range where there is one), and no output directory left behind.
set -u
bin="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
cases=0

expect_bad() {  # expect_bad "needle" args...
  local needle="$1"
  shift
  cases=$((cases + 1))
  local out="$tmp/out$cases"
  "$bin" "$@" --out "$out" --quiet >"$tmp/stdout" 2>"$tmp/stderr"
  local status=$?
  if [[ $status -ne 2 ]]; then
    echo "FAIL [$*]: exit status $status, expected 2"; failures=$((failures + 1))
  elif ! grep -qF -- "$needle" "$tmp/stderr"; then
    echo "FAIL [$*]: stderr lacks '$needle':"; cat "$tmp/stderr"
    failures=$((failures + 1))
  elif [[ -e "$out" ]]; then
    echo "FAIL [$*]: output directory $out was created"
    failures=$((failures + 1))
  else
    echo "ok   [$*] -> $(head -c 160 "$tmp/stderr")"
  fi
}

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
expect_bad "sim.dt: value 0 is out of range" mc --set sim.dt=0
expect_bad "key.path=value" mc --set estimator.a1
expect_bad "monte_carlo.runs: value 0 is out of range" mc --runs 0
expect_bad "monte_carlo.threads" mc --threads -1
expect_bad "--runs" mc --runs many
expect_bad "camera.rate_hz" mc --set camera.rate_hz=30
expect_bad "--tables" reproduce --tables 5
expect_bad "--run-index" run --run-index -3

echo "$((cases - failures)) passed, $failures failed"
[[ $failures -eq 0 ]]
