#!/usr/bin/env bash
# Runs every steplab benchmark and writes docs/benchmarks.md (docs/benchmarks.md,
# bench/README.md).
#
#   bench/run_benchmarks.sh [--quick] [--no-build] [--filter REGEX]
#
#   --quick        a few minutes: fewer ticks and horizons, Ipopt on a subset
#                  (also BENCH_QUICK=1)
#   --no-build     use the binaries as they are
#   --filter R     run only the binaries whose name matches R (e.g. ismpc);
#                  the report is then written from whatever JSON is there
# Environment:
#   BENCH_BUILD_DIR  Release build tree (default: build/ in the repository)
#   BENCH_OUT        the report (default: docs/benchmarks.md)
#   BENCH_SCENARIO   the scenario the QPs are recorded along (default: the
#                    seed's sagittal push)
#   JOBS             parallel build jobs (default: 2)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BENCH_BUILD_DIR:-$root/build}"
out="${BENCH_OUT:-$root/docs/benchmarks.md}"
jobs="${JOBS:-2}"
quick="${BENCH_QUICK:-0}"
do_build=1
filter=""
command="bench/run_benchmarks.sh"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) quick=1; command="$command --quick" ;;
    --no-build) do_build=0; command="$command --no-build" ;;
    --filter) filter="${2:?--filter needs a regex}"; command="$command --filter '$filter'"; shift ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) echo "run_benchmarks.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
[[ "$quick" == "0" ]] || { quick=1; [[ "$command" == *--quick* ]] || command="$command --quick"; }

if [[ "$do_build" == 1 ]]; then
  if [[ ! -f "$build/CMakeCache.txt" ]]; then
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSTEPLAB_BUILD_BENCH=ON >&2
  fi
  type="$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")"
  if [[ "$type" != "Release" ]]; then
    echo "run_benchmarks.sh: $build is a '$type' build; benchmarks need Release" \
         "(set BENCH_BUILD_DIR to a Release tree)" >&2
    exit 2
  fi
  # The benchmark targets: every executable defined under bench/.
  targets=(bench_ismpc bench_step_adapter bench_footstep_timing bench_closed_loop)
  for f in "$root"/bench/*/CMakeLists.txt; do
    while read -r t; do targets+=("$t"); done < <(sed -n 's/^add_executable(\([A-Za-z0-9_]*\).*/\1/p' "$f")
  done
  mapfile -t targets < <(printf '%s\n' "${targets[@]}" | sort -u)
  echo "run_benchmarks.sh: building ${targets[*]} in $build" >&2
  cmake --build "$build" -j "$jobs" --target "${targets[@]}" >&2
fi

results="$build/bench-results"
mkdir -p "$results"
export BENCH_QUICK="$quick"
status=0
mapfile -t binaries < <(find "$build/bench" -mindepth 2 -maxdepth 2 -type f -executable \
                          -not -path '*/CMakeFiles/*' | sort)
[[ ${#binaries[@]} -gt 0 ]] || { echo "run_benchmarks.sh: no binaries in $build/bench" >&2; exit 1; }
for bin in "${binaries[@]}"; do
  name="$(basename "$bin")"
  stem="${name#bench_}"
  if [[ -n "$filter" && ! "$name" =~ $filter ]]; then continue; fi
  echo "run_benchmarks.sh: $name (quick=$quick)" >&2
  start=$(date +%s)
  if ! "$bin" --benchmark_format=console --benchmark_out_format=json \
        --benchmark_out="$results/$stem.json.part" >&2; then
    echo "run_benchmarks.sh: $name failed" >&2
    status=1
    continue
  fi
  mv "$results/$stem.json.part" "$results/$stem.json"
  echo "run_benchmarks.sh: $name took $(( $(date +%s) - start )) s" >&2
done

mode=full; [[ "$quick" == 1 ]] && mode=quick
[[ -n "${BENCH_BUILD_DIR:-}" ]] && command="BENCH_BUILD_DIR=$BENCH_BUILD_DIR $command"
[[ -n "${BENCH_SCENARIO:-}" ]] && command="BENCH_SCENARIO=$BENCH_SCENARIO $command"
/usr/bin/python3 "$root/bench/make_report.py" --results "$results" --build-dir "$build" \
  --out "$out" --command "$command" --mode "$mode"
exit $status
