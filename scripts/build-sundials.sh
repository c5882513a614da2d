#!/usr/bin/env bash
# Builds the SUNDIALS release that Debian 12 ships (libsundials-dev), from
# Debian's own source package, with -O2, into the project-local prefix
# .deps/sundials-<version>, which CMake prefers over the system library
# (docs/performance.md, The optimised SUNDIALS). Debian's package is -O0;
# the same source at -O2 gives the same arithmetic several times faster.
# Only CVODE is built (it bundles the serial vector, the dense matrix and
# linear solver, and the fixed-point and Newton nonlinear solvers).
#
# Idempotent: nothing happens when the prefix is complete. Never fatal: if
# the source cannot be fetched or built, it says so and the build falls
# back to the system library (CMake says which one it uses).
#   scripts/build-sundials.sh
set -uo pipefail
cd "$(dirname "$0")/.."

version="$(dpkg-query -W -f='${Version}' libsundials-dev 2>/dev/null)"
if [[ -z "$version" ]]; then
  echo "build-sundials: libsundials-dev is not installed; run scripts/install-deps.sh" >&2
  exit 0
fi
upstream="${version%%+*}"          # 6.4.1+dfsg1-3 -> 6.4.1
prefix="$PWD/.deps/sundials-$upstream"
if [[ -f "$prefix/.complete" ]]; then
  exit 0
fi

fail() {
  echo "build-sundials: $1; the build uses the system SUNDIALS (unoptimised)" >&2
  rm -rf "$work"
  exit 0
}

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
start=$SECONDS
work="$PWD/.deps/sundials-src"
rm -rf "$work" && mkdir -p "$work"

# Source entries for the hosts apt already uses (deb -> deb-src), once.
src_list=/etc/apt/sources.list.d/avoidlab-deb-src.sources
if ! apt-get source --print-uris -qq "sundials=$version" 2>/dev/null |
    grep -q "orig.tar"; then
  if [[ -f /etc/apt/sources.list.d/debian.sources ]]; then
    sed -e 's/^Types: deb$/Types: deb-src/' \
      /etc/apt/sources.list.d/debian.sources | $SUDO tee "$src_list" >/dev/null
  elif [[ -f /etc/apt/sources.list ]]; then
    grep -E '^deb ' /etc/apt/sources.list | sed 's/^deb /deb-src /' |
      $SUDO tee /etc/apt/sources.list.d/avoidlab-deb-src.list >/dev/null
  fi
  $SUDO apt-get update -qq >/dev/null 2>&1 || fail "apt-get update failed"
fi

echo "build-sundials: building SUNDIALS $upstream (Debian source $version) with -O2 into $prefix" >&2
(cd "$work" && apt-get source -qq --download-only "sundials=$version" \
  >/dev/null 2>&1) || fail "apt-get source sundials=$version failed"
dsc="$(ls "$work"/sundials_*.dsc 2>/dev/null | head -1)"
[[ -n "$dsc" ]] || fail "no source package downloaded"
dpkg-source -x "$dsc" "$work/src" >/dev/null 2>&1 ||
  fail "dpkg-source could not unpack $dsc"

cmake -S "$work/src" -B "$work/build" -G Ninja \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_FLAGS_RELEASE="-O2 -DNDEBUG" \
  -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_POSITION_INDEPENDENT_CODE=ON \
  -DBUILD_CVODE=ON -DBUILD_ARKODE=OFF -DBUILD_CVODES=OFF -DBUILD_IDA=OFF \
  -DBUILD_IDAS=OFF -DBUILD_KINSOL=OFF \
  -DBUILD_SHARED_LIBS=OFF -DBUILD_STATIC_LIBS=ON \
  -DBUILD_FORTRAN_MODULE_INTERFACE=OFF -DENABLE_MPI=OFF -DENABLE_OPENMP=OFF \
  -DENABLE_PTHREAD=OFF -DEXAMPLES_ENABLE_C=OFF -DEXAMPLES_ENABLE_CXX=OFF \
  -DEXAMPLES_INSTALL=OFF >"$work/configure.log" 2>&1 ||
  fail "configure failed ($work/configure.log)"
cmake --build "$work/build" >"$work/build.log" 2>&1 ||
  fail "build failed ($work/build.log)"
rm -rf "$prefix"
cmake --install "$work/build" >/dev/null 2>&1 || fail "install failed"
echo "$version" >"$prefix/.complete"
rm -rf "$work"
echo "build-sundials: done in $((SECONDS - start)) s" >&2
