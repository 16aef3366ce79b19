#!/usr/bin/env bash
# Benchmarks of the linear half (issue 2). Run from the repository root:
#   scripts/bench-linear.sh
# Prints per-primitive timings (median and min of repeated runs, side by side
# in one process) and, once the design side lands, Table 1 + Table 2 end to end.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== LTI primitives (examples/bench_lti.rs) =="
cargo run --release --quiet --example bench_lti

# ---- BEGIN design: Table 1 + Table 2 end-to-end timing (owned by the design helper) ----
echo "== Design: Table 1 + Table 2 end to end (examples/bench_design.rs) =="
cargo run --release --quiet --example bench_design
# ---- END design ----
