#!/usr/bin/env bash
# The main job on the embedded default world: build, then simulate the robot hanging from its
# branch and write a report, a recording and pictures to out/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh"
mkdir -p "$root/out"
"$root/build/bin/mloco" sim --start hang --duration 10 "$@"
