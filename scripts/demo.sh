#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, runs the default demo.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/scripts/setup.sh" "$here/build"
cd "$here"
exec "$here/build/chutelab" demo "$@"
