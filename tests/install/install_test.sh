#!/usr/bin/env bash
# The installed package from a user's side (docs/development.md,
# Installing): install the build into a temporary prefix, move the prefix,
# check the installed headers, build examples/custom_estimator from a copy
# outside the source tree against the moved prefix, run its conformance
# tests, and fly its plug-in through mc, compare, tune, reproduce, replay
# (and MPI when built in) with the example's own command-line tool; bad
# input exits 2 naming the key or the name.
#   tests/install/install_test.sh SOURCE_DIR BUILD_DIR [MPIEXEC]
set -uo pipefail
source "$(dirname "$0")/../cli/check.sh"
src="$1"; build="$2"; mpiexec="${3:-}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
export AVOIDLAB_DATA_DIR=  # the layout must be found without it

cmake --install "$build" --prefix "$tmp/stage" >"$tmp/install.log" 2>&1
check "cmake --install into a prefix" test $? -eq 0
mv "$tmp/stage" "$tmp/moved"
P="$tmp/moved"

# The public surface: exactly the listed headers, each compiling on its own.
python3 "$src/scripts/public_headers.py" >"$tmp/expected"
(cd "$P/include/avoidlab" && find . -name '*.h' | sed 's|^\./||' | sort) >"$tmp/installed"
check "installed headers = scripts/public_headers.py" diff "$tmp/expected" "$tmp/installed"
check "cmake/public_headers.cmake = scripts/public_headers.py" \
  diff "$tmp/expected" <(sed -n 's/^  \(.*\.h\)$/\1/p' "$src/cmake/public_headers.cmake")
sundials_include="$(ls -d "$P"/lib*/avoidlab/sundials-*/include 2>/dev/null | head -1)"
header_errors=0
while read -r h; do
  echo "#include <avoidlab/$h>" >"$tmp/one.cc"
  if ! c++ -std=c++20 -fsyntax-only -Wall -Wextra -Wpedantic -Werror \
      -I"$P/include" -isystem /usr/include/eigen3 \
      ${sundials_include:+-isystem "$sundials_include"} "$tmp/one.cc" 2>"$tmp/one.err"; then
    echo "  $h:"; head -5 "$tmp/one.err"; header_errors=$((header_errors + 1))
  fi
done <"$tmp/expected"
check "every installed header compiles alone" test $header_errors -eq 0
check "no source path in the installed package files" \
  bash -c "! grep -rl '$src' '$P/lib/cmake/avoidlab'"

# The installed program after the move: version, estimators, its scripts.
check "installed avoidlab --version names the estimators" \
  bash -c "'$P/bin/avoidlab' --version | grep -q 'estimators: spherical_ekf'"
"$P/bin/avoidlab" run --plots --quiet --out "$tmp/run" >"$tmp/run.log" 2>&1
check "installed avoidlab run --plots finds its plot scripts" \
  bash -c "! grep -q 'not found' '$tmp/run.log' && test -f '$tmp/run/trace.csv'"

# The Python package from the moved prefix (when it was built).
if [[ -d "$P/lib/python3/dist-packages/avoidlab" ]]; then
  check "import avoidlab from the moved prefix and fly 4 runs" \
    env PYTHONPATH="$P/lib/python3/dist-packages" /usr/bin/python3 -c \
    "import avoidlab; r = avoidlab.monte_carlo(runs=4, threads=2); assert r.summary['runs'] == 4, r"
fi

# The example, copied out of the tree and built against the moved prefix.
cp -r "$src/examples/custom_estimator" "$tmp/example"
cmake -S "$tmp/example" -B "$tmp/example-build" -G Ninja \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$P" \
  -DCMAKE_CXX_FLAGS="-Werror" >"$tmp/configure.log" 2>&1
check "the example configures against the moved prefix" test $? -eq 0 ||
  tail -20 "$tmp/configure.log"
cmake --build "$tmp/example-build" >"$tmp/build.log" 2>&1
check "the example builds (-Werror)" test $? -eq 0 || tail -30 "$tmp/build.log"
ctest --test-dir "$tmp/example-build" --output-on-failure >"$tmp/ctest.log" 2>&1
check "the conformance suite passes on the plug-in" test $? -eq 0 ||
  tail -30 "$tmp/ctest.log"
grep -E "tests passed" "$tmp/ctest.log"
T="$tmp/example-build/avoidlab-pl"

# The tool finds the package's plot scripts with no code of its own
# ($AVOIDLAB_DATA_DIR is empty, the tool has no ../share/avoidlab).
"$T" run --estimator pseudo_linear --plots --quiet --out "$tmp/plrun" >"$tmp/plrun.log" 2>&1
check "the plug-in's tool: run --plots finds the package's plot scripts" \
  bash -c "! grep -q 'not found' '$tmp/plrun.log' && test -f '$tmp/plrun/trace.csv'" ||
  cat "$tmp/plrun.log"
check "the tool lists the plug-in" \
  bash -c "'$T' estimators | grep -q '^pseudo_linear$'"
check "config --keys has its section" \
  bash -c "'$T' config --keys | grep -q 'estimator.pseudo_linear.prior_weight'"
"$T" mc --estimator pseudo_linear --runs 24 --threads 2 --quiet --out "$tmp/mc" >"$tmp/mc.log" 2>&1
check "mc with the plug-in" test $? -eq 0
check "mc: 24 runs in runs.csv" test "$(($(wc -l <"$tmp/mc/runs.csv") - 1))" -eq 24
check "mc: the manifest names the plug-in" \
  python3 -c "import json,sys; m=json.load(open('$tmp/mc/manifest.json')); s=json.dumps(m); sys.exit(0 if '\"pseudo_linear\"' in s and m['config']['estimator']['obstacles']=='pseudo_linear' else 1)"

"$T" compare --config "$tmp/example/compare.toml" --runs 24 --threads 2 --quiet \
  --out "$tmp/compare" >"$tmp/compare.log" 2>&1
check "compare: the plug-in against spherical_ekf" test $? -eq 0
check "compare: both variants' runs and the paired tests" \
  bash -c "test -f '$tmp/compare/variants/pseudo_linear/runs.csv' && test -f '$tmp/compare/variants/spherical_ekf/runs.csv' && grep -q '^pseudo_linear,' '$tmp/compare/paired.csv'"

cat >"$tmp/tune.toml" <<TOML
[estimator]
obstacles = "pseudo_linear"
destination = "pseudo_linear"
[monte_carlo]
runs = 16
seed = 2026
[tuning]
parameters = ["estimator.pseudo_linear.prior_weight"]
max_evaluations = 3
validation_runs = 16
TOML
"$T" tune --config "$tmp/tune.toml" --list >"$tmp/list.log" 2>&1
check "tune --list shows the plug-in's tunable" \
  grep -q "estimator.pseudo_linear.prior_weight" "$tmp/list.log"
"$T" tune --config "$tmp/tune.toml" --threads 2 --quiet --out "$tmp/tune" >"$tmp/tune.log" 2>&1
check "tune: 3 evaluations of the plug-in's tunable" test $? -eq 0 || tail -20 "$tmp/tune.log"
check "tune: 3 search evaluations of prior_weight, the best in tuned.toml" \
  python3 - "$tmp/tune" <<'PY'
import json, pathlib, sys
d = pathlib.Path(sys.argv[1])
rows = [json.loads(l) for l in (d / "journal.jsonl").read_text().splitlines()]
search = [r for r in rows if r.get("type") == "evaluation" and r.get("phase") == "search"]
best = min(search, key=lambda r: r["objective"])
tuned = (d / "tuned.toml").read_text()
sys.exit(0 if len(search) == 3 and all(len(r["physical"]) == 1 for r in search)
         and "[estimator.pseudo_linear]" in tuned
         and f"prior_weight = {best['physical'][0]!r}" in tuned else 1)
PY

"$T" reproduce --tables 2 --estimator pseudo_linear --runs 8 --threads 2 --quiet \
  --out "$tmp/reproduce" >"$tmp/reproduce.log" 2>&1
check "reproduce --estimator pseudo_linear" test $? -eq 0
"$T" run --estimator pseudo_linear --quiet --record-log "$tmp/flight.csv" \
  --out "$tmp/one" >"$tmp/one.log" 2>&1
"$T" replay "$tmp/flight.csv" --estimator pseudo_linear --quiet \
  --out "$tmp/replay" >"$tmp/replay.log" 2>&1
check "replay of a recorded flight with the plug-in" test $? -eq 0
if [[ -n "$mpiexec" ]]; then
  "$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$T" mc --estimator pseudo_linear \
    --runs 24 --threads 1 --quiet --out "$tmp/mpi" >"$tmp/mpi.log" 2>&1
  check "mpirun -np 2: mc with the plug-in" test $? -eq 0
  check "mpirun -np 2: runs.csv byte-identical to one process" \
    cmp "$tmp/mc/runs.csv" "$tmp/mpi/runs.csv"
fi

# Bad input: exit status 2, the key or the name, nothing written.
expect_bad() {  # expect_bad "what" "expected text" command...
  local what="$1" text="$2"; shift 2
  local out
  out="$("$@" 2>&1)"; local rc=$?
  check "$what: exit 2" test $rc -eq 2
  check "$what: names '$text'" grep -qF -- "$text" <<<"$out" || echo "  got: $out"
}
expect_bad "the tool's messages carry its own name" "avoidlab-pl: error: --set estimator.q_range=1e400" \
  "$T" mc --set estimator.q_range=1e400 --runs 2 --out "$tmp/bad0"
expect_bad "unknown estimator" "pseudo_linearx" \
  "$T" mc --estimator pseudo_linearx --runs 2 --out "$tmp/bad1"
expect_bad "unknown estimator lists the plug-in" "pseudo_linear" \
  "$T" mc --set estimator.obstacles=nope --runs 2 --out "$tmp/bad2"
expect_bad "plug-in option out of range" "estimator.pseudo_linear.prior_weight" \
  "$T" mc --set estimator.pseudo_linear.prior_weight=-1 --runs 2 --out "$tmp/bad3"
check "bad input wrote nothing" bash -c "! ls '$tmp'/bad* >/dev/null 2>&1"
cmake -S "$src/tests/install/collision" -B "$tmp/collision" -G Ninja \
  -DCMAKE_PREFIX_PATH="$P" >"$tmp/collision.log" 2>&1 &&
  cmake --build "$tmp/collision" >>"$tmp/collision.log" 2>&1
check "the collision program builds" test $? -eq 0 || tail -20 "$tmp/collision.log"
expect_bad "a second cartesian_ekf" "cartesian_ekf is registered twice" \
  env AVOIDLAB_COLLISION=name "$tmp/collision/collision" estimators
expect_bad "a section named q_range" "estimator.q_range" \
  env AVOIDLAB_COLLISION=section "$tmp/collision/collision" estimators

# The Debian packages of the same install.
cpack -G DEB -B "$tmp/deb" --config "$build/CPackConfig.cmake" >"$tmp/cpack.log" 2>&1
check "cpack -G DEB makes avoidlab and avoidlab-dev" \
  bash -c "ls '$tmp'/deb/avoidlab_*_amd64.deb '$tmp'/deb/avoidlab-dev_*_amd64.deb >/dev/null"
runtime_deb="$(ls "$tmp"/deb/avoidlab_*_amd64.deb | head -1)"
dev_deb="$(ls "$tmp"/deb/avoidlab-dev_*_amd64.deb | head -1)"
dpkg-deb -c "$runtime_deb" >"$tmp/runtime.list"; dpkg-deb -f "$runtime_deb" Depends >"$tmp/runtime.depends"
dpkg-deb -c "$dev_deb" >"$tmp/dev.list"; dpkg-deb -f "$dev_deb" Depends >"$tmp/dev.depends"
check "avoidlab.deb: the summary is one line of one sentence" \
  bash -c "dpkg-deb -f '$runtime_deb' Description | head -1 | grep -qx 'Estimators and collision-cone guidance for vision-based UAV collision avoidance'"
check "avoidlab.deb holds /usr/bin/avoidlab and the plot scripts" \
  bash -c "grep -q ' ./usr/bin/avoidlab\$' '$tmp/runtime.list' && grep -q ' ./usr/share/avoidlab/plots/make_all.py\$' '$tmp/runtime.list'"
check "avoidlab.deb depends on the run-time libraries" \
  bash -c "grep -q libgoogle-glog '$tmp/runtime.depends' && grep -q libnlopt0 '$tmp/runtime.depends'"
check "avoidlab-dev.deb holds the CMake package and depends on the -dev packages" \
  bash -c "grep -q 'cmake/avoidlab/avoidlabConfig.cmake\$' '$tmp/dev.list' && grep -q libceres-dev '$tmp/dev.depends'"

checks_done
