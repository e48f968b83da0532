#!/usr/bin/env bash
# The accuracy table of docs/fill-methods.md: every method and auto on punched gaps of 10, 20, 50 and
# 100 frames in the real walking trials of ../shared/data, with one marker missing at a time and with
# 3 neighbouring markers missing together (--simultaneous 3), then summarised by eval_summary.py.
# usage: scripts/fill_accuracy.sh [BUILD_DIR] [OUT_DIR] [GAPS_PER_LENGTH]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build/release}
OUT=${2:-build/accuracy}
GAPS=${3:-10}
SHARED=../shared/data
mkdir -p "$OUT"
TRIALS=(btkdata/PiG/PiG_Motion-FlatFoot-Hole.c3d btkdata/PiG/PiG_Motion3_FF.c3d btkdata/others/Gait.c3d
        cmu-walk/07_01.c3d kineticstoolkit/walkingOptiTrack.c3d
        pycgm-sampledata/Movement_trial.c3d opensim-trc/motion_capture_walk.trc)
METHODS=$("$BUILD/app/trajfill-cli" methods | awk '/^[a-z0-9-]+ /{print $1}' | grep -vx -e auto -e lagrange | paste -sd, -)
KS=${KS:-1 3}
for k in $KS; do
  for t in "${TRIALS[@]}"; do
    name=$(basename "${t%.*}")
    "$BUILD/app/trajfill-cli" evaluate "$SHARED/$t" --gap-lengths 10,20,50,100 --gaps-per-length "$GAPS" \
      --methods "$METHODS,auto" --simultaneous "$k" --csv "$OUT/$name-k$k.csv" > "$OUT/$name-k$k.txt" 2>&1 || true
  done
  python3 scripts/eval_summary.py "$OUT"/*-k$k.csv > "$OUT/summary-k$k.txt"
done
cat "$OUT"/summary-k*.txt
