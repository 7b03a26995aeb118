#!/usr/bin/env bash
# Runs LIGGGHTS (Debian package `liggghts`) on a siloscope preset and extracts the discharge curve.
# Usage: tools/liggghts/run.sh PRESET.toml OUTDIR [NPROC]
#   then: python3 tools/liggghts/analyse.py OUTDIR/log.liggghts
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
preset="$1"; out="$2"; np="${3:-1}"
mkdir -p "$out"
python3 "$here/make_deck.py" "$preset" "$out" "${@:4}"
cd "$out"
if [ "$np" = 1 ]; then
  /usr/bin/time -v liggghts -in in.silo -log log.liggghts -screen screen.txt 2> time.txt
else
  /usr/bin/time -v mpirun --allow-run-as-root -np "$np" liggghts -in in.silo -log log.liggghts -screen screen.txt 2> time.txt
fi
