#!/usr/bin/env bash
# Benchmarks the identification of a 10-minute 250 Hz log (issue 25; goal:
# at most 1 s from the CSV file to the model; see examples/bench_identify.rs).
#   scripts/bench-identify.sh [rounds]
# Output is printed and kept in results/bench-identify.txt (written atomically).
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p results
tmp=$(mktemp results/.bench-identify.XXXXXX)
trap 'rm -f "$tmp" "$tmp.2"' EXIT
cargo run --release --example bench_identify -- "$@" | tee "$tmp"
{ echo "# $(date -u +%Y-%m-%dT%H:%M:%SZ) $(uname -m) $(nproc) CPUs: cargo run --release --example bench_identify -- $*"; cat "$tmp"; } > "$tmp.2"
mv "$tmp.2" results/bench-identify.txt
