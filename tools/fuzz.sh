#!/bin/sh
# Run one libFuzzer target for a given time:  tools/fuzz.sh TARGET SECONDS
# Targets: scene, lcp_text, lcp_siconos, msg, log (tests/fuzz/CMakeLists.txt). Builds a
# clang + libFuzzer + ASan/UBSan tree in build-fuzz/ first. New inputs go to
# build-fuzz/corpus/TARGET; crashes to build-fuzz/TARGET-crash-*; copy a crash into
# tests/fuzz/corpus/TARGET once fixed, so the ctest replay keeps it. An input
# that runs longer than 25 s is reported as a timeout-* (a hang).
set -e
cd "$(dirname "$0")/.."
T=${1:?usage: tools/fuzz.sh TARGET SECONDS}
S=${2:-600}
if ! command -v clang >/dev/null 2>&1; then
  echo "fuzz: installing clang and its libFuzzer runtime" >&2
  if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends clang libclang-rt-14-dev
fi
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DWHAM_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DWHAM_BUILD_BENCH=OFF -DBUILD_SHARED_LIBS=OFF >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target "fuzz_$T"
mkdir -p "build-fuzz/corpus/$T"
SEEDS="tests/fuzz/corpus/$T"
case "$T" in
  scene) EXTRA="scenes tests/data/scenes" ;;
  lcp_siconos) EXTRA="tests/data/lcp tests/data/mlcp" ;;
  *) EXTRA= ;;
esac
for d in $EXTRA; do [ -d "$d" ] && SEEDS="$SEEDS $d"; done
# single seed files go into the working corpus (libFuzzer takes directories)
[ "$T" = lcp_text ] && cp tests/data/lcp/*.lcp "build-fuzz/corpus/$T/"
exec build-fuzz/tests/fuzz/fuzz_"$T" -max_total_time="$S" -artifact_prefix="build-fuzz/$T-" \
  -timeout=25 -print_final_stats=1 "build-fuzz/corpus/$T" $SEEDS
