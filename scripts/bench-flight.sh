#!/usr/bin/env bash
# Benchmarks one closed-loop 10 s flight against the raw JSBSim loop on the
# same aircraft, side by side in one run (see examples/bench_flight.rs).
#   scripts/bench-flight.sh [rounds]
# Output is printed and kept in results/bench-flight.txt (written atomically).
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p results
tmp=$(mktemp results/.bench-flight.XXXXXX)
trap 'rm -f "$tmp" "$tmp.2"' EXIT
cargo run --release --example bench_flight -- "$@" | tee "$tmp"
{ echo "# $(date -u +%Y-%m-%dT%H:%M:%SZ) $(uname -m) $(nproc) CPUs: cargo run --release --example bench_flight -- $*"; cat "$tmp"; } > "$tmp.2"
mv "$tmp.2" results/bench-flight.txt
