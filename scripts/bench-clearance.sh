#!/usr/bin/env bash
# Clearance benchmark (issue 24, item 4): the dense grid's worst measured
# delay margin and upper gain margin over a box of dispersions on the JSBSim
# aircraft, against a worst-case search (CMA-ES) of the same box with a
# fraction of the grid's runs, over several seeds, side by side in one run.
# Usage:
#   scripts/bench-clearance.sh [OUT] [extra bench_clearance flags]
# The full goal: 4 axes x 5 points (625 runs), 10 seeds, 5 % of the grid:
#   scripts/bench-clearance.sh target/bench-clearance --points 5 --seeds 10 --fraction 0.05
# A smaller run (the scale of docs/findings/2026-12-24-clearance-search.md):
#   scripts/bench-clearance.sh target/bench-clearance-small --axes speed_m_s,delay_s,cg_pct --points 5 --seeds 3 --fraction 0.2
# Methods side by side on one grid (docs/findings/2026-12-25-clearance-bayesian.md):
#   scripts/bench-clearance.sh OUT --points 5 --seeds 10 --fraction 0.05 --method bayesian
#   (also --method cmaes [--start vertices], --method random; --objectives col:tol,...)
# The grid and each search are resumable folders under OUT: an interrupted
# benchmark run again continues where it stopped.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-target/bench-clearance}"
shift || true
cargo run --release --example bench_clearance -- --out "$out" "$@"
