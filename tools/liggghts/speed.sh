#!/usr/bin/env bash
# Speed sitting: LIGGGHTS and siloscope's DEM back to back on spheres-200-30, then
# wheat-200-30 (cg 1.4, 90° wedge). Each measures particle-steps per second over the first 0.4 s
# (wheat 0.3 s) of discharge, after the same filling and storage. LIGGGHTS runs with its deck's
# skin (0.4 r) and with siloscope's sphere skin (0.8 r); on 2 processes with LIGGGHTS' own processor
# grid (it splits the tall box in z) and with 2 1 1 (split across the silo, balanced).
# Usage (from the repository root): tools/liggghts/speed.sh > speed.log
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -p siloscope-solvers --example dem_validate
bin=target/release/examples/dem_validate
P=presets/spheres-200-30.toml
load() { echo "  [$(date -u +%T) load $(cut -d' ' -f1-3 /proc/loadavg)]"; }
lg() { # nproc skin_r label [processor grid]
  local out; out=$(mktemp -d)
  tools/liggghts/run.sh $P "$out/lg" "$1" --settle-s 0.8 --discharge-s 0.4 --skin-r "$2" --grid "${4:-* * *}"
  python3 tools/liggghts/analyse.py "$out/lg/log.liggghts" $P --window 0:0.4 | tail -1 | sed "s/^/$3: /"
}
load
lg 1 0.4 "LIGGGHTS 1 proc, skin 0.4 r"
load
$bin spheres-200-30 --resolution fine --threads 1 --bench 0.4 | grep bench | sed 's/^/siloscope 1 thread: /'
load
$bin spheres-200-30 --resolution fine --threads 2 --bench 0.4 | grep bench | sed 's/^/siloscope 2 threads: /'
load
lg 2 0.4 "LIGGGHTS 2 procs, skin 0.4 r, grid chosen by LIGGGHTS (1 1 2)"
load
lg 2 0.4 "LIGGGHTS 2 procs, skin 0.4 r, grid 2 1 1" "2 1 1"
load
lg 1 0.8 "LIGGGHTS 1 proc, skin 0.8 r"
load
$bin wheat-200-30 --cg 1.4 --sector 90 --threads 1 --bench 0.3 | grep bench | sed 's/^/wheat-200-30 1 thread: /'
load
$bin wheat-200-30 --cg 1.4 --sector 90 --threads 2 --bench 0.3 | grep bench | sed 's/^/wheat-200-30 2 threads: /'
load
