#!/usr/bin/env bash
# The main job: build; the supervisor plans a route across the embedded default world from west to
# east and traverses it in one physics episode (four limbs round the narrow passage, up onto a
# branch, brachiation over the river, down again and over the rocks); then across
# worlds/gate_course.yaml (rocks on four limbs, a gate only the biped fits through on two, then four
# again); hang the robot from its branch of the embedded default world for 10 s; learn side-hand and
# over-hand brachiation to the next branch; knuckle-walk as a quadruped across the default world's
# rocks; walk 3 m as a biped on flat ground (worlds/flat.yaml); change from biped to quadruped.
# Recordings, 3D replay pages, strobe pictures, plots, CSV and JSON go to out/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh"
mkdir -p "$root/out"
mloco="$root/build/bin/mloco"
status=0
"$mloco" traverse --from -7,0 --to 7,0 --out "$root/out/traverse" || status=$?
echo
"$mloco" traverse --world "$root/worlds/gate_course.yaml" --from 0,0 --to 12,0 --out "$root/out/traverse_gate" || status=$?
echo
"$mloco" sim --start hang --hands both --duration 10 --record "$root/out/hang.bin" "$@" || status=$?
if [ -f "$root/out/hang.bin" ]; then
  "$mloco" replay "$root/out/hang.bin" --html "$root/out/hang.html" --strobe "$root/out/hang.png"
fi
echo
"$mloco" brachiate --style sidehand --out "$root/out/brachiation" || status=$?
echo
"$mloco" brachiate --style overhand --out "$root/out/brachiation_overhand" || status=$?
echo
"$mloco" walk --mode quadruped --start 2.6,0 --to 6.3,0 --out "$root/out/quadruped" || status=$?
echo
"$mloco" walk --mode biped --world "$root/worlds/flat.yaml" --distance 3 --out "$root/out/biped" || status=$?
echo
"$mloco" transition --from biped --to quadruped --out "$root/out/transition" || status=$?
exit "$status"
