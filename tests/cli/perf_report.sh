#!/usr/bin/env bash
# benchmarks/perf_report.py on the suite's own JSON (one iteration per
# benchmark, AVOIDLAB_BENCHMARK_SMOKE): the Markdown names every propagator
# setting and estimator step, the plot is drawn, --update-doc (and its old
# name --update-readme) replaces only the marked section of a document such
# as docs/performance.md, and bad input exits 2. Never a speed check.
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
for flag in --update-doc --update-readme; do
  printf 'before\n<!-- perf-report:start -->\nold\n<!-- perf-report:end -->\nafter\n' >"$tmp/P.md"
  "$python" "$script" --json "$tmp/b.json" --out "$tmp/out2" "$flag" "$tmp/P.md" 2>/dev/null
  check "$flag keeps the text around the markers" \
    bash -c "head -1 '$tmp/P.md' | grep -qx before && tail -1 '$tmp/P.md' | grep -qx after"
  check "$flag replaces the section" bash -c "! grep -qx old '$tmp/P.md' && grep -q 'cvode/default' '$tmp/P.md'"
done
printf 'no markers\n' >"$tmp/N.md"
"$python" "$script" --json "$tmp/b.json" --out "$tmp/out4" --update-doc "$tmp/N.md" 2>"$tmp/err4"
check "a document without the markers exits 2" test $? -eq 2
check "and is left as it was" grep -qx 'no markers' "$tmp/N.md"
check "docs/performance.md has the markers" \
  bash -c "grep -qx '<!-- perf-report:start -->' '$here/../../docs/performance.md' && grep -qx '<!-- perf-report:end -->' '$here/../../docs/performance.md'"
echo '{"no": 1}' >"$tmp/bad.json"
"$python" "$script" --json "$tmp/bad.json" --out "$tmp/out3" 2>"$tmp/err3"
check "a file without benchmarks exits 2" test $? -eq 2
check "and says why" grep -q "no 'benchmarks' array" "$tmp/err3"
checks_done
