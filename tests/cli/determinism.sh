#!/usr/bin/env bash
# `avoidlab mc` writes a byte-identical runs.csv with 1 and 2 threads, and
# the same seed again gives the same file; another seed does not; a world
# of moving intruders too.
set -eu
bin="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$bin" mc --runs 60 --seed 7 --threads 1 --quiet --out "$tmp/t1" >/dev/null
"$bin" mc --runs 60 --seed 7 --threads 2 --quiet --out "$tmp/t2" >/dev/null
"$bin" mc --runs 60 --seed 8 --threads 2 --quiet --out "$tmp/s8" >/dev/null
"$bin" mc --runs 60 --seed 7 --threads 2 --quiet --out "$tmp/t2b" \
  --set scenario.obstacles=2 >/dev/null
failures=0
if cmp -s "$tmp/t1/runs.csv" "$tmp/t2/runs.csv"; then
  echo "ok   runs.csv identical with 1 and 2 threads ($(wc -l <"$tmp/t1/runs.csv") lines)"
else
  echo "FAIL runs.csv differs between 1 and 2 threads"; failures=$((failures + 1))
fi
if cmp -s "$tmp/t1/runs.csv" "$tmp/s8/runs.csv"; then
  echo "FAIL another seed gave the same runs.csv"; failures=$((failures + 1))
else
  echo "ok   another seed gives another runs.csv"
fi
"$bin" mc --runs 60 --seed 7 --threads 1 --quiet --out "$tmp/t2c" \
  --set scenario.obstacles=2 >/dev/null
if cmp -s "$tmp/t2b/runs.csv" "$tmp/t2c/runs.csv"; then
  echo "ok   two-obstacle runs.csv identical with 2 and 1 threads"
else
  echo "FAIL two-obstacle runs.csv differs"; failures=$((failures + 1))
fi
# Clutter, missed detections and each associator on two obstacles, with
# the metrics: the same on 1 and 2 threads.
for a in gnn pda jpda; do
  for t in 1 2; do
    "$bin" mc --runs 30 --seed 7 --threads $t --quiet --out "$tmp/c$a$t" \
      --set scenario.obstacles=2 --set camera.false_alarm_rate=1 \
      --set camera.detection_probability=0.9 --set association.method=$a \
      --set metrics.enabled=true >/dev/null
  done
  if cmp -s "$tmp/c${a}1/runs.csv" "$tmp/c${a}2/runs.csv" &&
     grep -q assoc_correct_share "$tmp/c${a}1/runs.csv"; then
    echo "ok   clutter with $a: runs.csv identical with 1 and 2 threads"
  else
    echo "FAIL clutter with $a: runs.csv differs between 1 and 2 threads"
    failures=$((failures + 1))
  fi
done
# With the track metrics on: runs.csv and the per-step aggregates (summed in
# run order) are byte-identical on 1 and 2 threads.
for t in 1 2; do
  "$bin" mc --runs 40 --seed 7 --threads $t --quiet --out "$tmp/m$t" \
    --set metrics.enabled=true --set scenario.obstacles=2 >/dev/null
done
for f in runs.csv series_time.csv series_tgo.csv; do
  if cmp -s "$tmp/m1/$f" "$tmp/m2/$f"; then
    echo "ok   metrics $f identical with 1 and 2 threads"
  else
    echo "FAIL metrics $f differs between 1 and 2 threads"; failures=$((failures + 1))
  fi
done
# A moving world (two intruders under nearly constant velocity, their noise
# from its own stream) tracked by each moving-state estimator, with the
# metrics: the same on 1 and 2 threads (the particle filter's own draws
# from its track's key).
src="$(cd "$(dirname "$0")/../.." && pwd)"
for e in cv_ekf rp_cv_ekf cv_ukf msc_ekf cv_particle_filter; do
  for t in 1 2; do
    "$bin" mc --runs 20 --seed 7 --threads $t --quiet --out "$tmp/i$e$t" \
      --config "$src/experiments/scenarios/intruder_small_uas.toml" \
      --set scenario.obstacles=2 --set scenario.object_motion=nearly_constant_velocity \
      --set scenario.object_motion_q=0.01 --set metrics.enabled=true \
      --set estimator.particle_filter.particles=200 \
      --set estimator.obstacles=$e >/dev/null
  done
  for f in runs.csv series_tgo.csv; do
    if cmp -s "$tmp/i${e}1/$f" "$tmp/i${e}2/$f"; then
      echo "ok   moving intruders, $e: $f identical with 1 and 2 threads"
    else
      echo "FAIL moving intruders, $e: $f differs between 1 and 2 threads"; failures=$((failures + 1))
    fi
  done
done
# The still-object particle filter's vectorised update on two obstacles,
# with an odd N (a last, partial block of its four partial sums) and the
# metrics: the same on 1 and 2 threads.
for t in 1 2; do
  "$bin" mc --runs 20 --seed 9 --threads $t --quiet --out "$tmp/p$t" \
    --set scenario.obstacles=2 --set metrics.enabled=true \
    --set estimator.particle_filter.particles=1001 \
    --estimator particle_filter >/dev/null
done
for f in runs.csv series_time.csv series_tgo.csv; do
  if cmp -s "$tmp/p1/$f" "$tmp/p2/$f"; then
    echo "ok   particle filter, N = 1001: $f identical with 1 and 2 threads"
  else
    echo "FAIL particle filter, N = 1001: $f differs between 1 and 2 threads"; failures=$((failures + 1))
  fi
done
echo "$((19 - failures)) passed, $failures failed"
[[ $failures -eq 0 ]]
