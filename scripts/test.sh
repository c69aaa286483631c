#!/usr/bin/env bash
# Builds mloco and runs the whole test suite.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh"
ctest --test-dir "$root/build" --output-on-failure -j "${MLOCO_JOBS:-$(nproc)}" "$@"
