#!/usr/bin/env bash
# A portable Debian package: a Release build without -march=native (the x86-64 baseline; the
# AVX/AVX-512 kernels give way to their portable code at compile time), then cpack -G DEB.
# Usage: bash scripts/package.sh [BUILD_DIR]   (default build-package/); prints the .deb's path.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build-package}"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCHUTELAB_NATIVE=OFF -DCHUTELAB_TESTS=OFF \
  -DCMAKE_INSTALL_PREFIX=/usr >/dev/null
cmake --build "$build" -j"$(nproc)"
(cd "$build" && cpack -G DEB >/dev/null)
ls "$build"/chutelab_*.deb
