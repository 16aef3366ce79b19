#!/usr/bin/env bash
# The integration's share of the nonlinear-minus-linear margins (issue 26,
# item 2): IMC-i on four catalogue aircraft at their derived rates, at the
# model's delay and 50 ms over it, and the default campaign, each with
# `[margins] rate_check = true` (every run's margins measured again at twice
# the JSBSim rate). Prints the per-run table and the default campaign's
# statistics; writes them to OUT (default docs/findings/DATE-rate-check.md's
# tables, printed to stdout when OUT is "-").
#   scripts/rate-check.sh [OUT]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:--}
cargo build --release --bin imcpitch
bin=target/release/imcpitch
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for v in c182 t6texan2 t37 dhc6; do
  "$bin" derive-model --vehicle "vehicles/$v.toml" --no-rate-convergence --out "$work/$v-derived.toml" > /dev/null
  d=$(sed -n 's/^delay_s = \([0-9.e-]*\).*/\1/p' "$work/$v-derived.toml" | head -1)
  d1=$(python3 -c "print(round($d + 0.05, 6))")
  echo "$v $(sed -n 's/^integration_hz = \([0-9.]*\).*/\1/p' "$work/$v-derived.toml")" >> "$work/rates.txt"
  cat > "$work/$v.toml" <<SPEC
name = "rate-$v"
vehicle = "$PWD/vehicles/$v.toml"
seed = 1
sampling = "grid"
schemes = ["imc-i"]
plants = ["aircraft"]
[flight]
scenario = "small"
duration_s = 4.0
throttle = "hold-trim"
[dispersions]
delay_s = { values = [$d, $d1] }
[margins]
enabled = true
disk = false
rate_check = true
SPEC
  "$bin" campaign "$work/$v.toml" --out "$work/out-$v" -q > /dev/null
done
sed -e 's/^name = .*/name = "default-rate-check"/' -e 's/^enabled = true/enabled = true\nrate_check = true/' \
  campaigns/default.toml > "$work/default.toml"
"$bin" campaign "$work/default.toml" --out "$work/out-default" -q > /dev/null
python3 - "$work" > "$work/table.md" <<'PY'
import csv, math, statistics as st, sys
w = sys.argv[1]
rates = dict(l.split() for l in open(f"{w}/rates.txt"))
print("| aircraft | JSBSim Hz | delay (s) | DM nl / nl2x / ls (ms) | d_ls / d_rate / d_ls2x (ms) | GM nl / nl2x / ls (dB) | d_ls / d_rate / d_ls2x (dB) |")
print("| :-- | --: | --: | :-- | :-- | :-- | :-- |")
for v in ["c182", "t6texan2", "t37", "dhc6"]:
    for r in csv.DictReader(open(f"{w}/out-{v}/runs.csv")):
        f = lambda k: float(r[k])
        gm = lambda k: "inf" if math.isinf(f(k)) else f"{f(k):.3f}"
        dgm = lambda k: "-" if not math.isfinite(f(k)) else f"{f(k):+.3f}"
        print(f"| {v} | {rates[v]} | {f('delay_s'):.3f} | {1e3*f('nl_dm_s'):.2f} / {1e3*f('nl2x_dm_s'):.2f} / {1e3*f('ls_dm_s'):.2f} | {1e3*f('d_ls_dm_s'):+.2f} / {1e3*f('d_rate_dm_s'):+.2f} / {1e3*f('d_ls2x_dm_s'):+.2f} | {gm('nl_gm_up_db')} / {gm('nl2x_gm_up_db')} / {gm('ls_gm_up_db')} | {dgm('d_ls_gm_up_db')} / {dgm('d_rate_gm_up_db')} / {dgm('d_ls2x_gm_up_db')} |")
rows = [r for r in csv.DictReader(open(f"{w}/out-default/runs.csv")) if r["margins_status"] == "measured"]
print()
print(f"Default campaign (the paper's wing, 400 Hz), {len(rows)} runs measured at both rates:")
print()
print("| column | median | min | max |")
print("| :-- | --: | --: | --: |")
for k in ["d_ls_dm_s", "d_rate_dm_s", "d_ls2x_dm_s", "d_ls_gm_up_db", "d_rate_gm_up_db", "d_ls2x_gm_up_db", "d_ls_pm_deg", "d_rate_pm_deg"]:
    s = 1e3 if k.endswith("_s") else 1.0
    u = " (ms)" if k.endswith("_s") else ""
    v = [s * float(r[k]) for r in rows if math.isfinite(float(r[k]))]
    print(f"| `{k}`{u} | {st.median(v):+.3f} | {min(v):+.3f} | {max(v):+.3f} |")
PY
if [ "$out" = - ]; then cat "$work/table.md"; else cp "$work/table.md" "$out"; fi
