#!/bin/sh
# Regenerates the README's TUI screenshots from real runs of the app (engine thread included),
# drawn from ratatui's TestBackend buffer with its colours (see examples/screenshot.rs).
set -e
cd "$(dirname "$0")/.."
cargo run --release --example screenshot -- --preset classroom --size 120x40 \
    --keys i,Up,Up,Up --out screenshots/tui-classroom.png
cargo run --release --example screenshot -- --preset edinburgh-flat --size 120x40 \
    --keys i,Up,Up,Up,Up,Up,Up,Right,Right --out screenshots/tui-edinburgh-insert.png
cargo run --release --example screenshot -- --preset classroom --rung fem --size 120x40 \
    --run-s 2 --out screenshots/tui-classroom-fem.png
cargo run --release --example screenshot -- --preset tools/liggghts/results/imported/classroom-insert.toml \
    --rung fem --run-s 0 --size 120x40 --keys w \
    --reference tools/liggghts/results/imported/classroom-insert-np1 --out screenshots/tui-whatif-classroom-insert.png
cargo run --release --example screenshot -- --preset classroom --rung fem --size 140x40 \
    --keys c --run-s 8 --out screenshots/tui-compare-classroom.png
