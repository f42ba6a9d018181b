#!/usr/bin/env bash
# The long reproduction runs at the fast fidelity (chains + adaptive stopping, scenes/converged/),
# started in the background, niced, so that they survive the shell that started them; rerunning
# this script resumes them where they stopped (a sweep skips its finished points and resumes an
# interrupted one from its checkpoint; docs/sweeps.md). docs/reproduction.md says what they make.
#
#   scripts/reproduce-long.sh --install   # copy build/chutelab and scenes/converged/ to $ROOT, then start
#   scripts/reproduce-long.sh             # (re)start the lanes that are not running
#   scripts/reproduce-long.sh --status    # what each lane is doing
#   scripts/reproduce-long.sh --stop      # SIGTERM to the sweeps: runs checkpoint and stop
#
# Two lanes (one per core of the development machine), each running its sweeps one after the
# other, ordered by cost against value so that whole figures come out early. A lane holds a lock:
# a second start of the same lane does nothing. The runs use copies, $ROOT/bin/chutelab and the
# sweep files in $ROOT/scenes/, so rebuilding or editing the checkout does not disturb them;
# replace them only after --stop (a running sweep starts each new point from its binary's path;
# a sweep file edited after its points ran reruns them). --add-scenes copies sweep files that
# are not there yet (safe while the lanes run).
set -u
ROOT=${REPRO_RUNS:-/work/repro-runs}
REPO=$(cd "$(dirname "$0")/.." && pwd)
SCENES=$ROOT/scenes
BIN=$ROOT/bin/chutelab
mkdir -p "$ROOT/bin" "$ROOT/logs"

# Each entry: sweep file, folder, and optionally the sweep's --jobs (default 1). Lane A runs at
# autogroup nice 5, lane B at 8 (`nice` alone does not reach across sessions where the kernel
# groups processes by session, as on the development machine): when the machine is busy, the
# μ figures come first. Two entries may share a folder only in the same lane.
# Only what is not yet published under docs/reproduction/converged/ is listed; the published
# sweeps (fig08-09_mu.toml, validation.toml, fig02_phase_diagram.toml, done 2026-12-19/22;
# fig03-07b_height.toml, fig03-07c_stiffness.toml, done 2026-12-24)
# come back by adding their entries again, or with `chutelab reproduce`, which runs every figure.
# lane A: the angle chain at H = 50 (Figs. 3-7 (a), ~1.9 h of CPU), then Fig. 10's chains
# (H = 20: 2,530 flowing grains, ~0.30 CPU s per τ at k0/100)
LANE_A=(
  "fig03-07a_theta.toml fig03-07a-theta"          # H = 50, chain 26° down to 21°
  "fig08-10_mu.toml fig08-10-mu 2"      # Fig. 10: a chain per angle (27.5°, 24°, 26°), forking at 0.5
)
# lane B: the validation of the growing trend window, then k0/10
LANE_B=(
  "validation_growing.toml validation-growing"  # the growing trend window, the 3 runs near θ_stop
  "fig08-10_mu_k0-10.toml fig08-10-mu-k0-10 2"  # Figs. 8-10 at 27.5° at k0/10 (~2.5x the cost per τ)
)

run_lane() {  # name, nice level, then "file folder [jobs]" entries
  local name=$1 level=$2
  shift 2
  # The lane's own session is its scheduling group: its nice level is the group's, and plain
  # nice as well, where the kernel has no autogroups.
  echo "$level" > /proc/self/autogroup 2>/dev/null || true
  renice -n "$level" -p $$ >/dev/null
  exec 9>"$ROOT/lane-$name.lock"
  flock -n 9 || { echo "lane $name is running already"; return 0; }
  for entry in "$@"; do
    set -- $entry
    local file=$1 out=$2 jobs=${3:-1}
    [ -f "$SCENES/$file" ] || { echo "$(date -u +%FT%TZ) skip $file (not in this checkout)"; continue; }
    echo "$(date -u +%FT%TZ) start $file -> $ROOT/$out"
    "$BIN" sweep "$SCENES/$file" --out "$ROOT/$out" --jobs "$jobs" --threads 1 --quiet
    local rc=$?
    echo "$(date -u +%FT%TZ) end $file: exit code $rc"
    [ $rc -eq 3 ] && { echo "interrupted: rerun scripts/reproduce-long.sh to continue"; return 3; }
  done
  echo "$(date -u +%FT%TZ) lane $name finished"
}

case "${1:-}" in
  --install)
    [ -x "$REPO/build/chutelab" ] || { echo "error: $REPO/build/chutelab is not built" >&2; exit 2; }
    if pgrep -f "$BIN sweep" >/dev/null; then
      echo "error: sweeps are running from $BIN; stop them first (--stop)" >&2
      exit 2
    fi
    install -m 755 "$REPO/build/chutelab" "$BIN.tmp" && mv "$BIN.tmp" "$BIN"
    mkdir -p "$SCENES" "$ROOT/scripts" && cp "$REPO"/scenes/converged/*.toml "$SCENES/"
    cp "$REPO"/scripts/reproduction_check.py "$REPO"/scripts/validation_table.py "$ROOT/scripts/"
    git -C "$REPO" rev-parse HEAD > "$ROOT/bin/COMMIT"
    echo "installed $BIN and $SCENES from $(cat "$ROOT/bin/COMMIT")"
    ;;
  --add-scenes)
    mkdir -p "$SCENES" && cp -n "$REPO"/scenes/converged/*.toml "$SCENES/"
    ls "$SCENES"
    exit 0
    ;;
  --status)
    for l in A B; do
      echo "== lane $l"
      tail -n 3 "$ROOT/logs/lane-$l.log" 2>/dev/null
    done
    pgrep -af "$BIN run" | sed 's/ --set / /g' | cut -c1-200
    exit 0
    ;;
  --stop)
    pkill -TERM -f "$BIN sweep" && echo "sent SIGTERM to the sweeps; they checkpoint their runs and exit"
    exit 0
    ;;
  "") ;;
  *) echo "usage: $0 [--install|--add-scenes|--status|--stop]" >&2; exit 2 ;;
esac
[ -x "$BIN" ] || { echo "error: no $BIN: run $0 --install first" >&2; exit 2; }
export -f run_lane
export ROOT SCENES BIN
setsid nohup bash -c "$(declare -p LANE_A); run_lane A 5 \"\${LANE_A[@]}\"" >>"$ROOT/logs/lane-A.log" 2>&1 </dev/null &
setsid nohup bash -c "$(declare -p LANE_B); run_lane B 8 \"\${LANE_B[@]}\"" >>"$ROOT/logs/lane-B.log" 2>&1 </dev/null &
echo "lanes started (logs: $ROOT/logs/lane-A.log, lane-B.log; sweeps under $ROOT)"
