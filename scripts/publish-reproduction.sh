#!/usr/bin/env bash
# Copies the compact results of the long runs (scripts/reproduce-long.sh) into
# docs/reproduction/converged/<sweep>/: table.csv, figure.json, theta_stop.csv,
# theta_stop_fit.json, zeta.csv, plots/*.png and (profile figures) each point's profiles.csv —
# never the run folders. A sweep still running is
# collected first (`chutelab sweep --collect`: the table and figures of its finished points).
#
#   scripts/publish-reproduction.sh [BINARY]    # default build/chutelab
set -euo pipefail
ROOT=${REPRO_RUNS:-/work/repro-runs}
REPO=$(cd "$(dirname "$0")/.." && pwd)
BIN=${1:-$REPO/build/chutelab}
DEST=$REPO/docs/reproduction/converged
declare -A FILE=(
  [fig02-phase-diagram]=fig02_phase_diagram.toml [fig03-07a-theta]=fig03-07a_theta.toml
  [fig03-07b-height]=fig03-07b_height.toml [fig03-07c-stiffness]=fig03-07c_stiffness.toml
  [fig08-09-mu]=fig08-09_mu.toml [fig08-10-mu]=fig08-10_mu.toml [fig08-10-mu-k0-10]=fig08-10_mu_k0-10.toml [validation]=validation.toml
  [validation-growing]=validation_growing.toml
)
for dir in "${!FILE[@]}"; do
  [ -d "$ROOT/$dir" ] || continue
  scene=$ROOT/scenes/${FILE[$dir]}
  [ -f "$scene" ] || scene=$REPO/scenes/converged/${FILE[$dir]}
  nice "$BIN" sweep "$scene" --out "$ROOT/$dir" --collect --threads 1 || continue
  mkdir -p "$DEST/$dir/plots"
  for f in table.csv figure.json theta_stop.csv theta_stop_fit.json zeta.csv; do
    [ -f "$ROOT/$dir/$f" ] && cp "$ROOT/$dir/$f" "$DEST/$dir/"
  done
  cp "$ROOT/$dir"/plots/*.png "$DEST/$dir/plots/" 2>/dev/null || true
  # The profile figures' statements read each point's profiles.csv: those travel too (a few kB
  # each), so that the statement table can be made again on a machine without the run folders.
  case $dir in fig03-07*)
    for prof in "$ROOT/$dir"/*/profiles.csv; do
      [ -f "$prof" ] || continue
      point=$(basename "$(dirname "$prof")")
      mkdir -p "$DEST/$dir/$point" && cp "$prof" "$DEST/$dir/$point/"
    done ;;
  esac
done
# The statement and validation tables only once their sweeps have ended (a sweep's own table has
# every point; a collected one only the finished points, and verdicts from a few points mislead).
# (--collect rewrites table.csv with the finished points only, so ask the lanes' logs instead.)
done_sweep() { grep -q "end ${FILE[$1]}: exit code [01]$" "$ROOT"/logs/lane-*.log 2>/dev/null; }
# The statements read every sweep: each from its run folder here when it has a table, else from
# its published copy (a fresh machine keeps no run folders of earlier sessions).
ended=0
for dir in "${!FILE[@]}"; do done_sweep "$dir" && ended=1; done
if [ $ended = 1 ]; then
  VIEW=$(mktemp -d)
  trap 'rm -rf "$VIEW"' EXIT
  for dir in "${!FILE[@]}"; do
    if [ -f "$ROOT/$dir/table.csv" ]; then ln -s "$ROOT/$dir" "$VIEW/$dir"
    elif [ -f "$DEST/$dir/table.csv" ]; then ln -s "$DEST/$dir" "$VIEW/$dir"; fi
  done
  python3 "$REPO/scripts/reproduction_check.py" "$VIEW" --layout converged > "$DEST/statements.md.tmp" &&
    mv "$DEST/statements.md.tmp" "$DEST/statements.md"
fi
for v in validation validation-growing; do
  if done_sweep $v; then
    python3 "$REPO/scripts/validation_table.py" "$ROOT/$v" > "$DEST/$v.md" || true
  fi
done
du -sh "$DEST"
