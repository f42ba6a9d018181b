#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, runs the default classroom demo
# (scenes/demo/mu_paradox.toml, docs/demo.md) into a fresh run folder runs/demo-YYYYmmdd-HHMMSS.
# Extra arguments go to `chutelab demo` (e.g. --out DIR, --no-render, another demo file).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# The program only: the test suite (scripts/test.sh builds it) is not needed for the pictures.
CHUTELAB_TARGET=chutelab bash "$here/scripts/setup.sh" "$here/build"
cd "$here"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"  # shared machines: no spinning threads
out=()
case " $* " in
  *" --out "* | *" -o "* | *" --out="*) ;;
  *) out=(--out "runs/demo-$(date +%Y%m%d-%H%M%S)") ;;
esac
exec "$here/build/chutelab" demo "${out[@]}" "$@"
