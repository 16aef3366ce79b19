#!/usr/bin/env bash
# Campaign benchmark: flights/s and plant steps/s with 1 and 2 threads
# (parallel efficiency), and the per-step overhead of autopilot + loop break
# (+ FFI for JSBSim) against the raw plant loop. Usage:
#   scripts/bench-campaign.sh [linear|identified|physical]
set -euo pipefail
cd "$(dirname "$0")/.."
plant="${1:-identified}"
cargo run --release --example bench_campaign -- --plant "$plant" --threads-max 2
