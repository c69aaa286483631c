#!/usr/bin/env bash
# Fuzz smoke job: builds the libFuzzer harnesses (fuzz/*_fuzzer.cpp, clang with ASan + UBSan) into
# build-fuzz/ and runs each for SECONDS (default 20) on a scratch copy of its seed corpus
# (fuzz/corpus/NAME/). A crash, leak, timeout or out-of-memory fails the job and leaves the input in
# build-fuzz/findings/; add it to tests/data/bad/ with a MANIFEST line once fixed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-20}"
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
  echo "fuzzing $name for $seconds s"
  "$build/bin/mloco_${name}_fuzzer" "$work" -seed=1 -max_total_time="$seconds" -max_len=65536 -timeout=10 \
    -rss_limit_mb=2048 -artifact_prefix="$build/findings/${name}-" -print_final_stats=1 \
    >"$build/${name}.log" 2>&1 || { status=1; tail -40 "$build/${name}.log"; }
  grep -E "^stat::number_of_executed_units|^#[0-9]+.*DONE" "$build/${name}.log" | tail -2 || true
done
exit "$status"
