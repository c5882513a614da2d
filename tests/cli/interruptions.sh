#!/usr/bin/env bash
# Interrupted, killed and failed studies lose nothing and resume:
# SIGINT -> exit 130 and an interrupted summary; SIGTERM -> 143; a killed
# (SIGKILL) `mc` resumed gives a runs.csv byte-identical to an
# uninterrupted one; `reproduce --resume` too; the --out policy refuses
# foreign and unfinished directories; a full disk (a small tmpfs, when this
# user may mount one) leaves no temporaries and no complete-looking set.
set -uo pipefail
avoidlab="$(realpath "$1")"
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/check.sh"
work="$(mktemp -d)"
trap 'umount "$work/tfs" 2>/dev/null; rm -rf "$work"' EXIT
cd "$work"

status_of() { python3 -c "import json,sys;print(json.load(open(sys.argv[1]))['status'])" "$1"; }
no_tmp() { [[ -z "$(find "$1" -name '*.tmp' 2>/dev/null)" ]]; }

# Start a study, signal it once rows have appeared, wait for its exit.
interrupt() {  # interrupt SIGNAL DIR args...
  local sig="$1" dir="$2"; shift 2
  "$avoidlab" "$@" --out "$dir" --quiet >/dev/null 2>"$dir.err" &
  local pid=$!
  for _ in $(seq 1 200); do
    [[ -f "$dir/runs.partial.csv" && $(wc -l <"$dir/runs.partial.csv") -ge 3 ]] && break
    sleep 0.05
  done
  kill "-$sig" "$pid"
  wait "$pid"
}

mc=(mc --runs 120 --seed 7)
"$avoidlab" "${mc[@]}" --out ref --quiet >/dev/null
check "reference study completes" test -f ref/runs.csv

interrupt INT int "${mc[@]}"; rc=$?
check "SIGINT exits 130 (got $rc)" test "$rc" -eq 130
check "SIGINT: summary and manifest marked interrupted" \
  bash -c "[[ \$(python3 -c \"import json;print(json.load(open('int/summary.json'))['status'])\") == interrupted && \
             \$(python3 -c \"import json;print(json.load(open('int/manifest.json'))['status'])\") == interrupted ]]"
check "SIGINT: no runs.csv, whole rows kept" \
  bash -c "[[ ! -e int/runs.csv && \$(tail -c1 int/runs.partial.csv | od -An -c | tr -d ' ') == '\n' ]]"
check "SIGINT: says where the results are and how to resume" grep -q -- "--resume int" int.err
check "SIGINT: no temporaries" no_tmp int
check "an unfinished study is not overwritten without --force" \
  bash -c "! '$avoidlab' ${mc[*]} --out int --quiet >/dev/null 2>&1"
"$avoidlab" "${mc[@]}" --resume int --quiet >/dev/null 2>&1
check "resumed after SIGINT: runs.csv byte-identical" cmp -s ref/runs.csv int/runs.csv

interrupt TERM term "${mc[@]}"; rc=$?
check "SIGTERM exits 143 (got $rc)" test "$rc" -eq 143

interrupt KILL kill "${mc[@]}"
check "SIGKILL leaves a running manifest and a partial file" \
  bash -c "[[ \$(python3 -c \"import json;print(json.load(open('kill/manifest.json'))['status'])\") == running && -s kill/runs.partial.csv ]]"
"$avoidlab" mc --runs 120 --seed 8 --resume kill --quiet >/dev/null 2>kill.err; rc=$?
check "resume with another seed is refused naming the key (exit $rc)" \
  bash -c "[[ $rc -eq 2 ]] && grep -q 'monte_carlo.seed was 7, now 8' kill.err"
"$avoidlab" "${mc[@]}" --threads 1 --resume kill --quiet >/dev/null 2>&1; rc=$?
check "resumed after SIGKILL (1 thread): exit 0" test "$rc" -eq 0
check "resumed after SIGKILL: runs.csv byte-identical" cmp -s ref/runs.csv kill/runs.csv
check "resumed: manifest complete, no partial file" \
  bash -c "[[ \$(python3 -c \"import json;print(json.load(open('kill/manifest.json'))['status'])\") == complete && ! -e kill/runs.partial.csv ]]"

# reproduce: killed in a study, resumed: same tables.
rep=(reproduce --runs 40 --tables 2)
"$avoidlab" "${rep[@]}" --out rref --quiet >/dev/null 2>&1
"$avoidlab" "${rep[@]}" --out rkill --quiet >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 400); do
  [[ -n "$(ls rkill/*/runs.csv 2>/dev/null)" ]] && break
  sleep 0.05
done
kill -KILL "$pid"; wait "$pid"
"$avoidlab" "${rep[@]}" --resume rkill --quiet >/dev/null 2>&1; rc=$?
check "reproduce --resume after SIGKILL: exit 0 (got $rc)" test "$rc" -eq 0
same_studies=1
for d in rref/*/; do
  s="$(basename "$d")"
  cmp -s "rref/$s/runs.csv" "rkill/$s/runs.csv" || same_studies=0
done
check "reproduce --resume: every study's runs.csv byte-identical" test "$same_studies" -eq 1

# The --out policy.
mkdir foreign && echo notes >foreign/notes.txt
"$avoidlab" mc --runs 3 --out foreign --quiet >/dev/null 2>foreign.err; rc=$?
check "a foreign non-empty --out is refused (exit 2)" \
  bash -c "[[ $rc -eq 2 ]] && grep -q -- '--force' foreign.err && [[ ! -e foreign/runs.csv ]]"
"$avoidlab" mc --runs 3 --out foreign --force --quiet >/dev/null 2>&1
check "--force writes there and keeps the other files" \
  bash -c "[[ -f foreign/runs.csv && -f foreign/notes.txt ]]"
"$avoidlab" run --out ref --quiet >/dev/null 2>&1; rc=$?
check "another command's output is refused (exit $rc)" test "$rc" -eq 2
"$avoidlab" run --out onerun --quiet >/dev/null 2>&1
"$avoidlab" run --out onerun --run-index 2 --quiet >/dev/null 2>&1
check "a finished output of the same command is replaced" \
  bash -c "grep -q '\"run_index\": 2' onerun/summary.json"

# A full disk: a 48 kB tmpfs fills during the study.
mkdir tfs
if mount -t tmpfs -o size=48k tmpfs tfs 2>/dev/null; then
  "$avoidlab" mc --runs 400 --out tfs/d --quiet >/dev/null 2>disk.err; rc=$?
  check "full disk: exit 1 with the reason (got $rc)" \
    bash -c "[[ $rc -eq 1 ]] && grep -q 'No space left' disk.err"
  check "full disk: no temporaries" no_tmp tfs/d
  check "full disk: no complete-looking set" \
    bash -c "[[ ! -e tfs/d/runs.csv && ! -e tfs/d/summary.json ]]"
  check "full disk: the partial file ends with a whole row" \
    bash -c "[[ ! -s tfs/d/runs.partial.csv || \$(tail -c1 tfs/d/runs.partial.csv | od -An -c | tr -d ' ') == '\n' ]]"
  umount tfs
else
  echo "skip full-disk checks: this user cannot mount a tmpfs"
fi

checks_done
