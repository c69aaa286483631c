#!/usr/bin/env bash
# Fuzzing the input readers: builds the libFuzzer harnesses (fuzz/*_fuzzer.cpp, clang with ASan +
# UBSan) into build-fuzz/ and runs them.
#   bash scripts/fuzz.sh                  CI: every input of each harness's corpus (fuzz/corpus/
#                                         NAME/: seeds and every earlier finding) once, which is
#                                         deterministic and gates (a crash, leak or timeout fails);
#                                         then a 10 s search per harness for new findings, which
#                                         reports them loudly but does not gate: its mutations
#                                         follow each run's coverage and corpus order, which differ
#                                         between machines, so the same commit may find or not.
#   bash scripts/fuzz.sh --explore [S]    the search alone, S seconds per harness (60); fails on a
#                                         finding.
# A finding is left in build-fuzz/findings/: fix it and add it to fuzz/corpus/NAME/ (and to
# tests/data/bad/ with a MANIFEST line).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mode="ci"
seconds=60
if [ "${1:-}" = "--explore" ]; then
  mode="explore"
  seconds="${2:-60}"
elif [ -n "${1:-}" ]; then
  echo "usage: scripts/fuzz.sh [--explore [SECONDS]]" >&2
  exit 2
fi
jobs="${MLOCO_JOBS:-$(nproc)}"
build="$root/build-fuzz"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMLOCO_FUZZ=ON >/dev/null
cmake --build "$build" -j "$jobs" --target mloco_urdf_fuzzer mloco_world_fuzzer mloco_recording_fuzzer
mkdir -p "$build/findings"
export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0"
status=0
for name in urdf world recording; do
  work="$build/corpus/$name"
  rm -rf "$work" && mkdir -p "$work"
  cp "$root/fuzz/corpus/$name/"* "$work/"
  common=(-max_len=65536 -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$build/findings/${name}-"
          -print_final_stats=1)
  if [ "$mode" = "ci" ]; then
    echo "fuzz corpus of $name: $(ls "$work" | wc -l) inputs"
    "$build/bin/mloco_${name}_fuzzer" "${common[@]}" -runs=0 "$work" >"$build/${name}.log" 2>&1 ||
      { status=1; tail -60 "$build/${name}.log"; }
    echo "searching $name for 10 s (reported, not gating)"
    "$build/bin/mloco_${name}_fuzzer" "${common[@]}" -seed=1 -max_total_time=10 "$work" \
      >"$build/${name}-search.log" 2>&1 ||
      { echo "FINDING (not gating) in the $name search, input in $build/findings/:"; tail -60 "$build/${name}-search.log"; }
  else
    echo "fuzzing $name for $seconds s"
    "$build/bin/mloco_${name}_fuzzer" "${common[@]}" -max_total_time="$seconds" "$work" \
      >"$build/${name}.log" 2>&1 || { status=1; tail -60 "$build/${name}.log"; }
  fi
  grep -E "^stat::number_of_executed_units|^#[0-9]+.*(DONE|INITED)" "$build/${name}.log" | tail -2 || true
done
exit "$status"
