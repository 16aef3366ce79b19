#!/usr/bin/env bash
# The c182's and the T-6's nominal IMC-i margins measured in the nonlinear
# loop at the model's delay and with 50 ms added, beside the exact
# sampled-data boundary of their own linearisation (ls_*), at the rule's
# JSBSim rate and at 8 times it. Prints one Markdown table.
#   scripts/margins-existing-aircraft.sh [BINARY]   (default: target/release/imcpitch)
# Issue 26's before/after table: run it with the binary of each revision.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-target/release/imcpitch}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "| aircraft | JSBSim Hz | delay s | DM nl s | DM exact s | GM nl dB | GM exact dB | margins status |"
echo "|---|---|---|---|---|---|---|---|"
# name, vehicle, model delay, rule's JSBSim rate, autopilot rate
for row in "c182 vehicles/c182.toml 0.005 500 100" "t6texan2 vehicles/t6texan2.toml 0.01 200 50"; do
  read -r name file d0 rate ap <<<"$row"
  for mult in 1 8; do
    hz=$((rate * mult))
    d1=$(python3 -c "print($d0 + 0.05)")
    cat >"$work/$name-$hz.toml" <<SPEC
name = "$name-$hz"
vehicle = "$(pwd)/$file"
seed = 1
sampling = "grid"
schemes = ["imc-i"]
plants = ["aircraft"]
[flight]
scenario = "small"
duration_s = 10.0
autopilot_rate_hz = $ap.0
jsbsim_rate_hz = $hz.0
throttle = "hold-trim"
[dispersions]
speed_m_s = $(grep '^speed_m_s' "$file" | grep -o '[0-9.]*')
delay_s = { values = [$d0, $d1] }
[margins]
enabled = true
disk = false
max_extra_delay_s = 1.0
SPEC
    "$bin" campaign "$work/$name-$hz.toml" --out "$work/out-$name-$hz" --no-progress >/dev/null
    python3 - "$work/out-$name-$hz/runs.csv" "$name" "$hz" <<'PY'
import csv, sys
for r in csv.DictReader(open(sys.argv[1])):
    f = lambda k, n: ("%.*f" % (n, float(r[k]))) if r[k] not in ("", "NaN", "nan") else r[k]
    print(f"| {sys.argv[2]} | {sys.argv[3]} | {float(r['delay_s']):.3f} | {f('nl_dm_s', 5)} | {f('ls_dm_s', 5)} | {f('nl_gm_up_db', 3)} | {f('ls_gm_up_db', 3)} | {r['margins_status']} |")
PY
  done
done
