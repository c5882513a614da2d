#!/usr/bin/env bash
# `avoidlab` under mpirun (docs/mpi.md): mc, reproduce and compare write a
# byte-identical runs.csv (and per-step aggregates) to one process, for 2
# ranks x 1 thread, 2 ranks x 2 threads and 3 ranks (oversubscribed); a
# small tune gives the same journal (up to the timings) and tuned.toml; a
# config error is printed once, by rank 0, every rank exits 2 and nothing
# is written; only rank 0 records the study in the database; a stop
# reaches every rank, and --resume under MPI completes
# the study; a killed rank ends the job and the tuning journal resumes. Skipped (77) when avoidlab was built without MPI.
#   tests/cli/mpi.sh AVOIDLAB MPIEXEC
set -u
bin="$1"
mpiexec="${2:-}"
if [[ -z "$mpiexec" ]]; then
  echo "SKIP: avoidlab was built without MPI (AVOIDLAB_MPI=OFF, or MPI not found: install libopenmpi-dev openmpi-bin)"
  exit 77
fi
tmp="$(mktemp -d)"
trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT
# shellcheck source=check.sh
source "$(dirname "$0")/check.sh"
launch=("$mpiexec" --oversubscribe)
[[ $(id -u) -eq 0 ]] && launch+=(--allow-run-as-root)
mpi() {  # mpi NP avoidlab-args...
  local np="$1"; shift
  "${launch[@]}" -np "$np" "$bin" "$@"
}
same() {  # same DESCRIPTION FILE-A FILE-B: both exist and are identical
  check "$1" bash -c '[[ -s "$0" ]] && cmp -s "$0" "$1"' "$2" "$3"
}

# mc: one process against 2x1, 2x2 and 3x1, with a two-obstacle config and
# the track metrics (their per-step series go across ranks too).
mc=(mc --runs 40 --seed 7 --set scenario.obstacles=2 --quiet)
"$bin" "${mc[@]}" --threads 2 --out "$tmp/one" >/dev/null
mpi 2 "${mc[@]}" --threads 1 --out "$tmp/np2" >"$tmp/np2.stdout" 2>"$tmp/np2.stderr"
check "mpirun -np 2 mc exits 0" test $? -eq 0
mpi 2 "${mc[@]}" --threads 2 --out "$tmp/np2t2" >/dev/null 2>&1
mpi 3 "${mc[@]}" --threads 1 --out "$tmp/np3" >/dev/null 2>&1
# Only rank 0 records the study: one study in the database, complete, with
# the runs of every rank.
mpi 3 "${mc[@]}" --threads 1 --out "$tmp/np3db" --db "$tmp/np3.sqlite" >/dev/null 2>&1
"$bin" studies --db "$tmp/np3.sqlite" >"$tmp/np3.studies"
check "mpirun -np 3 records one study" test "$(grep -c ' mc ' "$tmp/np3.studies")" -eq 1
check "the study is complete" grep -q ' complete ' "$tmp/np3.studies"
"$bin" studies table 1 runs --db "$tmp/np3.sqlite" >"$tmp/np3.runs.csv"
same "its stored runs equal runs.csv" "$tmp/np3db/runs.csv" "$tmp/np3.runs.csv"
for d in np2 np2t2 np3; do
  same "mc runs.csv: $d identical to one process" "$tmp/one/runs.csv" "$tmp/$d/runs.csv"
done
check "mc prints its table once" test "$(grep -c 'S-1' "$tmp/np2.stdout")" -eq \
  "$("$bin" "${mc[@]}" --threads 1 --out "$tmp/again" | grep -c 'S-1')"
check "the manifest records 2 ranks" grep -q '"ranks": 2' "$tmp/np2/manifest.json"
mcm=(mc --runs 24 --seed 3 --set metrics.enabled=true --quiet)
"$bin" "${mcm[@]}" --threads 1 --out "$tmp/m1" >/dev/null
mpi 2 "${mcm[@]}" --threads 1 --out "$tmp/m2" >/dev/null 2>&1
for f in runs.csv series_time.csv series_tgo.csv; do
  same "mc with metrics: $f identical on 2 ranks" "$tmp/m1/$f" "$tmp/m2/$f"
done
# The particle filter's vectorised update and its own draws on 2 ranks.
mcp=(mc --runs 12 --seed 5 --estimator particle_filter
     --set estimator.particle_filter.particles=1001 --quiet)
"$bin" "${mcp[@]}" --threads 1 --out "$tmp/p1" >/dev/null
mpi 2 "${mcp[@]}" --threads 1 --out "$tmp/p2" >/dev/null 2>&1
same "mc with the particle filter: runs.csv identical on 2 ranks" "$tmp/p1/runs.csv" "$tmp/p2/runs.csv"

# reproduce, Table 2 (DGG and NGG).
rep=(reproduce --tables 2 --runs 30 --quiet)
"$bin" "${rep[@]}" --threads 1 --out "$tmp/r1" >"$tmp/r1.txt"
mpi 2 "${rep[@]}" --threads 1 --out "$tmp/r2" >"$tmp/r2.txt" 2>/dev/null
for s in table2_dgg table2_ngg; do
  same "reproduce $s/runs.csv identical on 2 ranks" "$tmp/r1/$s/runs.csv" "$tmp/r2/$s/runs.csv"
done
# The same tables and counts; the wall times and the output path differ.
untimed() { grep -v -e 'wall' -e '^Wrote' "$1"; }
check "reproduce prints the same tables" cmp -s <(untimed "$tmp/r1.txt") <(untimed "$tmp/r2.txt")
check "reproduce names the ranks" grep -q "on 2 ranks x 1 threads" "$tmp/r2.txt"

# compare: two variants (the bound prior goes across too).
printf '[monte_carlo]\nruns = 20\nseed = 5\n\n[compare]\nbaseline = "a"\n\n[[compare.variant]]\nname = "a"\n\n[[compare.variant]]\nname = "b"\nset = { "estimator.obstacles" = "cartesian_ekf" }\n' >"$tmp/plan.toml"
"$bin" compare --config "$tmp/plan.toml" --threads 1 --out "$tmp/c1" --quiet >/dev/null
mpi 2 compare --config "$tmp/plan.toml" --threads 1 --out "$tmp/c2" --quiet >/dev/null 2>&1
mpi 3 compare --config "$tmp/plan.toml" --threads 1 --out "$tmp/c3" --quiet >/dev/null 2>&1
for d in c2 c3; do
  for f in variants/a/runs.csv variants/b/runs.csv bands.csv paired.csv \
           estimation.csv series_time.csv; do
    same "compare $f identical on ${d#c} ranks" "$tmp/c1/$f" "$tmp/$d/$f"
  done
done

# tune: the same journal (up to the measured timings) and tuned.toml.
small=(tune --runs 16 --seed 3 --set estimator.propagator=rk4
       --set tuning.max_evaluations=12 --set tuning.validation_runs=16
       --set tuning.validation_seed=4 --threads 1 --quiet)
strip_timing() { sed -E 's/"timing":\{[^}]*\}//' "$1"; }
"$bin" "${small[@]}" --out "$tmp/t1" >/dev/null 2>&1
mpi 2 "${small[@]}" --out "$tmp/t2" >/dev/null 2>"$tmp/t2.stderr"
check "mpirun -np 2 tune exits 0" test $? -eq 0
same "tune tuned.toml identical on 2 ranks" "$tmp/t1/tuned.toml" "$tmp/t2/tuned.toml"
check "tune journal identical on 2 ranks (up to the timings)" \
  cmp -s <(strip_timing "$tmp/t1/journal.jsonl") <(strip_timing "$tmp/t2/journal.jsonl")
check "the journal has 12 evaluations" test "$(grep -c '"objective"' "$tmp/t2/journal.jsonl")" -ge 12
same "tune validation runs.csv identical on 2 ranks" \
  "$tmp/t1/validation/tuned/runs.csv" "$tmp/t2/validation/tuned/runs.csv"

# A rank that dies (SIGKILL) ends the job, named by mpirun; the journal
# rank 0 wrote so far resumes (here under MPI) to the same journal and
# tuned.toml as the uninterrupted study.
"${launch[@]}" -np 2 "$bin" "${small[@]}" --out "$tmp/k" >/dev/null 2>"$tmp/k.stderr" &
pid=$!
for _ in $(seq 400); do
  [[ -f "$tmp/k/journal.jsonl" ]] && [[ $(wc -l <"$tmp/k/journal.jsonl") -ge 4 ]] && break
  sleep 0.05
done
# Rank 1: the child of mpirun whose environment says so (Open MPI).
worker=""
for stat in /proc/[0-9]*/stat; do
  read -r cpid comm _ ppid _ <"$stat" 2>/dev/null || continue
  [[ $ppid == "$pid" && $comm == "(avoidlab)" ]] || continue
  tr '\0' '\n' <"/proc/$cpid/environ" | grep -qx OMPI_COMM_WORLD_RANK=1 && worker=$cpid
done
check "found rank 1's process" test -n "$worker"
kill -KILL "$worker"
wait $pid
status=$?
check "a killed rank ends the job (exit $status)" test $status -ne 0
check "mpirun names the killed rank" grep -q "rank 1" "$tmp/k.stderr"
mpi 2 "${small[@]}" --resume "$tmp/k" >/dev/null 2>&1
check "tune --resume after a killed rank exits 0" test $? -eq 0
same "resumed tuned.toml identical" "$tmp/t1/tuned.toml" "$tmp/k/tuned.toml"
check "resumed journal identical (up to the timings)" \
  cmp -s <(strip_timing "$tmp/t1/journal.jsonl") <(strip_timing "$tmp/k/journal.jsonl")

# A config error: rank 0 alone prints it, every rank exits 2, no output.
mpi 2 mc --set camera.delta=1.5 --out "$tmp/bad" >"$tmp/bad.stdout" 2>"$tmp/bad.stderr"
status=$?
check "config error under mpirun: exit 2" test $status -eq 2
check "config error printed once" test "$(grep -c 'camera.delta: value 1.5 is out of range' "$tmp/bad.stderr")" -eq 1
check "config error: no output directory" test ! -e "$tmp/bad"

# A stop (SIGTERM to mpirun, as scancel sends; a background job of a
# script ignores SIGINT, and mpirun then ignores it too): mpirun passes it
# on to every rank, rank 0 stops handing out runs, the ranks finish theirs,
# the study is marked interrupted, and --resume under MPI completes it
# byte-identical to one process.
long=(mc --runs 400 --seed 11 --quiet)
"$bin" "${long[@]}" --threads 2 --out "$tmp/ref" >/dev/null
# Not through mpi(): $! must be mpirun's own pid.
"${launch[@]}" -np 2 "$bin" "${long[@]}" --threads 1 --out "$tmp/int" \
  >/dev/null 2>"$tmp/int.stderr" &
pid=$!
for _ in $(seq 200); do
  [[ -f "$tmp/int/runs.partial.csv" ]] && [[ $(wc -l <"$tmp/int/runs.partial.csv") -gt 20 ]] && break
  sleep 0.05
done
kill -TERM $pid
wait $pid
check "stopped: rank 0 says so" grep -q "interrupted after" "$tmp/int.stderr"
check "stopped: the manifest is marked interrupted" grep -q '"status": "interrupted"' "$tmp/int/manifest.json"
check "stopped: no runs.csv yet" test ! -e "$tmp/int/runs.csv"
mpi 2 "${long[@]}" --threads 1 --resume "$tmp/int" >/dev/null 2>&1
check "--resume under mpirun exits 0" test $? -eq 0
same "resumed runs.csv identical to one uninterrupted process" "$tmp/ref/runs.csv" "$tmp/int/runs.csv"

checks_done
