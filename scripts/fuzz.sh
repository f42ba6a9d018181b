#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, -fsanitize=fuzzer,address,undefined) in build-fuzz/ and
# runs each for SECONDS (default 60). Seed corpora: tests/fuzz/corpus_<name>/ (read only);
# new inputs go to build-fuzz/corpus/<target>/, crashing inputs to build-fuzz/crashes/<target>/.
# Usage: bash scripts/fuzz.sh [SECONDS] [TARGET...]   (targets: fuzz_scene fuzz_checkpoint fuzz_state)
# Exit status: 0 when no target found a crash. Results so far: docs/reliability.md.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
secs="${1:-60}"; shift || true
targets=("$@")
[ "${#targets[@]}" -gt 0 ] || targets=(fuzz_scene fuzz_checkpoint fuzz_state)
build="$here/build-fuzz"

# clang with its sanitizer runtimes and OpenMP (Debian 12), besides what setup.sh installs.
packages=(clang libclang-rt-dev libomp-dev cmake libeigen3-dev libhdf5-dev libvtk9-dev libcli11-dev
          libtomlplusplus-dev nlohmann-json3-dev zlib1g-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo_cmd=""; [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DCHUTELAB_FUZZ=ON -DCHUTELAB_TESTS=OFF -DCHUTELAB_MPI=OFF >/dev/null
cmake --build "$build" -j"$(nproc)"

fuzz="$here/tests/fuzz"
for d in checkpoint state; do  # binary seeds are regenerated when missing (format changes)
  mkdir -p "$fuzz/corpus_$d"
done
if [ -z "$(ls -A "$fuzz/corpus_checkpoint")" ] || [ -z "$(ls -A "$fuzz/corpus_state")" ]; then
  ASAN_OPTIONS=detect_leaks=0 "$build/make_fuzz_corpus" "$fuzz/corpus_checkpoint" "$fuzz/corpus_state"
fi

scratch="/tmp"; [ -d /dev/shm ] && [ -w /dev/shm ] && scratch="/dev/shm"
status=0
for t in "${targets[@]}"; do
  seeds="$fuzz/corpus_${t#fuzz_}"
  mkdir -p "$build/corpus/$t" "$build/crashes/$t"
  extra=()
  [ "$t" = fuzz_scene ] && extra=(-dict="$fuzz/scene.dict")
  # libhdf5 keeps caches it never frees on some error paths: leaks are not findings there.
  # allocator_may_return_null: a huge request gets NULL (as from glibc), so what counts is
  # whether the caller copes with it, not the request itself.
  asan="allocator_may_return_null=1:detect_leaks=0"; [ "$t" = fuzz_scene ] && asan="detect_leaks=1"
  # The HDF5 targets run in fork mode (-fork=1 -ignore_*), so that one of libhdf5's own crashes
  # does not end the run: every crashing input is kept. The scene fuzzer runs in one process
  # (ten times the executions; its first crash ends it).
  mode=(-fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1)
  [ "$t" = fuzz_scene ] && mode=()
  echo "== $t for $secs s (seeds: ${seeds#$here/})"
  set +e
  CHUTELAB_FUZZ_TMP="$scratch" ASAN_OPTIONS="$asan" UBSAN_OPTIONS=print_stacktrace=1 \
    "$build/$t" "${mode[@]}" -print_final_stats=1 -max_total_time="$secs" \
    -timeout=20 -rss_limit_mb=2048 -max_len=65536 -artifact_prefix="$build/crashes/$t/" "${extra[@]}" \
    "$build/corpus/$t" "$seeds" >"$build/$t.log" 2>&1
  set -e
  grep -E "^#[0-9]+: cov:|^#[0-9]+ +DONE|stat::number_of_executed_units" "$build/$t.log" | tail -2 || true
  crashes=$(find "$build/crashes/$t" -type f | wc -l)
  echo "   crashing inputs kept: $crashes (in build-fuzz/crashes/$t/)"
  # Triage: where each crash happens (the first frames of its stack).
  for c in $(find "$build/crashes/$t" -type f | head -20); do
    echo "   $(basename "$c"):"
    CHUTELAB_FUZZ_TMP="$scratch" ASAN_OPTIONS="$asan" "$build/$t" "$c" 2>&1 | \
      grep -E "ERROR: |^ +#[0-9] " | head -4 | sed 's/^/      /' || true
  done
  [ "$crashes" -eq 0 ] || status=1
done
exit $status
