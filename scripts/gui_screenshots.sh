#!/usr/bin/env bash
# The window's screenshots from real runs (screenshots/gui-*.png):
# - gui-fem-classroom.png, gui-dem-classroom.png, gui-compare-classroom.png, gui-whatif-corn.png: drawn by egui_kittest with
#   wgpu (a software adapter is enough: Debian's mesa-vulkan-drivers + libvulkan1, or Mesa's GL);
# - gui-window-xvfb-fem.png: the real eframe window under Xvfb (needs xvfb, xdotool, imagemagick),
#   the classroom silo on the FEM rung with the insert switched on (key i), 12 s after.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-screenshots}
cargo run --release -p siloscope-ui --features gui --example gui_screenshots -- "$out"
if command -v Xvfb >/dev/null && command -v xdotool >/dev/null && command -v import >/dev/null; then
    cargo build --release --features gui
    Xvfb :99 -screen 0 1280x820x24 -nolisten tcp & xvfb=$!
    sleep 2
    DISPLAY=:99 XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} ./target/release/siloscope gui --preset classroom --rung fem & app=$!
    sleep 10
    w=$(DISPLAY=:99 xdotool search --name siloscope | head -1)
    DISPLAY=:99 xdotool windowfocus "$w" mousemove 640 400 key i
    sleep 12
    DISPLAY=:99 import -window root "$out/gui-window-xvfb-fem.png"
    kill "$app" "$xvfb"
fi
