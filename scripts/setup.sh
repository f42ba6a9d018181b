#!/usr/bin/env bash
# Installs the Debian 12 packages ChuteLab needs (only those missing), then configures and
# builds in Release. Sourced by demo.sh and test.sh; usable alone: bash scripts/setup.sh [BUILD_DIR] [cmake args...]
# CHUTELAB_TARGET=chutelab builds the program only (demo.sh); unset, everything (test.sh: the tests too).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"; shift || true

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libhdf5-dev libvtk9-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  libgtest-dev libopenmpi-dev openmpi-bin
  libosmesa6-dev ffmpeg
  zlib1g-dev  # CRC-32 of checkpoint seals (io/file_seal; also pulled in by libhdf5-dev)
  libegl-dev libegl-mesa0 libgl1-mesa-dri fonts-dejavu-core  # off-screen rendering (render/)
  libcpp-httplib-dev  # HTTP of `chutelab serve` (src/classroom/lesson_server)
  chromium python3-websocket  # the browser test of the serve page (tests/browser/; skipped without chromium)
  python3  # the scripts the tests run (reproduction_check.py, creep_fit.py; the standard library only)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo_cmd=""; [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  # --no-install-recommends: the recommended paraview package would remove libvtk9-dev.
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build" -j"$(nproc)" ${CHUTELAB_TARGET:+--target "$CHUTELAB_TARGET"}
