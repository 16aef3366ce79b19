#!/usr/bin/env bash
# The seeded model family of issue 20 (aircraft::family: a Latin hypercube
# over short-period frequency, damping, trim speed, zero and delay, the
# zero's sign alternating), each member matched to an aircraft and flown for
# its nominal margins; one Markdown row per member, rewritten as each member
# completes. Usage: scripts/vehicle-family.sh [SEED] [N] [OUT.md]
set -euo pipefail
cd "$(dirname "$0")/.."
seed=${1:-20}
n=${2:-24}
out=${3:-results/vehicle-family.md}
cargo run --release --quiet -- vehicle-family --seed "$seed" --members "$n" --out "$out"
echo "wrote $out"
