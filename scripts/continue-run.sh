#!/usr/bin/env bash
# Continues a finished adaptive run for a while, measuring only: the validation's `plus300`
# (scenes/converged/validation.toml) for any run folder, from its final state. Compare the two
# summaries' averages (docs/reproduction.md, "The steady_measured runs continued 300 τ").
#
#   scripts/continue-run.sh RUN_DIR OUT_DIR [DURATION=300] [BINARY=build/chutelab]
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 RUN_DIR OUT_DIR [DURATION] [BINARY]" >&2; exit 2; }
[ -d "$1" ] || { echo "error: $1: no such run folder" >&2; exit 2; }
run=$(cd "$1" && pwd) out=$2 dur=${3:-300}
bin=${4:-$(cd "$(dirname "$0")/.." && pwd)/build/chutelab}
for f in scene.toml final_state.h5; do
  [ -f "$run/$f" ] || { echo "error: $run/$f: not there (a finished run folder is needed)" >&2; exit 2; }
done
# The run's own scene, its stages cut to one measuring stage of DURATION from its final state.
exec "$bin" run "$run/scene.toml" -o "$out" -j 1 -q \
  -s "initial_state=\"$run/final_state.h5\"" \
  -s 'stage[0].duration=0' -s 'stage[1].duration=0' -s 'stage[1].until="duration"' -s 'stage[1].min_duration=0' \
  -s "stage[2].duration=$dur" -s 'stage[2].until="duration"' -s 'stage[2].min_duration=0' \
  -s profiles.block_time=30 -s profiles.converge_tol=0
