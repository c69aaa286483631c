#!/usr/bin/env bash
# The main job on the embedded default world: build, then simulate the robot hanging from its
# branch for 10 s, and write the recording, a 3D replay page and a stroboscopic picture to out/.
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
exit "$status"
