#!/usr/bin/env bash
# The detector's matrix-pencil fit (examples/bench_fit_modes.rs): the
# randomized subspace (the default) and the full SVD side by side in one run,
# at 50 Hz and 25 Hz, at three noise levels; writes results/bench-fit-modes.md.
# Usage: scripts/bench-fit-modes.sh [OUT.md]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/bench-fit-modes.md}
cargo build --release --quiet --example bench_fit_modes
{
  echo "# The matrix-pencil fit: randomized subspace against the full SVD"
  echo
  echo "Written by \`scripts/bench-fit-modes.sh\` on $(date -u +%Y-%m-%d) ($(nproc) CPUs, $(uname -m))."
  echo "The record: two channels over 9.5 s (the detector's window of a 10 s probe), six"
  echo "damped modes from 0.6 to 30 rad/s and a constant; \"slowest mode\" is the 0.6 rad/s"
  echo "mode's growth rate (true value -0.1 1/s)."
  for noise in 0 1e-6 1e-3; do
    echo
    echo "## Noise $noise"
    echo
    target/release/examples/bench_fit_modes "$noise"
  done
} > "$out"
echo "wrote $out"
