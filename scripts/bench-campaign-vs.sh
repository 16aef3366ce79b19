#!/usr/bin/env bash
# The default campaign (the main job, `imcpitch campaign`) flown by two
# binaries side by side in one run: OLD and NEW alternately, PAIRS times,
# each timed as a whole process with /usr/bin/time (wall, user+sys CPU,
# peak RSS); the ratio NEW/OLD per pair, and whether the two wrote the same
# runs.csv. The NEW binary's per-phase CPU line (summary.md) is kept.
# Usage:
#   scripts/bench-campaign-vs.sh OLD_BINARY [NEW_BINARY] [PAIRS] [OUT.md]
# NEW defaults to this tree's release build, PAIRS to 3, OUT to
# results/bench-campaign.md. Build an older release with
#   git worktree add /tmp/old <commit> && (cd /tmp/old && cargo build --release)
# A binary built in this tree reads this tree's aircraft/ (the paper's
# aircraft come from the source folder first): to time it with the aircraft
# of its own commit, set OLD_ROOT to a folder holding them, e.g.
#   mkdir /tmp/oldroot && git archive <commit> aircraft | tar -x -C /tmp/oldroot
set -euo pipefail
cd "$(dirname "$0")/.."
old=${1:?usage: scripts/bench-campaign-vs.sh OLD_BINARY [NEW_BINARY] [PAIRS] [OUT.md]}
new=${2:-target/release/imcpitch}
pairs=${3:-3}
out=${4:-results/bench-campaign.md}
if [ "$new" = target/release/imcpitch ]; then cargo build --release --quiet; fi
for b in "$old" "$new"; do
  [ -x "$b" ] || { echo "not an executable: $b" >&2; exit 2; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
one() { # BINARY LABEL PAIR -> "wall cpu rss_kb"
  local dir="$work/$2-$3"
  local root=()
  if [ "$2" = old ] && [ -n "${OLD_ROOT:-}" ]; then root=(env "IMCPITCH_AIRCRAFT_ROOT=$OLD_ROOT"); fi
  /usr/bin/time -f '%e %U %S %M' -o "$work/t" "${root[@]}" "$1" campaign --out "$dir" --no-progress >/dev/null 2>&1
  read -r wall user sys rss < "$work/t"
  awk -v w="$wall" -v u="$user" -v s="$sys" -v r="$rss" 'BEGIN { printf "%s %.2f %s\n", w, u + s, r }'
}
rows=""
for p in $(seq 1 "$pairs"); do
  read -r ow oc orss <<<"$(one "$old" old "$p")"
  read -r nw nc nrss <<<"$(one "$new" new "$p")"
  same=$(cmp -s "$work/old-$p/runs.csv" "$work/new-$p/runs.csv" && echo yes || echo no)
  rows+="| $p | $ow | $oc | $orss | $nw | $nc | $nrss | $(awk -v a="$nw" -v b="$ow" 'BEGIN { printf "%.3f", a / b }') | $(awk -v a="$nc" -v b="$oc" 'BEGIN { printf "%.3f", a / b }') | $same |"$'\n'
done
{
  echo "# The default campaign, old against new binary, side by side ($(date -u +%Y-%m-%d))"
  echo
  echo "Machine: $(nproc) CPUs, load average at the end $(cut -d' ' -f1-3 /proc/loadavg). Old: \`$old\`${OLD_ROOT:+ (aircraft from \`$OLD_ROOT\`)}; new: \`$new\`."
  echo
  echo "| pair | old wall s | old CPU s | old RSS kB | new wall s | new CPU s | new RSS kB | wall new/old | CPU new/old | same runs.csv |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  printf '%s' "$rows"
  echo
  echo "The new binary's own account of its time (summary.md of its last run):"
  echo
  grep -h '^This session\|CPU time of this session' "$work/new-$pairs/summary.md" | sed 's/^/> /' || true
} > "$out"
cat "$out"
