#!/usr/bin/env bash
# The closed-loop numbers must not move: every invocation listed in
# tests/data/golden_runs/commands.txt gives a runs.csv byte-identical to the
# recorded one (on 2 threads; determinism.sh covers the thread count).
#
# The recorded files were edited once, mechanically and never regenerated,
# when runs.csv started writing a value that does not exist as an empty cell
# instead of nan (docs/outputs.md, Empty cells): only truth_belief.csv had them
# (its prerun_range_err_* columns: no tracks run with sim.belief = truth),
# and they were emptied by
#   sed -E -i ':a; s/(^|,)nan(,|$)/\1\2/g; ta' tests/data/golden_runs/*.csv
# The rerun output was then checked equal to the edited files, so every
# closed-loop number is still the recorded one. A second mechanical edit
# followed when every runs.csv gained its failure_code column: each file
# was checked to be the previous one with exactly ",failure_code" appended
# to the header and ",<code>" to each row (empty unless the run failed, a
# known code if it did), then replaced by the rerun output. A third: the
# estimate errors at the closest approach became empty where no estimate
# existed; only truth_belief.csv changed, its est_err_at_closest1_m and
# range_err_at_closest1_m cells going from 0 to empty, every other cell
# checked unchanged. A fourth: runs.csv gained the safety radius d{i}_m
# (which --resume had re-drawn from the scenario stream) and arrival_time_s
# after failure_code; the rerun output was checked to hold every earlier
# column with every cell unchanged (scripts/same_columns.py OLD NEW, which
# also names the added columns) and then replaced the files. A fifth, the
# same way: the detect-and-avoid measures (hsep_min{i}_m, nmac{i},
# commit{i}_s, commit_cpa_miss_err{i}_m, commit_cpa_time_err{i}_s,
# nmac_any, first_avoidance_s, extra_path_m, extra_time_s) after
# arrival_time_s, every earlier column unchanged.
#
# Re-recorded once, smoother_obstacles.csv only: the batch smoother's bearing
# residuals became one Ceres block with a hand-written Jacobian instead of
# one block per bearing differentiated by dual numbers (the residuals
# themselves are the same to the bit). The Jacobian's rounding moves each
# solve within the solver's tolerance: every status, band, step count and
# time column of the 12 runs is unchanged, and no other cell moved by more
# than 5e-11 of its value. On 500 closed-loop Table 2 runs the bands were
# identical and the estimation errors unchanged (docs/performance.md, Cost
# of the batch smoother).
set -eu
bin="$1"
root="$(cd "$(dirname "$0")/../.." && pwd)"
data="$root/tests/data/golden_runs"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
checks=0
while IFS='|' read -r file args; do
  file="$(echo "$file" | xargs)"
  [[ -z "$file" || "$file" == \#* ]] && continue
  checks=$((checks + 1))
  # shellcheck disable=SC2086
  (cd "$root" && "$bin" mc $args --threads 2 --quiet --out "$tmp/$file.d" >/dev/null)
  if cmp -s "$data/$file" "$tmp/$file.d/runs.csv"; then
    echo "ok   $file"
  else
    echo "FAIL $file differs from the recorded runs.csv:"
    diff "$data/$file" "$tmp/$file.d/runs.csv" | head -5
    failures=$((failures + 1))
  fi
done <"$data/commands.txt"
echo "$checks checks, $failures failures"
[[ $failures -eq 0 ]]
