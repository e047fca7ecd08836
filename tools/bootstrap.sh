#!/bin/sh
# The README's first command: install what is missing, build, and run the
# main job on the default scene (or on the scene given as the argument).
set -e
cd "$(dirname "$0")/.."
tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j"$(nproc)"
SCENE=${1:-scenes/paper_hexagon.yaml}
if [ -x build/tools/wham-run ]; then
  exec build/tools/wham-run "$SCENE"
fi
exec build/tools/wham-inspect "$SCENE"
