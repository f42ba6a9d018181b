#!/usr/bin/env bash
# A portable Debian package: a Release build without -march=native (the x86-64 baseline: SSE2
# packs of 2, the scalar touch test and neighbour scan) and its twin built for x86-64-v4
# (AVX-512), which the installed chutelab starts in its place on a CPU that has AVX-512
# (CHUTELAB_KERNELS=portable keeps the baseline); then cpack -G DEB, and the package checked
# (tests/install/test_package.sh: contents, Depends, --version, check and a short run with each build).
# Usage: bash scripts/package.sh [BUILD_DIR]   (default build-package/); prints the .deb's path last.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build-package}"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCHUTELAB_NATIVE=OFF -DCHUTELAB_AVX512_TWIN=ON \
  -DCHUTELAB_TESTS=OFF -DCMAKE_INSTALL_PREFIX=/usr >/dev/null
cmake --build "$build" -j"$(nproc)"
rm -f "$build"/chutelab_*.deb
(cd "$build" && cpack -G DEB >/dev/null)
deb="$(ls "$build"/chutelab_*.deb)"
bash "$here/tests/install/test_package.sh" "$deb" >&2
echo "$deb"
