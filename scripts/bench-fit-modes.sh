#!/usr/bin/env bash
# The detector's matrix-pencil fit at 50 Hz and 25 Hz, side by side in one
# run (examples/bench_fit_modes.rs). Usage: scripts/bench-fit-modes.sh [NOISE]
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release --quiet --example bench_fit_modes -- "$@"
