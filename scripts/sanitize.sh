#!/usr/bin/env bash
# Builds the unit tests with AddressSanitizer + UndefinedBehaviorSanitizer into build-asan/ and runs
# them (leak checks included). Any sanitizer report fails the test that caused it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${MLOCO_JOBS:-$(nproc)}"
build="$root/build-asan"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMLOCO_SANITIZE=ON >/dev/null
cmake --build "$build" -j "$jobs" --target mloco mloco_core_tests mloco_world_tests mloco_robots_tests \
  mloco_planner_tests mloco_locomotion_tests mloco_apps_tests
# Slow physics tests, skipped here (they run in the normal build): the learning runs (the rehearsed
# ditch crossing among them) and the long brachiation episodes take minutes each under the
# sanitizers. Everything else runs, the planner and trial-runner tests included.
slow='Brachiation\.|Supervisor\.CrossesADitchByBrachiation|Styles/BrachiationVariations\.|Styles/BrachiationDivergence\.|Cli\.BrachiationWhereTheLightYawLinkDiverged|Cli\.BrachiateParameterFile|HoldThroughTheLoop\.|PlannerOracle\.|browser_replay'
skip="^(${slow})"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0"
# The CLI tests run the sanitized binary: allow it more time per bad-input case.
export MLOCO_CORPUS_SECONDS=20
ctest --test-dir "$build" -j "$jobs" --output-on-failure --timeout 600 -E "$skip"
