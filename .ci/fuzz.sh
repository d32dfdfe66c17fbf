#!/usr/bin/env bash
# CI: builds the libFuzzer targets of tests/fuzz with clang (ASan + UBSan)
# and runs each for a bounded time. Fails if any target crashes, throws
# anything but scenario::InputError, breaks a checked property, leaks, runs
# out of memory or takes longer than FUZZ_TIMEOUT on one input.
# docs/robustness.md explains the targets and how to replay a finding.
#
#   .ci/fuzz.sh                      both targets, 60 s each
#   FUZZ_SECONDS=600 .ci/fuzz.sh mat one target, 10 minutes
#
# Environment:
#   FUZZ_SECONDS    run time per target [s] (default 60)
#   FUZZ_TIMEOUT    limit per input [s] (default 10)
#   FUZZ_RSS_MB     memory limit [MB] (default 2560)
#   FUZZ_BUILD_DIR  build directory (default build-fuzz); the growing corpus
#                   is kept in FUZZ_BUILD_DIR/corpus/<target> between runs
#   FUZZ_CXX, FUZZ_CC  compilers (default clang++, clang)
#   STEPLAB_MM_DIR  optional folder of Maros–Meszaros .mat files: those under
#                   4 kB are added to the MAT seeds
#   JOBS            parallel build jobs (default: number of cores)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

seconds=${FUZZ_SECONDS:-60}
timeout=${FUZZ_TIMEOUT:-10}
rss_mb=${FUZZ_RSS_MB:-2560}
build=${FUZZ_BUILD_DIR:-build-fuzz}
jobs=${JOBS:-$(nproc)}
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(scenario mat)

mkdir -p "$build"
build=$(cd "$build" && pwd)
echo "fuzz.sh: building the fuzzers in $build (log: $build/build.log)" >&2
if ! { cmake -S tests/fuzz -B "$build" -DCMAKE_CXX_COMPILER="${FUZZ_CXX:-clang++}" \
         -DCMAKE_C_COMPILER="${FUZZ_CC:-clang}" &&
       cmake --build "$build" -j "$jobs"; } >"$build/build.log" 2>&1; then
  grep -E 'error|Error' "$build/build.log" | head -40 >&2
  echo "fuzz.sh: build failed (full log: $build/build.log)" >&2
  exit 1
fi

# Seed folders per target (read-only: libFuzzer adds new inputs to the
# first corpus folder only, which is the writable one under $build).
seeds_for() {
  case $1 in
    scenario)
      echo "$root/tests/fuzz/seeds/scenario $root/examples/scenarios $root/tests/data/bad_inputs/scenario" ;;
    mat)
      local extra="$build/seeds_mat_extra"
      rm -rf "$extra" && mkdir -p "$extra"
      if [ -n "${STEPLAB_MM_DIR:-}" ] && [ -d "$STEPLAB_MM_DIR" ]; then
        find "$STEPLAB_MM_DIR" -maxdepth 1 -name '*.mat' -size -4k -exec cp {} "$extra/" \;
      fi
      find "$root/tests/data/maros_meszaros" -maxdepth 1 -name '*.mat' -size -4k \
        -exec cp {} "$extra/" \; 2>/dev/null || true
      echo "$root/tests/fuzz/seeds/mat $root/tests/data/bad_inputs/mat $extra" ;;
  esac
}
max_len_for() { case $1 in scenario) echo 4096 ;; mat) echo 16384 ;; esac; }

failed=()
for target in "${targets[@]}"; do
  exe="$build/fuzz_$target"
  [ -x "$exe" ] || { echo "fuzz.sh: no such fuzzer: $target" >&2; exit 2; }
  corpus="$build/corpus/$target"
  artifacts="$build/artifacts/$target"
  mkdir -p "$corpus" "$artifacts"
  log="$build/fuzz_$target.log"
  echo "fuzz.sh: fuzz_$target for ${seconds} s (log: $log)" >&2
  # shellcheck disable=SC2046
  if "$exe" -max_total_time="$seconds" -timeout="$timeout" -rss_limit_mb="$rss_mb" \
       -max_len="$(max_len_for "$target")" -dict="$root/tests/fuzz/$target.dict" \
       -artifact_prefix="$artifacts/" -print_final_stats=1 \
       "$corpus" $(seeds_for "$target") >"$log" 2>&1; then
    grep -E '^stat::number_of_executed_units|^stat::new_units_added' "$log" | tr '\n' ' ' >&2
    echo >&2
  else
    failed+=("$target")
    echo "fuzz.sh: fuzz_$target FAILED; the end of its log:" >&2
    grep -v '^#[0-9]' "$log" | tail -60 >&2
    for f in "$artifacts"/*; do
      [ -f "$f" ] || continue
      echo "fuzz.sh: input $f (base64):" >&2
      base64 -w 0 "$f" >&2
      echo >&2
      echo "fuzz.sh: replay: $exe $f" >&2
    done
  fi
done

if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: failed: ${failed[*]}. Add each input to tests/data/bad_inputs/ (docs/robustness.md)." >&2
  exit 1
fi
echo "fuzz.sh: all fuzzers ran ${seconds} s without a finding" >&2
