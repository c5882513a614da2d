#!/usr/bin/env bash
# Installs the Debian 12 packages avoidlab needs (docs/NOTES.md §7), then
# builds the optimised SUNDIALS (scripts/build-sundials.sh). Idempotent: it
# asks apt only for what is missing, and does nothing when all is present.
#   scripts/install-deps.sh            build + test dependencies (the
#                                      Python package's included)
#   scripts/install-deps.sh --plots    also python3-matplotlib, python3-numpy
set -euo pipefail

packages=(
  build-essential cmake ninja-build git pkg-config python3
  libeigen3-dev libceres-dev libnlopt-cxx-dev libsundials-dev
  libbenchmark-dev libgtest-dev libgmock-dev libcli11-dev
  nlohmann-json3-dev libtomlplusplus-dev libfmt-dev libboost-dev
  libsqlite3-dev
  libopenmpi-dev openmpi-bin
  pybind11-dev python3-dev python3-numpy python3-pandas python3-tqdm
  python3-optuna python3-mypy
  debootstrap  # the .deb test in a fresh Debian 12 tree
  chromium nodejs  # the HTML report's browser test (tests/browser)
)
# npm: a package of its own in Debian, part of some nodejs builds.
if ! command -v npm >/dev/null 2>&1; then packages+=(npm); fi
if [[ "${1:-}" == "--plots" ]]; then
  packages+=(python3-matplotlib python3-numpy)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} > 0)); then
  echo "install-deps: installing ${missing[*]}" >&2
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# playwright-core for the browser test, from the npm registry at the
# locked version (once per change of tests/browser/package-lock.json).
browser="$(dirname "$0")/../tests/browser"
if ! cmp -s "$browser/package-lock.json" "$browser/node_modules/.avoidlab-lock" 2>/dev/null; then
  echo "install-deps: npm ci in tests/browser" >&2
  (cd "$browser" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  cp "$browser/package-lock.json" "$browser/node_modules/.avoidlab-lock"
fi

# SUNDIALS from Debian's source at -O2 into .deps/ (once; about 25 s).
"$(dirname "$0")/build-sundials.sh"
