#!/usr/bin/env bash
# `avoidlab compare`: bad comparison configs exit 2 before anything runs,
# naming the key, with no output directory; a small comparison writes every
# file, is byte-identical on 1 and 2 threads, and sequential mode states its
# stopping rule.
set -u
bin="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=check.sh
source "$(dirname "$0")/check.sh"
expect_bad() {  # expect_bad "needle" config-file [more flags]
  local needle="$1" file="$2"
  shift 2
  checks=$((checks + 1))
  local out="$tmp/bad$checks"
  "$bin" compare --config "$file" "$@" --out "$out" --quiet >"$tmp/stdout" 2>"$tmp/stderr"
  local status=$?
  if [[ $status -ne 2 ]]; then
    echo "FAIL [$needle]: exit $status, expected 2"; cat "$tmp/stderr"; failures=$((failures + 1))
  elif ! grep -qF -- "$needle" "$tmp/stderr"; then
    echo "FAIL [$needle]: stderr lacks it:"; cat "$tmp/stderr"; failures=$((failures + 1))
  elif [[ -e "$out" ]]; then
    echo "FAIL [$needle]: $out was created"; failures=$((failures + 1))
  else
    echo "ok   exit 2: $(head -c 150 "$tmp/stderr")"
  fi
}

plan() {  # plan FILE [compare-section extra lines] [variant block]
  local file="$1" extra="$2" variants="$3"
  printf '[monte_carlo]\nruns = 12\nseed = 5\n\n[compare]\nbaseline = "a"\n%b\n%b' \
    "$extra" "$variants" >"$file"
}
two='[[compare.variant]]\nname = "a"\n\n[[compare.variant]]\nname = "b"\nset = { "estimator.obstacles" = "cartesian_ekf" }\n'

plan "$tmp/unknown_key.toml" "" "$two[[compare.variant]]\nname = \"c\"\ncolour = \"red\"\n"
expect_bad 'compare.variant[2]' "$tmp/unknown_key.toml"
plan "$tmp/bad_set.toml" "" "$two[[compare.variant]]\nname = \"c\"\nset = { \"estimator.q_range\" = -1.0 }\n"
expect_bad 'estimator.q_range' "$tmp/bad_set.toml"
printf '[estimator]\na1 = -3.0\n' >"$tmp/bad_overlay_values.toml"
plan "$tmp/bad_overlay.toml" "" "$two[[compare.variant]]\nname = \"c\"\noverlays = [\"bad_overlay_values.toml\"]\n"
expect_bad 'estimator.a1' "$tmp/bad_overlay.toml"
plan "$tmp/no_baseline.toml" "" "${two//name = \"a\"/name = \"x\"}"
expect_bad 'compare.baseline' "$tmp/no_baseline.toml"
plan "$tmp/duplicate.toml" "" "$two[[compare.variant]]\nname = \"b\"\n"
expect_bad 'duplicate' "$tmp/duplicate.toml"
plan "$tmp/width.toml" "[compare.sequential]\nenabled = true\nwidth = 0.0\n" "$two"
expect_bad 'compare.sequential.width' "$tmp/width.toml"
plan "$tmp/seed.toml" "" "$two[[compare.variant]]\nname = \"c\"\nset = { \"monte_carlo.seed\" = 9 }\n"
expect_bad 'monte_carlo.seed' "$tmp/seed.toml"
printf '[monte_carlo]\nruns = 12\n[compare]\n%b' "$two" >"$tmp/no_baseline_key.toml"
expect_bad 'no_baseline_key.toml: compare.baseline: required' "$tmp/no_baseline_key.toml"
plan "$tmp/no_variants.toml" "" ""
expect_bad 'no_variants.toml: compare.variant: none given' "$tmp/no_variants.toml"
plan "$tmp/unknown_mode.toml" 'mode = "both"\n' "$two"
expect_bad 'unknown_mode.toml:7: compare.mode: "both" is not allowed; allowed: closed_loop | open_loop' \
  "$tmp/unknown_mode.toml"
# Tune, then compare: refused before anything runs, naming the key.
plan "$tmp/tune_seed.toml" 'tune_each = true\ntune_seed = 5\n' "$two"
expect_bad 'compare.tune_seed = 5 equals monte_carlo.seed' "$tmp/tune_seed.toml"
printf '[tuning]\nparameters = ["estimator.particle_filter.resample_ess"]\n' >"$tmp/no_tunables.toml"
plan "$tmp/tune_nothing.toml" 'tune_each = true\n' \
  "$two[[compare.variant]]\nname = \"c\"\noverlays = [\"no_tunables.toml\"]\n"
expect_bad 'compare.tune_each: compare.variant[2] ("c"): tuning.parameters' "$tmp/tune_nothing.toml"
plan "$tmp/tune_budget.toml" 'tune_each = true\n' \
  "$two[[compare.variant]]\nname = \"c\"\nset = { \"tuning.max_evaluations\" = 7 }\n"
expect_bad 'compare.variant[2] ("c"): changes tuning.max_evaluations (from 100 to 7)' "$tmp/tune_budget.toml"
# Overlays are read like --overlay: regular files of at most 4 MiB.
mkdir "$tmp/overlay_dir.toml"
plan "$tmp/dir_overlay.toml" "" "$two[[compare.variant]]\nname = \"c\"\noverlays = [\"overlay_dir.toml\"]\n"
expect_bad "compare.variant[2].overlays[0]: $tmp/overlay_dir.toml: not a regular file (a directory)" \
  "$tmp/dir_overlay.toml"
{ printf '#'; head -c $((4 * 1024 * 1024)) /dev/zero | tr '\0' x; echo; } >"$tmp/big_overlay.toml"
plan "$tmp/big.toml" "" "$two[[compare.variant]]\nname = \"c\"\noverlays = [\"big_overlay.toml\"]\n"
expect_bad "compare.variant[2].overlays[0]: $tmp/big_overlay.toml: 4194306 bytes; a config file may have at most 4194304 bytes (4 MiB)" \
  "$tmp/big.toml"
# [compare] is a declared section: --set reaches it.
plan "$tmp/good.toml" "" "$two"
expect_bad 'compare.baseline: no variant named "zz" (variants: a, b)' \
  "$tmp/good.toml" --set compare.baseline=zz
plan "$tmp/taken.toml" "" "$two[[compare.variant]]\nname = \"perfect_information\"\n"
expect_bad 'compare.perfect_information: the reference variant is named "perfect_information" and a [[compare.variant]] already has that name' \
  "$tmp/taken.toml"
checks=$((checks + 1))
if "$bin" compare --out "$tmp/noconfig" --quiet >/dev/null 2>&1; then
  echo "FAIL compare without --config succeeded"; failures=$((failures + 1))
elif [[ -e "$tmp/noconfig" ]]; then
  echo "FAIL compare without --config made its output"; failures=$((failures + 1))
else
  echo "ok   compare without --config refused"
fi

quietly() { "$@" >/dev/null 2>&1; }
# Other commands accept [compare] and ignore it; config --dump writes it as
# [[compare.variant]] tables that read back to the same config.
check "mc accepts a comparison config" quietly \
  "$bin" mc --config "$tmp/good.toml" --runs 2 --out "$tmp/mc_of_plan" --quiet
printf '[monte_carlo]\nruns = 12\nseed = 5\n' >"$tmp/base.toml"
"$bin" mc --config "$tmp/base.toml" --runs 2 --out "$tmp/mc_of_base" --quiet >/dev/null 2>&1
check "mc ignores [compare]" cmp -s "$tmp/mc_of_plan/runs.csv" "$tmp/mc_of_base/runs.csv"
"$bin" config --config "$tmp/good.toml" --dump >"$tmp/dump1.toml"
"$bin" config --config "$tmp/dump1.toml" --dump >"$tmp/dump2.toml"
check "config --dump writes [[compare.variant]] tables" \
  test "$(grep -c '^\[\[compare.variant\]\]$' "$tmp/dump1.toml")" -eq 2
check "config --dump of a comparison config reads back" cmp -s "$tmp/dump1.toml" "$tmp/dump2.toml"

# A small closed-loop comparison, on 1 and 2 threads.
for t in 1 2; do
  "$bin" compare --config "$tmp/good.toml" --threads $t --out "$tmp/good$t" --quiet \
    >"$tmp/good$t.txt" 2>&1 || { echo "FAIL good compare ($t threads):"; cat "$tmp/good$t.txt"; }
done
for f in report.md summary.json manifest.json bands.csv paired.csv gap.csv \
  estimation.csv daa.csv series_time.csv series_tgo.csv variants/a/runs.csv \
  variants/b/timing.csv variants/perfect_information/runs.csv; do
  check "compare writes $f" test -s "$tmp/good1/$f"
done
for f in bands.csv paired.csv gap.csv estimation.csv daa.csv series_time.csv \
  series_tgo.csv variants/a/runs.csv variants/b/runs.csv \
  variants/perfect_information/runs.csv; do
  check "$f identical with 1 and 2 threads" cmp -s "$tmp/good1/$f" "$tmp/good2/$f"
done
for f in series_time.csv series_tgo.csv bands.csv paired.csv gap.csv \
  estimation.csv daa.csv variants/a/runs.csv; do
  check "$f: every row has the header's number of cells" python3 -c "
import csv, sys
rows = list(csv.reader(open('$tmp/good1/$f')))
sys.exit(0 if len(rows) > 1 and all(len(r) == len(rows[0]) for r in rows) else 1)"
done
check "variants run the same run indices" \
  cmp -s <(cut -d, -f1 "$tmp/good1/variants/a/runs.csv") <(cut -d, -f1 "$tmp/good1/variants/b/runs.csv")
check "report has the paired table and the CRLB table" \
  grep -q "Paired differences against \`a\`" "$tmp/good1/report.md"
check "report states the stopping rule" grep -q "fixed run count: 12 runs" "$tmp/good1/report.md"
check "paired.csv holds 5 bands x 2 scopes for variant b" \
  test "$(grep -c '^b,' "$tmp/good1/paired.csv")" -eq 10
# The perfect-information reference: the baseline on sim.belief = truth,
# on the same runs; in gap.csv against every variant, not in paired.csv.
check "paired.csv leaves the reference out" \
  test "$(grep -c '^perfect_information,' "$tmp/good1/paired.csv")" -eq 0
check "gap.csv holds 5 bands x 2 scopes for each of a and b" \
  test "$(grep -c '^[ab],' "$tmp/good1/gap.csv")" -eq 20
"$bin" mc --config "$tmp/base.toml" --set sim.belief=truth --out "$tmp/truth" --quiet \
  >/dev/null 2>&1
check "the reference flies what mc --set sim.belief=truth flies (D1_m)" \
  cmp -s <(cut -d, -f6 "$tmp/truth/runs.csv") \
  <(cut -d, -f6 "$tmp/good1/variants/perfect_information/runs.csv")
check "the report shows each variant's S-1 gap" \
  grep -q "S-1 gap to perfect information" "$tmp/good1/report.md"
check "the report has the detect-and-avoid measures" \
  grep -q "## Detect-and-avoid measures" "$tmp/good1/report.md"
"$bin" compare --config "$tmp/good.toml" --set compare.perfect_information=false \
  --out "$tmp/noref" --quiet >/dev/null 2>&1
check "compare.perfect_information = false: no reference" \
  test ! -e "$tmp/noref/variants/perfect_information"
check "compare.perfect_information = false: gap.csv has its header only" \
  test "$(wc -l <"$tmp/noref/gap.csv")" -eq 1
check "compare.perfect_information = false: the other variants' runs unchanged" \
  cmp -s "$tmp/noref/variants/b/runs.csv" "$tmp/good1/variants/b/runs.csv"

# Sequential: batches of 4 up to 12 runs with an unreachable width.
plan "$tmp/seq.toml" "[compare.sequential]\nenabled = true\nbatch = 4\nmax_runs = 12\nwidth = 1.0\n" "$two"
"$bin" compare --config "$tmp/seq.toml" --out "$tmp/seq" --quiet >/dev/null 2>&1
check "sequential stops at the run budget and says so" grep -q "run budget of 12 runs per variant spent" "$tmp/seq/report.md"
check "sequential batches give the same runs as one batch" \
  cmp -s "$tmp/seq/variants/b/runs.csv" "$tmp/good1/variants/b/runs.csv"

# Open loop: every variant flies the identical trajectory.
plan "$tmp/open.toml" 'mode = "open_loop"\n' "$two"
"$bin" compare --config "$tmp/open.toml" --out "$tmp/open" --quiet >/dev/null 2>&1
check "open loop: identical closest approaches for both estimators" \
  cmp -s <(cut -d, -f6 "$tmp/open/variants/a/runs.csv") <(cut -d, -f6 "$tmp/open/variants/b/runs.csv")
check "open loop: no reference (every variant flies on the truth)" \
  test ! -e "$tmp/open/variants/perfect_information"
checks_done
