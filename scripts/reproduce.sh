#!/usr/bin/env bash
# Quick start command 1: install what is missing, build (Release) and run
# the main job, `avoidlab reproduce` on the built-in default config (the
# paper's Tables 2-4, 1000 runs each). Extra arguments go to `avoidlab
# reproduce`, e.g. scripts/reproduce.sh --runs 200 --out results/quick
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh release avoidlab >/dev/null
exec build/release/cli/avoidlab reproduce "$@"
