#!/bin/sh
# Install, from Debian's packages, everything wham needs to build, test and
# draw. Safe to run again: apt-get skips what is already there.
set -e
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
PKGS="build-essential cmake pkg-config git
  liblcm-dev liblcm-bin liblcm-java libjchart2d-java libglib2.0-dev
  libeigen3-dev libsuitesparse-dev libnlopt-dev libyaml-dev
  check libsubunit-dev libcairo2-dev doxygen"
missing=
for p in $PKGS; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "wham: installing$missing" >&2
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends $missing
fi
# The lcm package from PyPI lets the test suite check that Python decodes
# what wham writes (that test is skipped without it). Best effort: a system
# Python that refuses pip installs simply skips it.
if command -v python3 >/dev/null 2>&1 && ! python3 -c "import lcm" 2>/dev/null; then
  python3 -m pip install --quiet lcm >/dev/null 2>&1 || echo "wham: Python lcm package not installed; its test will be skipped" >&2
fi
