#!/bin/bash
# Time from launching the TUI in a tmux pane to its first frame being on screen.
# Usage: scripts/first_frame.sh ./target/release/siloscope
tmux kill-session -t ff 2>/dev/null
t0=$(date +%s.%N)
tmux new-session -d -s ff -x 120 -y 40 "$1"
while ! tmux capture-pane -t ff -p 2>/dev/null | grep -q "Beverloo"; do sleep 0.01; done
t1=$(date +%s.%N)
echo "first frame on screen after $(echo "$t1 - $t0" | bc) s"
tmux send-keys -t ff q; sleep 0.2; tmux kill-session -t ff 2>/dev/null
