#!/usr/bin/env bash
# The study database (docs/outputs.md, The study database): every command
# records its study beside --out; every stored table reads back as the
# bytes of its CSV; `studies` lists, filters, shows and diffs (paired only
# on common runs); folders import once; two studies write one file at
# once; Ctrl-C marks a study interrupted and --resume continues it; a
# killed study is marked interrupted by the next writer; a database that
# is not SQLite, has a newer schema, sits where it cannot be written, or
# names no such study gives a clear error, and the study's folder is
# written all the same.
set -uo pipefail
avoidlab="$(realpath "$1")"
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/check.sh"
work="$(mktemp -d)"
trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT
cd "$work"

db=results/avoidlab.sqlite
sql() { python3 -c "import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); print('\n'.join('|'.join(map(str, r)) for r in c.execute(sys.argv[2])))" "$@"; }
status_of() { sql "$db" "select status from studies where id = $1"; }

# Every command, small; each records its study in results/avoidlab.sqlite.
"$avoidlab" mc --runs 12 --seed 3 --set metrics.enabled=true --quiet --out results/mc >/dev/null
"$avoidlab" mc --runs 12 --seed 3 --set guidance.law=ngg --quiet --out results/mc_ngg >/dev/null
"$avoidlab" mc --runs 12 --seed 4 --quiet --out results/mc_seed4 >/dev/null
"$avoidlab" reproduce --runs 4 --tables 2 --quiet --out results/rep >/dev/null
"$avoidlab" run --run-index 2 --record-log "$work/log.csv" --quiet --out results/run >/dev/null
"$avoidlab" replay "$work/log.csv" --quiet --out results/replay >/dev/null
printf '[monte_carlo]\nruns = 8\nseed = 5\n\n[compare]\nbaseline = "a"\n[[compare.variant]]\nname = "a"\n\n[[compare.variant]]\nname = "b"\nset = { "estimator.obstacles" = "cartesian_ekf" }\n' >cmp.toml
"$avoidlab" compare --config cmp.toml --quiet --out results/cmp >/dev/null
"$avoidlab" tune --runs 4 --seed 3 --set estimator.propagator=rk4 \
  --set tuning.max_evaluations=6 --set tuning.validation_runs=4 --quiet \
  --out results/tune >/dev/null
check "eight studies recorded, all complete" \
  test "$(sql $db "select count(*) from studies where status = 'complete'")" -eq 8
check "the commands are recorded in order" \
  test "$(sql $db "select group_concat(command, ' ') from studies order by id")" = \
       "mc mc mc reproduce run replay compare tune"

# The round trip: every stored table of every study, printed from the
# database, equals its file byte for byte.
python3 - "$db" >tables.txt <<'EOF'
import json, sqlite3, sys
c = sqlite3.connect(sys.argv[1])
for sid, directory, name, part, schema in c.execute(
        "select s.id, s.directory, t.name, t.part, t.schema from study_tables t "
        "join studies s on s.id = t.study_id order by s.id, t.rowid"):
    print(sid, directory, name, part or "-", json.loads(schema)["file"])
EOF
kinds="$(cut -d' ' -f3 tables.txt | sort -u | tr '\n' ' ')"
check "every kind of table is stored ($kinds)" \
  test "$kinds" = "bands daa estimation gap paired runs series_tgo series_time timing trace "
mismatches=0
while read -r id directory name part file; do
  [[ $part == - ]] && part="" && args=() || args=(--part "$part")
  path="$directory/${part:+$part/}$file"
  if ! "$avoidlab" studies table "$id" "$name" "${args[@]}" | cmp -s - "$path"; then
    echo "  differs: study $id $name ${part:-(own)} vs $path"
    mismatches=$((mismatches + 1))
  fi
done <tables.txt
check "$(wc -l <tables.txt) stored tables read back as their CSV bytes" test "$mismatches" -eq 0
check "the tuning evaluations and their per-run losses are stored" \
  test "$(sql $db "select count(*) from evaluations e join studies s on s.id = e.study_id where s.command = 'tune'"):$(sql $db "select count(distinct seq) from evaluation_losses")" = \
       "$(($(wc -l <results/tune/journal.jsonl) - 1)):$(($(wc -l <results/tune/journal.jsonl) - 1))"
check "report.md (compare, tune), tuned.toml and tables.txt are stored" \
  test "$(sql $db "select count(*) from study_files where name in ('report.md', 'tuned.toml', 'tables.txt')")" -eq 4

# Listing and filtering.
"$avoidlab" studies >list.txt
check "studies lists all eight" test "$(grep -c complete list.txt)" -eq 8
"$avoidlab" studies --command mc --where guidance.law=ngg >list.txt
check "--command mc --where guidance.law=ngg finds the NGG study alone" \
  bash -c "[[ \$(grep -c ' mc ' list.txt) -eq 1 ]] && grep -q results/mc_ngg list.txt"
"$avoidlab" studies --grep seed4 >list.txt
check "--grep finds a folder" \
  bash -c "[[ \$(tail -n +2 list.txt | wc -l) -eq 1 ]] && grep -q results/mc_seed4 list.txt"
"$avoidlab" studies --last 2 >list.txt
check "--last 2 lists compare and tune" \
  bash -c "[[ \$(tail -n +2 list.txt | wc -l) -eq 2 ]] && grep -q compare list.txt && grep -q tune list.txt"
"$avoidlab" studies show 1 >show.txt
check "show: the settings that differ from the default" \
  bash -c "grep -q 'metrics.enabled  *false  *true' show.txt && grep -q 'monte_carlo.seed  *1  *3' show.txt"
check "show: the bands and the tables" \
  bash -c "grep -q 'S-1 %' show.txt && grep -q 'series_tgo' show.txt"

# diff: only the differing settings; paired tests on common runs only.
"$avoidlab" studies diff 1 2 >diff.txt
check "diff 1 2: exactly the differing settings" \
  bash -c "grep -q 'guidance.law  *dgg  *ngg' diff.txt && grep -q 'metrics.enabled' diff.txt && ! grep -q 'monte_carlo.seed' diff.txt"
check "diff 1 2: paired on 12 common runs with McNemar p" \
  bash -c "grep -q '12 runs in common' diff.txt && grep -q 'McNemar p' diff.txt"
"$avoidlab" studies diff 1 3 >diff.txt
check "diff 1 3: no paired tests, the seeds differ" grep -q 'No paired tests: the seeds differ (3, 4)' diff.txt
"$avoidlab" studies diff 7 7 >diff.txt
check "diff of a comparison with itself: variants matched by name" \
  bash -c "grep -q 'A variants/a' diff.txt && grep -q 'B variants/b' diff.txt && grep -q 'Settings that differ: none' diff.txt"

# Import: folders written without a database, then imported once.
"$avoidlab" mc --runs 6 --seed 9 --no-db --quiet --out old/mc >/dev/null
check "--no-db records nothing" test ! -e old/avoidlab.sqlite
"$avoidlab" studies import old/mc --db imported.sqlite >import.txt
"$avoidlab" studies import old/mc results/cmp --db imported.sqlite >import2.txt
check "import, then import again: recorded once" \
  bash -c "grep -q 'imported as study 1' import.txt && grep -q 'already in the database as study 1' import2.txt && grep -q 'imported as study 2' import2.txt"
check "an imported runs table equals its file" \
  bash -c "'$avoidlab' studies table 1 runs --db imported.sqlite | cmp -s - old/mc/runs.csv"
# An earlier build's runs.csv (no detect-and-avoid columns yet) imports
# with the columns it has; a header that is no layout's is refused.
mkdir -p earlier/mc && cp old/mc/manifest.json earlier/mc/
python3 -c "
import csv, sys
rows = list(csv.reader(open('old/mc/runs.csv')))
k = rows[0].index('hsep_min1_m')
csv.writer(open('earlier/mc/runs.csv', 'w', newline=''), lineterminator='\\n').writerows(r[:k] for r in rows)"
"$avoidlab" studies import earlier/mc --db imported.sqlite >import3.txt
"$avoidlab" studies table 3 runs --db imported.sqlite >earlier.csv
check "an earlier build's runs.csv imports with its columns" \
  bash -c "grep -q 'imported as study 3' import3.txt && python3 -c \"
import csv, sys
sys.exit(list(csv.reader(open('earlier.csv'))) != list(csv.reader(open('earlier/mc/runs.csv'))))\""
mkdir -p renamed/mc && cp old/mc/manifest.json renamed/mc/
sed '1s/^run,/trial,/' old/mc/runs.csv >renamed/mc/runs.csv
"$avoidlab" studies import renamed/mc --db imported.sqlite >import4.txt 2>&1
rc=$?
check "a runs.csv of no layout: exit $rc, names the file" \
  bash -c "[[ $rc -ne 0 ]] && grep -q 'renamed/mc/runs.csv:1: not the header of a runs.csv' import4.txt"

# Two studies writing one database at once.
"$avoidlab" mc --runs 150 --seed 11 --quiet --db both.sqlite --out both/a >/dev/null &
p1=$!
"$avoidlab" mc --runs 150 --seed 12 --quiet --db both.sqlite --out both/b >/dev/null &
p2=$!
wait $p1; r1=$?; wait $p2; r2=$?
check "two studies at once: both exit 0 ($r1, $r2)" test "$r1$r2" = 00
id_a="$(sql both.sqlite "select id from studies where directory = '$work/both/a'")"
id_b="$(sql both.sqlite "select id from studies where directory = '$work/both/b'")"
check "two studies at once: both complete" \
  test "$(sql both.sqlite "select group_concat(status) from studies")" = "complete,complete"
check "two studies at once: both tables intact" \
  bash -c "'$avoidlab' studies table '$id_a' runs --db both.sqlite | cmp -s - both/a/runs.csv &&
           '$avoidlab' studies table '$id_b' runs --db both.sqlite | cmp -s - both/b/runs.csv"

# Ctrl-C mid-study, then --resume: the same study, complete.
wait_rows() {  # wait_rows DIR: until 3 rows are in its runs.partial.csv
  for _ in $(seq 1 400); do
    [[ -f "$1/runs.partial.csv" && $(wc -l <"$1/runs.partial.csv") -ge 3 ]] && return
    sleep 0.05
  done
}
"$avoidlab" mc --runs 400 --seed 7 --threads 1 --quiet --out results/int >/dev/null 2>int.err &
pid=$!
wait_rows results/int
check "while it runs, the study is running" test "$(sql $db "select status from studies where id = 9")" = running
kill -INT "$pid"; wait "$pid"; rc=$?
check "Ctrl-C: exit 130, the study interrupted ($rc)" \
  bash -c "[[ $rc -eq 130 && \$(python3 -c \"import sqlite3;print(sqlite3.connect('$db').execute('select status from studies where id = 9').fetchone()[0])\") == interrupted ]]"
check "Ctrl-C: its finished runs are stored (runs.partial.csv)" \
  bash -c "'$avoidlab' studies table 9 runs | cmp -s - results/int/runs.partial.csv"
"$avoidlab" mc --runs 400 --seed 7 --threads 1 --quiet --resume results/int >/dev/null 2>&1
check "--resume continues study 9: complete, 400 runs, no new study" \
  test "$(sql $db "select status, runs from studies where id = 9"):$(sql $db "select count(*) from studies")" = "complete|400:9"

# SIGKILL: the next writer on this host marks the study interrupted.
"$avoidlab" mc --runs 400 --seed 7 --threads 1 --quiet --out results/killed >/dev/null 2>&1 &
pid=$!
wait_rows results/killed
kill -KILL "$pid"; wait "$pid" 2>/dev/null
check "SIGKILL: the study stays running" test "$(status_of 10)" = running
"$avoidlab" run --quiet --out results/run2 >/dev/null
check "the next command marks it interrupted, naming why" \
  bash -c "[[ \$(python3 -c \"import sqlite3;print(sqlite3.connect('$db').execute('select status || \\\" \\\" || note from studies where id = 10').fetchone()[0])\") == 'interrupted its process ended'* ]]"

# Bad databases: a clear error naming the file; the study still writes.
echo "not a database" >notdb.sqlite
cp notdb.sqlite notdb.before
"$avoidlab" studies --db notdb.sqlite >/dev/null 2>err.txt; rc=$?
check "studies on a file that is not SQLite: exit 2 naming it ($rc)" \
  bash -c "[[ $rc -eq 2 ]] && grep -q 'notdb.sqlite' err.txt"
"$avoidlab" mc --runs 3 --quiet --db notdb.sqlite --out bad/notdb >/dev/null 2>err.txt; rc=$?
check "mc with that --db: exit 0, warns, writes its folder, file unchanged" \
  bash -c "[[ $rc -eq 0 ]] && grep -q 'warning: the study database: notdb.sqlite' err.txt && [[ -f bad/notdb/runs.csv ]] && cmp -s notdb.sqlite notdb.before"
cp both.sqlite newer.sqlite
python3 -c "import sqlite3; c=sqlite3.connect('newer.sqlite'); c.execute(\"update meta set value = '99' where key = 'schema'\"); c.commit()"
cp newer.sqlite newer.before
"$avoidlab" studies --db newer.sqlite >/dev/null 2>err.txt; rc=$?
check "a newer schema: exit 2, says so ($rc)" \
  bash -c "[[ $rc -eq 2 ]] && grep -q 'newer.sqlite: schema version 99 is newer' err.txt"
"$avoidlab" mc --runs 3 --quiet --db newer.sqlite --out bad/newer >/dev/null 2>err.txt; rc=$?
check "mc with a newer --db: exit 0, warns, file unchanged" \
  bash -c "[[ $rc -eq 0 ]] && grep -q 'schema version 99' err.txt && [[ -f bad/newer/runs.csv ]] && cmp -s newer.sqlite newer.before"
"$avoidlab" mc --runs 3 --quiet --db "$work/no/such/dir/x.sqlite" --out bad/nodir >/dev/null 2>err.txt; rc=$?
check "a --db in a missing folder: exit 0, warns naming it, folder written" \
  bash -c "[[ $rc -eq 0 ]] && grep -q 'no/such/dir/x.sqlite' err.txt && [[ -f bad/nodir/runs.csv ]]"
"$avoidlab" studies show 99 >/dev/null 2>err.txt; rc=$?
check "an unknown study id: exit 2 naming the file ($rc)" \
  bash -c "[[ $rc -eq 2 ]] && grep -q 'avoidlab.sqlite: no study 99' err.txt"
"$avoidlab" studies --db "$work/missing.sqlite" >/dev/null 2>err.txt; rc=$?
check "a database that does not exist: exit 2, nothing created ($rc)" \
  bash -c "[[ $rc -eq 2 && ! -e '$work/missing.sqlite' ]] && grep -q 'missing.sqlite: no study database there' err.txt"
"$avoidlab" mc --runs 3 --seed 0 --quiet --set guidance.law=bogus --out bad/refused >/dev/null 2>&1; rc=$?
check "a refused config records nothing ($rc)" \
  test "$rc:$(sql $db "select count(*) from studies where directory like '%refused%'")" = "2:0"
if [[ $(id -u) -ne 0 ]]; then
  cp both.sqlite ro.sqlite && chmod 444 ro.sqlite
  "$avoidlab" mc --runs 3 --quiet --db ro.sqlite --out bad/ro >/dev/null 2>err.txt; rc=$?
  check "a read-only --db: exit 0, warns naming it" \
    bash -c "[[ $rc -eq 0 ]] && grep -q 'ro.sqlite' err.txt && [[ -f bad/ro/runs.csv ]]"
else
  echo "skip the read-only database check: root writes read-only files"
fi

checks_done
