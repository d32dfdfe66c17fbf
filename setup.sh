#!/usr/bin/env bash
# steplab set-up: installs the Debian 12 packages steplab needs (only those
# missing; quiet when all are there), then optionally builds and runs.
#
#   ./setup.sh          install missing packages only
#   ./setup.sh build    ... and build (Release, in build/)
#   ./setup.sh main     ... and run the main job (the push-recovery comparison,
#                       on the LIP plants and the humanoid)
#   ./setup.sh test     ... and run the whole test suite: in Release (build/),
#                       under ASan+UBSan+LeakSanitizer (build-asan/: a Debug
#                       build with Eigen's assertions, at -O1 with line tables
#                       (-g1) so that the slow closed-loop tests run there too;
#                       three repeat-the-same-loop suites are left to the
#                       Release stage: ClosedLoopAgreement, FrameInvariance,
#                       Determinism.Dcm*; docs/robustness.md says why), then
#                       both fuzzers (scenario loader, MAT reader) for
#                       FUZZ_SECONDS each (default 60)
#
# Environment: JOBS (parallel build jobs, default: number of cores).
set -euo pipefail
cd "$(dirname "$0")"

packages=(
  build-essential cmake pkg-config
  libeigen3-dev coinor-libipopt-dev libsuitesparse-dev libceres-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libmatio-dev zlib1g-dev
  python3-matplotlib python3-numpy python3-scipy python3-pil
  libmujoco-dev
  pybind11-dev python3-pybind11 python3-pytest python3-yaml
  clang libclang-rt-14-dev
  libopenmpi-dev openmpi-bin
)

install_missing() {
  local missing=() p
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup.sh: missing Debian packages: ${missing[*]}" >&2
    echo "setup.sh: run as root, or: sudo apt-get install ${missing[*]}" >&2
    exit 1
  fi
  echo "setup.sh: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

jobs=${JOBS:-$(nproc)}
# Left to the Release stage (docs/robustness.md, "Sanitizers"): suites that
# repeat closed loops the sanitizer stage already runs, each many minutes
# under ASan.
asan_exclude='ClosedLoopAgreement|FrameInvariance|Determinism\.Dcm'

build() {  # build DIR [extra cmake args...]
  local dir=$1; shift
  mkdir -p "$dir"
  echo "setup.sh: building $dir (log: $dir/build.log)" >&2
  if ! { cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" &&
         cmake --build "$dir" -j "$jobs"; } >"$dir/build.log" 2>&1; then
    grep -E 'error|Error' "$dir/build.log" | head -40 >&2
    tail -20 "$dir/build.log" >&2
    echo "setup.sh: build of $dir failed (full log: $dir/build.log)" >&2
    exit 1
  fi
}

install_missing
case "${1:-}" in
  "") ;;
  build) build build ;;
  main)
    build build
    shift
    exec ./build/formulations/cli/steplab compare --plants ideal physical mujoco --out results "$@"
    ;;
  test)
    build build
    (cd build && ctest --output-on-failure -j "$jobs")
    build build-asan -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-g1 -O1" \
      -DSTEPLAB_SANITIZE=ON -DSTEPLAB_BUILD_BENCH=OFF
    (cd build-asan && ctest --output-on-failure -j "$jobs" -E "$asan_exclude")
    # libFuzzer (clang, ASan+UBSan): the scenario loader and the MAT reader,
    # FUZZ_SECONDS (default 60) each; fails on any crash, leak, timeout, OOM
    # or broken property (docs/robustness.md).
    .ci/fuzz.sh
    ;;
  *) echo "usage: ./setup.sh [build|main|test]" >&2; exit 2 ;;
esac
