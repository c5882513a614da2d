#!/usr/bin/env bash
# Every plot script of experiments/plots on synthetic inputs (make_synthetic.py):
# each writes a non-empty PNG; make_all.py in both modes; make_all.py makes
# nothing and exits 0 without matplotlib, and fails clearly on a missing input.
#   tests/plots/plots.sh AVOIDLAB [OUT_DIR]   (default: a temporary directory,
#   removed); AVOIDLAB is the binary whose runs.csv columns the inputs use.
set -eu
here="$(cd "$(dirname "$0")" && pwd)"
plots="$here/../../experiments/plots"
py=/usr/bin/python3
if ! [ -x "$py" ] || ! "$py" -c "import matplotlib, numpy" 2>/dev/null; then
  echo "skip: python3-matplotlib not installed"
  exit 0
fi
bin="$1"
shift
if [ $# -ge 1 ]; then
  out="$1"
  mkdir -p "$out"
else
  out="$(mktemp -d)"
  trap 'rm -rf "$out"' EXIT
fi
# shellcheck source=../cli/check.sh
source "$here/../cli/check.sh"
run() {  # run LOG command...: quiet unless it fails
  local log="$1"; shift
  if "$@" >"$log" 2>&1; then return 0; else cat "$log"; return 1; fi
}

"$py" "$here/make_synthetic.py" "$out/data" --avoidlab "$bin" >/dev/null
trace="$out/data/run/trace.csv"
compare="$out/data/compare"
png="$out/png"
mkdir -p "$png"

check "trajectory3d.py" run "$out/log" "$plots/trajectory3d.py" "$trace" -o "$png/trajectory3d.png"
check "trajectory3d.py --equal-aspect" \
  run "$out/log" "$plots/trajectory3d.py" "$trace" --equal-aspect --safety-radius 25 -o "$png/trajectory3d_equal.png"
check "accelerations.py" run "$out/log" "$plots/accelerations.py" "$trace" --limit 20 -o "$png/accelerations.png"
check "sigma_bounds.py ob1" run "$out/log" "$plots/sigma_bounds.py" "$trace" -o "$png/sigma_ob1.png"
check "sigma_bounds.py destination --log" \
  run "$out/log" "$plots/sigma_bounds.py" "$trace" --object destination --log -o "$png/sigma_dest_log.png"
check "sigma_bounds.py --phase closed_loop --components" \
  run "$out/log" "$plots/sigma_bounds.py" "$trace" --phase closed_loop \
  --components "range [m],azimuth [rad],elevation [rad]" -o "$png/sigma_closed.png"
check "consistency.py (time)" run "$out/log" "$plots/consistency.py" "$compare" -o "$png/consistency_t.png"
check "consistency.py --x tgo destination" \
  run "$out/log" "$plots/consistency.py" "$compare" --x tgo --object destination -o "$png/consistency_tgo_dest.png"
check "consistency.py on series_tgo.csv, one variant, linear" \
  run "$out/log" "$plots/consistency.py" "$compare/series_tgo.csv" --variants cartesian_ekf --yscale linear \
  -o "$png/consistency_file.png"
check "rmse_crlb.py" run "$out/log" "$plots/rmse_crlb.py" "$compare" -o "$png/rmse_crlb.png"
check "rmse_crlb.py destination --min-runs 10" \
  run "$out/log" "$plots/rmse_crlb.py" "$compare/series_tgo.csv" --object destination --min-runs 10 \
  -o "$png/rmse_crlb_dest.png"
check "range_bias.py" run "$out/log" "$plots/range_bias.py" "$compare" -o "$png/range_bias.png"
check "range_bias.py destination --symlog" \
  run "$out/log" "$plots/range_bias.py" "$compare/series_tgo.csv" --object destination --symlog \
  -o "$png/range_bias_dest.png"
check "band_bars.py" run "$out/log" "$plots/band_bars.py" "$compare/bands.csv" -o "$png/band_bars.png"
grep -v ',all,' "$compare/bands.csv" >"$out/bands_obstacle1.csv"
check "band_bars.py falls back to obstacle1 without scope all" \
  run "$out/log" "$plots/band_bars.py" "$out/bands_obstacle1.csv" -o "$png/band_bars_ob1.png"
check "closest_approach.py" \
  run "$out/log" "$plots/closest_approach.py" "$compare"/variants/*/runs.csv -o "$png/closest_approach.png"
for f in trajectory3d trajectory3d_equal accelerations sigma_ob1 sigma_dest_log sigma_closed consistency_t \
         consistency_tgo_dest consistency_file rmse_crlb rmse_crlb_dest range_bias range_bias_dest band_bars \
         band_bars_ob1 closest_approach; do
  check "$f.png exists and is not empty" test -s "$png/$f.png"
done

# The tuning plots on a small raced study's journal.
run "$out/log" "$bin" tune --runs 8 --seed 3 --threads 2 --quiet --out "$out/tune" \
  --set estimator.propagator=rk4 --set tuning.max_evaluations=8 \
  --set tuning.validation_runs=8 --set tuning.validation_seed=4 \
  --set 'tuning.stages=[4, 8]' --set tuning.race_alpha=0.45
journal="$out/tune/journal.jsonl"
check "convergence.py" run "$out/log" "$plots/convergence.py" "$journal" -o "$png/convergence.png"
check "pareto.py" run "$out/log" "$plots/pareto.py" "$journal" -o "$png/pareto.png"
check "pareto.py --x s1 --y cpu_us_per_track_step" \
  run "$out/log" "$plots/pareto.py" "$journal" --x s1 --y cpu_us_per_track_step -o "$png/pareto_cost.png"
for f in convergence pareto pareto_cost; do
  check "$f.png exists and is not empty" test -s "$png/$f.png"
done
if "$plots/pareto.py" "$journal" --x speed -o "$out/x.png" >"$out/log" 2>&1; then rc=0; else rc=$?; fi
check "pareto.py: an unknown criterion is an error naming the criteria" \
  test "$rc" -ne 0 -a ! -e "$out/x.png" -a -n "$(grep 'not a criterion; use one of failure_rate' "$out/log")"

# The same study with a transfer scenario: the search is the same, so the
# paired test of the two tuned points on the same validation runs is 0.
printf '[scenario]\nobstacles = 2\n' >"$out/two_obstacles.toml"
run "$out/log" "$bin" tune --runs 8 --seed 3 --threads 2 --quiet --out "$out/tune_transfer" \
  --set estimator.propagator=rk4 --set tuning.max_evaluations=8 \
  --set tuning.validation_runs=8 --set tuning.validation_seed=4 \
  --set 'tuning.stages=[4, 8]' --set tuning.race_alpha=0.45 \
  --set "tuning.transfer=[\"$out/two_obstacles.toml\"]"
check "paired_tuning_validation.py: a transfer scenario leaves the search alone" \
  run "$out/paired" "$py" "$here/../../experiments/tables/paired_tuning_validation.py" \
  "$out/tune" "$out/tune_transfer" --scenario-b config
check "paired_tuning_validation.py: the difference is 0" grep -q "mean +0, standard error 0" "$out/paired"

check "make_all.py compare DIR" run "$out/log" "$plots/make_all.py" "$compare"
for f in band_bars consistency_time_obstacle1 consistency_tgo_obstacle1 consistency_time_destination \
         consistency_tgo_destination rmse_crlb_obstacle1 rmse_crlb_destination range_bias_obstacle1 \
         range_bias_destination closest_approach_spherical_ekf; do
  check "make_all.py wrote plots/$f.png" test -s "$compare/plots/$f.png"
done
check "make_all.py --trace" run "$out/log" "$plots/make_all.py" --trace "$trace"
for f in trajectory3d accelerations sigma_bounds_ob1 sigma_bounds_dest; do
  check "make_all.py wrote $f.png next to the trace" test -s "$out/data/run/$f.png"
done

# Errors: a missing input is a non-zero exit with its name; a script's bad
# option is a clear message.
if "$plots/make_all.py" "$out/nowhere" >"$out/log" 2>&1; then rc=0; else rc=$?; fi
check "make_all.py: missing compare dir exits non-zero" test "$rc" -ne 0
check "make_all.py: and names it" grep -q "nowhere" "$out/log"
if "$plots/make_all.py" --trace "$out/nowhere.csv" >"$out/log" 2>&1; then rc=0; else rc=$?; fi
check "make_all.py: missing trace exits non-zero" test "$rc" -ne 0
if "$plots/sigma_bounds.py" "$trace" --object ob7 -o "$out/x.png" >"$out/log" 2>&1; then rc=0; else rc=$?; fi
check "sigma_bounds.py: unknown object is an error naming the objects" \
  test "$rc" -ne 0 -a ! -e "$out/x.png" -a -n "$(grep 'there are: ob1, dest' "$out/log")"

# Without matplotlib (a stand-in package that fails to import): one line, no
# plots, exit 0.
mkdir -p "$out/nompl/matplotlib" "$out/empty_compare"
echo 'raise ImportError("no matplotlib here", name="matplotlib")' >"$out/nompl/matplotlib/__init__.py"
cp "$compare"/*.csv "$out/empty_compare/"
if PYTHONPATH="$out/nompl" "$plots/make_all.py" "$out/empty_compare" >"$out/log" 2>&1; then rc=0; else rc=$?; fi
check "make_all.py without matplotlib exits 0" test "$rc" -eq 0
check "make_all.py without matplotlib prints one line" test "$(wc -l <"$out/log")" -eq 1
check "make_all.py without matplotlib makes nothing" test ! -e "$out/empty_compare/plots"

if [ $# -ge 1 ]; then echo "plots in $png, $compare/plots and $out/data/run"; fi
checks_done
