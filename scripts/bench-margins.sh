#!/usr/bin/env bash
# Margin-measurement benchmark: probe flights and plant steps per run for the
# confirm search (with and without the disk margin) against bisection, their
# agreement with each other and with the exact sampled-data prediction, and
# (with --convergence) the nonlinear margins at JSBSim rates 1000/600/400/200 Hz.
# Usage: scripts/bench-margins.sh [--stride N] [--convergence]
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release --example bench_margins -- "$@"
