#!/usr/bin/env bash
# Regenerates jsbsim-sys/src/bindings.rs from jsbsim-sys/shim/jsbsim_shim.h
# with bindgen (needs libclang: `apt-get install libclang-dev`).
#   scripts/gen-bindings.sh          rewrite the committed bindings
#   scripts/gen-bindings.sh --check  fail when the committed bindings are stale
set -euo pipefail
cd "$(dirname "$0")/.."

out_dir=$(cargo build -p jsbsim-sys --features buildtime-bindgen --message-format=json 2>/dev/null |
  python3 -c '
import json, sys
for line in sys.stdin:
    try:
        m = json.loads(line)
    except ValueError:
        continue
    if m.get("reason") == "build-script-executed" and m.get("package_id", "").find("jsbsim-sys") >= 0:
        print(m["out_dir"])
')
if [ -z "$out_dir" ] || [ ! -f "$out_dir/bindings.rs" ]; then
  echo "gen-bindings: bindgen did not run; rerun: cargo build -p jsbsim-sys --features buildtime-bindgen" >&2
  exit 1
fi
if [ "${1:-}" = "--check" ]; then
  if ! diff -u jsbsim-sys/src/bindings.rs "$out_dir/bindings.rs"; then
    echo "gen-bindings: jsbsim-sys/src/bindings.rs is stale; run scripts/gen-bindings.sh" >&2
    exit 1
  fi
  echo "gen-bindings: committed bindings are current"
else
  cp "$out_dir/bindings.rs" jsbsim-sys/src/bindings.rs
  echo "gen-bindings: wrote jsbsim-sys/src/bindings.rs"
fi
