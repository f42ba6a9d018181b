#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs the whole GoogleTest
# suite through ctest. --sanitize builds and runs it under ASan + UBSan in build-sanitize/.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build"; extra=()
if [ "${1:-}" = "--sanitize" ]; then
  build="$here/build-sanitize"; extra=(-DCHUTELAB_SANITIZE=ON)
  export ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi
bash "$here/scripts/setup.sh" "$build" "${extra[@]}"
cd "$build"
ctest --output-on-failure -j2 --timeout 900
