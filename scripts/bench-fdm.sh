#!/usr/bin/env bash
# Benchmarks the JSBSim wrapper: (a) C++ Run() loop, (b) Rust loop through
# handles, (c) Rust loop by name, side by side in one run.
#   scripts/bench-fdm.sh [model] [chunk] [rounds] [root]
# Output is printed and kept in results/bench-fdm.txt (written atomically).
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p results
tmp=$(mktemp results/.bench-fdm.XXXXXX)
trap 'rm -f "$tmp"' EXIT
cargo run --release --example bench_fdm -- "$@" | tee "$tmp"
{ echo "# $(date -u +%Y-%m-%dT%H:%M:%SZ) $(uname -m) $(nproc) CPUs: cargo run --release --example bench_fdm -- $*"; cat "$tmp"; } > "$tmp.2"
mv "$tmp.2" results/bench-fdm.txt
