#!/usr/bin/env bash
# Configures and builds one CMake preset (default: release). Idempotent: a
# second run with nothing changed only re-checks the build.
#   scripts/build.sh [preset] [ninja targets...]
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
shift || true
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -- "$@"
