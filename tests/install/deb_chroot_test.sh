#!/usr/bin/env bash
# The Debian packages on a fresh Debian 12 (docs/development.md,
# Installing): cpack makes avoidlab, avoidlab-dev and python3-avoidlab from
# the build; debootstrap makes a minbase bookworm tree; apt-get installs
# ./avoidlab_*.deb and ./python3-avoidlab_*.deb there with their Depends
# and nothing else; Debian's python3 imports avoidlab and flies a 4-run
# study, and the avoidlab program a 4-run mc. Needs root and the Debian
# mirror (as the Quick start does); skipped (77) when not root.
#   tests/install/deb_chroot_test.sh BUILD_DIR
set -uo pipefail
source "$(dirname "$0")/../cli/check.sh"
build="$1"
if [[ $(id -u) -ne 0 ]]; then
  echo "skipped: debootstrap and chroot need root"
  exit 77
fi
if ! command -v debootstrap >/dev/null; then
  echo "debootstrap is missing (scripts/install-deps.sh installs it)"
  exit 1
fi
tmp="$(mktemp -d)"
root="$tmp/root"
cleanup() {
  umount "$root/proc" 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
mirror="${AVOIDLAB_DEBIAN_MIRROR:-http://deb.debian.org/debian}"

cpack -G DEB -B "$tmp/deb" --config "$build/CPackConfig.cmake" >"$tmp/cpack.log" 2>&1
check "cpack makes python3-avoidlab" \
  bash -c "ls '$tmp'/deb/python3-avoidlab_*_amd64.deb >/dev/null" || tail -20 "$tmp/cpack.log"
check "python3-avoidlab depends on avoidlab, python3, numpy and pandas" \
  bash -c "dpkg-deb -f '$tmp'/deb/python3-avoidlab_*.deb Depends | grep -q 'avoidlab (= ' &&
           dpkg-deb -f '$tmp'/deb/python3-avoidlab_*.deb Depends | grep -q 'python3-numpy, python3-pandas'"
check "python3-avoidlab puts the package on Debian's python3 path" \
  bash -c "dpkg-deb -c '$tmp'/deb/python3-avoidlab_*.deb | grep -q ' ./usr/lib/python3/dist-packages/avoidlab/py.typed\$'"

start=$SECONDS
debootstrap --variant=minbase bookworm "$root" "$mirror" >"$tmp/debootstrap.log" 2>&1
check "debootstrap --variant=minbase bookworm" test $? -eq 0 || tail -20 "$tmp/debootstrap.log"
echo "  debootstrap: $((SECONDS - start)) s"
cp /etc/resolv.conf "$root/etc/resolv.conf"
mount -t proc proc "$root/proc"
mkdir -p "$root/debs"
cp "$tmp"/deb/avoidlab_*_amd64.deb "$tmp"/deb/python3-avoidlab_*_amd64.deb "$root/debs/"
start=$SECONDS
chroot "$root" /usr/bin/env DEBIAN_FRONTEND=noninteractive bash -c \
  "apt-get update -qq && apt-get install -y -qq --no-install-recommends ./debs/avoidlab_*.deb ./debs/python3-avoidlab_*.deb" \
  >"$tmp/apt.log" 2>&1
check "apt-get install ./avoidlab_*.deb ./python3-avoidlab_*.deb in the fresh tree" \
  test $? -eq 0 || tail -20 "$tmp/apt.log"
echo "  apt-get install: $((SECONDS - start)) s"
check "import avoidlab from Debian's python3 and fly a 4-run study" \
  chroot "$root" /usr/bin/python3 -c "
import avoidlab
r = avoidlab.monte_carlo(runs=4, threads=2)
assert r.summary['runs'] == 4 and len(r.runs) == 4, r
assert r.runs['final_time_s'].dtype == 'float64'
print('  ', avoidlab.version().splitlines()[0], '- 4 runs,', r.summary['ok'], 'ok')
"
check "the installed avoidlab program flies a 4-run mc" \
  chroot "$root" bash -c "avoidlab mc --runs 4 --quiet --out /tmp/mc >/dev/null"
checks_done
