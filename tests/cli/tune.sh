#!/usr/bin/env bash
# `avoidlab tune` as a user runs it: every bad-input case exits 2 before any
# simulation with a message naming the key and writes nothing; --list; a
# study killed with SIGKILL or stopped with Ctrl-C (SIGINT) and resumed
# ends with the same journal (up to the measured timings) and the same
# tuned.toml as an uninterrupted one; 1 and 2 threads give the same
# evaluations; tuned.toml is an overlay that `mc` accepts.
set -u
bin="$1"
tmp="$(mktemp -d)"
trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT
failures=0
cases=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }
ok() { echo "ok   $*"; }

expect_bad() {  # expect_bad "needle" args...
  local needle="$1"
  shift
  cases=$((cases + 1))
  local out="$tmp/bad$cases"
  "$bin" tune "$@" --out "$out" --quiet >"$tmp/stdout" 2>"$tmp/stderr"
  local status=$?
  if [[ $status -ne 2 ]]; then
    fail "[$*]: exit status $status, expected 2"; cat "$tmp/stderr"
  elif ! grep -qF -- "$needle" "$tmp/stderr"; then
    fail "[$*]: stderr lacks '$needle':"; cat "$tmp/stderr"
  elif [[ -e "$out" ]]; then
    fail "[$*]: output directory $out was created"
  else
    ok "[$*] -> $(head -c 150 "$tmp/stderr")"
  fi
}

# A small, fast study: RK4, 16 training runs, 40 evaluations, 16 validation
# runs with another seed; 2 threads unless said otherwise.
evaluations=40
small=(--runs 16 --seed 3 --set estimator.propagator=rk4
       --set tuning.max_evaluations=$evaluations --set tuning.validation_runs=16
       --set tuning.validation_seed=4 --threads 2)

expect_bad "tuning.parameters: unknown key 'estimator.q_rnage'" \
  --set 'tuning.parameters=["estimator.q_rnage"]'
expect_bad "tuning.parameters: 'sim.dt' is not tunable" \
  --set 'tuning.parameters=["sim.dt"]'
expect_bad "'estimator.cartesian.q_position' does not apply" \
  --set 'tuning.parameters=["estimator.cartesian.q_position"]'
expect_bad "tuning.bounds.estimator.a1: search bounds log [5, 0.5] are inverted" \
  --set tuning.bounds.estimator.a1.lo=5 --set tuning.bounds.estimator.a1.hi=0.5
expect_bad "leave the allowed range (0, 1) of estimator.delta" \
  --set tuning.bounds.estimator.delta.hi=1.2
expect_bad "log scale needs lo > 0" \
  --set tuning.bounds.estimator.q_range.lo=0
expect_bad "tuning.algorithm: unknown algorithm \"LN_NOPE\"" \
  --set tuning.algorithm=LN_NOPE
expect_bad "global algorithms need finite bounds" \
  --set tuning.algorithm=GN_DIRECT_L --set tuning.bounds.estimator.a2.hi=inf
expect_bad "tuning.local_algorithm: G_MLSL_LDS is a multi-level algorithm" \
  --set tuning.algorithm=G_MLSL_LDS
expect_bad "needs derivatives" --set tuning.algorithm=LD_LBFGS
expect_bad "tuning.local_algorithm = \"LN_BOBYQA\": TPE uses no local optimiser" \
  --set tuning.algorithm=TPE --set tuning.local_algorithm=LN_BOBYQA
expect_bad "tuning.tpe_startup: value 0 is out of range" \
  --set tuning.algorithm=TPE --set tuning.tpe_startup=0
expect_bad "tuning.max_evaluations: value 0 is out of range" \
  --set tuning.max_evaluations=0
expect_bad "tuning.starts = 8: more local searches than tuning.max_evaluations" \
  --set tuning.starts=8 --set tuning.max_evaluations=5
expect_bad "tuning.validation_seed = 3 equals monte_carlo.seed" \
  --seed 3 --set tuning.validation_seed=3
expect_bad "tuning.objective" --set 'tuning.objective="2 s1 + speed"'
expect_bad "tuning.search_settings" \
  --set 'tuning.search_settings=["estimator.a1=3"]'
expect_bad "tuning.bounds.estimator.a1.low: expected lo, hi or scale" \
  --set tuning.bounds.estimator.a1.low=3
printf '[tuning.bounds]\nestimator.a1 = { lo = 0.1, step = 3 }\n' >"$tmp/step.toml"
expect_bad "unknown key 'tuning.bounds.estimator.a1.step' (expected lo, hi, scale)" \
  --config "$tmp/step.toml"
# Racing: stages and race_alpha.
expect_bad "tuning.stages = [100, 50, 1000]: stages must increase" \
  --runs 1000 --set 'tuning.stages=[100, 50, 1000]'
expect_bad "the last stage must be the training run count monte_carlo.runs = 200" \
  --runs 200 --set 'tuning.stages=[100, 300, 1000]'
expect_bad "tuning.race_alpha: value 0.5 is out of range" \
  --set tuning.race_alpha=0.5
expect_bad "rmse_crlb in tuning.objective are statistics of the whole batch" \
  --runs 300 --set 'tuning.stages=[100, 300]' \
  --set 'tuning.objective="s1 + rmse_crlb"'
# Scenario families and transfer scenarios.
printf '[scenario]\nobstacles = 2\n' >"$tmp/two_obstacles.toml"
printf '[monte_carlo]\nruns = 7\n' >"$tmp/runs_overlay.toml"
printf '[estimator]\nobstacles = "cartesian_ekf"\n' >"$tmp/filter_overlay.toml"
expect_bad "tuning.scenarios[0]: changes monte_carlo.runs (from 1000 to 7)" \
  --runs 1000 --set "tuning.scenarios=[\"$tmp/runs_overlay.toml\"]"
expect_bad "tuning.scenarios[1]: changes estimator.obstacles" \
  --set "tuning.scenarios=[\"$tmp/two_obstacles.toml\", \"$tmp/filter_overlay.toml\"]"
expect_bad "tuning.transfer[0]: \"$tmp/two_obstacles.toml\" is tuning.scenarios[0] already; a transfer scenario is held out from the search" \
  --set "tuning.scenarios=[\"$tmp/two_obstacles.toml\"]" \
  --set "tuning.transfer=[\"$tmp/two_obstacles.toml\"]"
expect_bad "tuning.scenario_weights: 1 weight(s) for 0 tuning.scenarios" \
  --set 'tuning.scenario_weights=[2]'
expect_bad "tuning.scenario_weights: expected an array of numbers in (0, inf), got the element -1" \
  --set "tuning.scenarios=[\"$tmp/two_obstacles.toml\"]" --set 'tuning.scenario_weights=[-1]'
expect_bad "tuning.transfer[0]: " --set "tuning.transfer=[\"$tmp/missing.toml\"]"

# --list
if "$bin" tune --list >"$tmp/list" 2>&1 && grep -q "estimator.q_azimuth" "$tmp/list" &&
   grep -q "log \[1e-08, 0.1\]" "$tmp/list"; then
  ok "--list shows the tunables with bounds and scale"
else
  fail "--list"; cat "$tmp/list"
fi
if "$bin" tune --list --estimator cartesian_ekf | grep -q "estimator.cartesian.q_position"; then
  ok "--list follows the configured estimator"
else
  fail "--list --estimator cartesian_ekf"
fi

# The uninterrupted reference.
"$bin" tune "${small[@]}" --out "$tmp/a" --quiet >"$tmp/a.stdout" 2>"$tmp/a.stderr"
status=$?
if [[ $status -ne 0 ]]; then
  fail "uninterrupted study: exit $status"; cat "$tmp/a.stderr"
else
  ok "uninterrupted study"
fi
for f in journal.jsonl tuned.toml report.md summary.json manifest.json \
         validation/tuned/runs.csv validation/untuned/runs.csv; do
  [[ -s "$tmp/a/$f" ]] || fail "missing $f"
done
grep -q "McNemar" "$tmp/a/report.md" || fail "report.md lacks the McNemar test"

strip_timing() { sed -E 's/"timing":\{[^}]*\}//' "$1"; }

# A new study into a directory that holds a journal is refused.
"$bin" tune "${small[@]}" --out "$tmp/a" --quiet >/dev/null 2>"$tmp/err"
[[ $? -eq 2 ]] && grep -q -- "--resume" "$tmp/err" && ok "refuses to overwrite a journal" ||
  { fail "overwrite of a journal"; cat "$tmp/err"; }

# Resume that does not match the config names the key; nothing changes.
before="$(md5sum "$tmp/a/journal.jsonl")"
"$bin" tune "${small[@]}" --set estimator.m0=25 --resume "$tmp/a" --quiet \
  >/dev/null 2>"$tmp/err"
status=$?
if [[ $status -eq 2 ]] && grep -q "estimator.m0 was 20 and is now 25" "$tmp/err" &&
   [[ "$(md5sum "$tmp/a/journal.jsonl")" == "$before" ]]; then
  ok "resume with another config -> $(head -c 150 "$tmp/err")"
else
  fail "resume mismatch: exit $status"; cat "$tmp/err"
fi

# Resumes the study in $tmp/$1 and checks it ends like the uninterrupted
# one in $tmp/a: the same tuned.toml and journal (up to the timings).
resume_matches() {
  local dir="$tmp/$1" what="$2"
  "$bin" tune "${small[@]}" --resume "$dir" --quiet >/dev/null 2>"$tmp/err"
  local status=$?
  if [[ $status -eq 0 ]] && cmp -s "$tmp/a/tuned.toml" "$dir/tuned.toml" &&
     cmp -s <(strip_timing "$tmp/a/journal.jsonl") <(strip_timing "$dir/journal.jsonl"); then
    ok "$what: same journal and tuned.toml"
  else
    fail "$what: exit $status"; cat "$tmp/err"
    diff <(strip_timing "$tmp/a/journal.jsonl") <(strip_timing "$dir/journal.jsonl") |
      cut -c1-200 | head -6
  fi
}

# Wait until the journal holds $2 lines or the process $1 ends.
wait_lines() {
  local pid="$1" lines="$2" file="$3"
  for _ in $(seq 1 600); do
    [[ -f "$file" ]] && (($(wc -l <"$file") >= lines)) && return 0
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.05
  done
}

# Starts a study into $tmp/$1, kills it with SIGKILL once its journal holds
# $2 lines and sets killed_at to its search evaluations; the rest are its
# arguments.
kill_midway() {
  local dir="$tmp/$1" lines="$2"
  shift 2
  "$bin" tune "$@" --out "$dir" --quiet >/dev/null 2>&1 &
  local pid=$!
  wait_lines $pid "$lines" "$dir/journal.jsonl"
  kill -9 $pid 2>/dev/null
  wait $pid 2>/dev/null
  killed_at=$(($(wc -l <"$dir/journal.jsonl") - 2))
}

# Killed with SIGKILL in the middle of the search, then resumed.
kill_midway b 5 "${small[@]}"
if ((killed_at >= evaluations)); then
  fail "kill -9 came after the search had finished ($killed_at evaluations)"
fi
resume_matches b "kill -9 after $killed_at search evaluations + --resume"

# Ctrl-C: stops after the evaluation in flight, exit 130, partial report.
"$bin" tune "${small[@]}" --out "$tmp/c" --quiet >"$tmp/c.stdout" 2>"$tmp/c.stderr" &
pid=$!
wait_lines $pid 4 "$tmp/c/journal.jsonl"
kill -INT $pid 2>/dev/null
wait $pid
status=$?
stopped_at=$(($(wc -l <"$tmp/c/journal.jsonl") - 2))
if [[ $status -eq 130 ]] && grep -q "Interrupted" "$tmp/c/report.md" &&
   grep -q "INTERRUPTED" "$tmp/c/tuned.toml" && [[ ! -e "$tmp/c/validation" ]] &&
   ((stopped_at < evaluations)); then
  ok "Ctrl-C after $stopped_at evaluations: exit 130, partial report, no validation"
else
  fail "Ctrl-C: exit $status"; cat "$tmp/c.stderr"
fi
resume_matches c "Ctrl-C + --resume"

# One thread: the same evaluations (the header's config records the thread
# count, so it is left out of the comparison).
"$bin" tune "${small[@]:0:${#small[@]}-2}" --threads 1 --out "$tmp/d" --quiet \
  >/dev/null 2>&1
if cmp -s <(strip_timing "$tmp/a/journal.jsonl" | tail -n +2) \
          <(strip_timing "$tmp/d/journal.jsonl" | tail -n +2) &&
   cmp -s "$tmp/a/tuned.toml" "$tmp/d/tuned.toml"; then
  ok "1 and 2 threads: same evaluations and tuned.toml"
else
  fail "1 vs 2 threads differ"
fi

# tuned.toml is an overlay: mc on the validation runs reproduces the
# report's tuned S-1 count.
"$bin" mc --runs 16 --seed 4 --set estimator.propagator=rk4 \
  --overlay "$tmp/a/tuned.toml" --out "$tmp/mc" --quiet >/dev/null 2>"$tmp/err"
status=$?
want=$(python3 -c "import json;print(json.load(open('$tmp/a/summary.json'))['validation']['tuned']['bands_all_obstacles']['S-1']['successes'])")
got=$(python3 -c "import json;print(json.load(open('$tmp/mc/summary.json'))['all_obstacles']['S-1']['successes'])")
if [[ $status -eq 0 && "$want" == "$got" ]]; then
  ok "mc --overlay tuned.toml reproduces the validated S-1 ($got of 16)"
else
  fail "mc --overlay: exit $status, S-1 $got vs report $want"; cat "$tmp/err"
fi

# Raced TPE: 1 and 2 threads give the same evaluations, and a study killed
# in the middle ends, resumed, with the same journal and tuned.toml.
tpe=(--set tuning.algorithm=TPE --set tuning.tpe_startup=6
     --set 'tuning.stages=[8, 16]' --set tuning.race_alpha=0.2 "${small[@]}")
"$bin" tune "${tpe[@]}" --out "$tmp/t2" --quiet >/dev/null 2>"$tmp/err" ||
  { fail "raced TPE study"; cat "$tmp/err"; }
"$bin" tune "${tpe[@]:0:${#tpe[@]}-2}" --threads 1 --out "$tmp/t1" --quiet \
  >/dev/null 2>&1
stopped=$(grep -c '"stopped":true' "$tmp/t2/journal.jsonl")
if cmp -s <(strip_timing "$tmp/t2/journal.jsonl" | tail -n +2) \
          <(strip_timing "$tmp/t1/journal.jsonl" | tail -n +2) &&
   cmp -s "$tmp/t2/tuned.toml" "$tmp/t1/tuned.toml" && grep -q "TPE (6 start-up" "$tmp/t2/report.md"; then
  ok "raced TPE, 1 and 2 threads: same evaluations and tuned.toml ($stopped stopped early)"
else
  fail "raced TPE: 1 vs 2 threads differ"
fi
kill_midway t3 12 "${tpe[@]}"
"$bin" tune "${tpe[@]}" --resume "$tmp/t3" --quiet >/dev/null 2>"$tmp/err"
status=$?
if [[ $status -eq 0 ]] && ((killed_at < evaluations)) &&
   cmp -s "$tmp/t2/tuned.toml" "$tmp/t3/tuned.toml" &&
   cmp -s <(strip_timing "$tmp/t2/journal.jsonl") <(strip_timing "$tmp/t3/journal.jsonl"); then
  ok "raced TPE, kill -9 after $killed_at search evaluations + --resume: same journal and tuned.toml"
else
  fail "raced TPE resume: exit $status, killed at $killed_at"; cat "$tmp/err"
fi

echo "$((cases)) bad-input cases; $failures failure(s)"
[[ $failures -eq 0 ]]
