# Sourced by the command-line tests: `check "description" command...` runs
# the command, prints ok/FAIL and counts; `checks_done` prints the count and
# returns non-zero when any check failed.
failures=0
checks=0
check() {  # check "description" command...
  local what="$1"; shift
  checks=$((checks + 1))
  if "$@"; then echo "ok   $what"; else echo "FAIL $what"; failures=$((failures + 1)); fi
}
checks_done() {
  echo "$((checks - failures)) of $checks checks passed"
  [[ $failures -eq 0 ]]
}
