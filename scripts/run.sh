#!/usr/bin/env bash
# The main job on the embedded default world: build; hang the robot from its branch for 10 s; then
# let it learn over-hand brachiation to the next branch (ES baseline), then side-hand along three
# branches (the default Newton-Raphson learner).
# Recordings, a 3D replay page, strobe pictures, plots, CSV and JSON go to out/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh"
mkdir -p "$root/out"
mloco="$root/build/bin/mloco"
status=0
"$mloco" sim --start hang --hands both --duration 10 --record "$root/out/hang.bin" "$@" || status=$?
if [ -f "$root/out/hang.bin" ]; then
  "$mloco" replay "$root/out/hang.bin" --html "$root/out/hang.html" --strobe "$root/out/hang.png"
fi
echo
# Over-hand with the ES baseline: since the motors obey their speed limits the default Newton
# learner does not find the over-hand catch in the default world yet (docs/brachiation.md).
"$mloco" brachiate --style overhand --method es --out "$root/out/brachiation" || status=$?
echo
"$mloco" brachiate --style sidehand --branches 3 --out "$root/out/sidehand" || status=$?
exit "$status"
