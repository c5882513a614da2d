#!/usr/bin/env bash
# benchmarks/perf_report.py on the suite's own JSON (one iteration per
# benchmark, AVOIDLAB_BENCHMARK_SMOKE): the Markdown names every propagator
# setting and estimator step, the plot is drawn, --update-readme replaces
# only the marked section, and bad input exits 2. Never a speed check.
#   tests/cli/perf_report.sh BENCHMARK_BINARY PYTHON
set -uo pipefail
bench="$1"
python="${2:-python3}"
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/check.sh"
script="$here/../../benchmarks/perf_report.py"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

AVOIDLAB_BENCHMARK_SMOKE=1 "$bench" --benchmark_out="$tmp/b.json" \
  --benchmark_out_format=json >/dev/null 2>&1
check "the smoke run wrote JSON" test -s "$tmp/b.json"
"$python" "$script" --json "$tmp/b.json" --out "$tmp/out" 2>"$tmp/err"
check "the report exits 0" test $? -eq 0
md="$tmp/out/performance.md"
check "propagator rows" grep -q '^| cvode/default | ' "$md"
check "the rk4 transition row" grep -q '^| rk4/transition/substeps:1 | ' "$md"
check "estimator step rows" grep -q '^| SphericalUkfStep / sigma_rk4 | ' "$md"
check "Monte Carlo throughput" grep -q 'runs/s' "$md"
if "$python" -c 'import matplotlib' 2>/dev/null; then
  check "the cost-accuracy plot" test -s "$tmp/out/cost_accuracy.png"
fi
printf 'before\n<!-- perf-report:start -->\nold\n<!-- perf-report:end -->\nafter\n' >"$tmp/R.md"
"$python" "$script" --json "$tmp/b.json" --out "$tmp/out2" --update-readme "$tmp/R.md" 2>/dev/null
check "--update-readme keeps the text around the markers" \
  bash -c "head -1 '$tmp/R.md' | grep -qx before && tail -1 '$tmp/R.md' | grep -qx after"
check "--update-readme replaces the section" bash -c "! grep -qx old '$tmp/R.md' && grep -q 'cvode/default' '$tmp/R.md'"
echo '{"no": 1}' >"$tmp/bad.json"
"$python" "$script" --json "$tmp/bad.json" --out "$tmp/out3" 2>"$tmp/err3"
check "a file without benchmarks exits 2" test $? -eq 2
check "and says why" grep -q "no 'benchmarks' array" "$tmp/err3"
checks_done
