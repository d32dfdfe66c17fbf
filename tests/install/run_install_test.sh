#!/bin/sh
# usage: run_install_test.sh <steplab build dir> <downstream source> <build type> <sanitize 0|1>
# Installs the build tree to a temporary prefix, configures and builds the
# downstream project against it (find_package(steplab)) and runs it.
set -eu
build=$1
downstream=$2
build_type=${3:-Release}
sanitize=${4:-0}
work=$(mktemp -d "${TMPDIR:-/tmp}/steplab_install_test.XXXXXX")
trap 'rm -rf "$work"' EXIT

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log" ||
  { cat "$work/install.log"; exit 1; }
test -f "$work/prefix/lib/cmake/steplab/steplabConfig.cmake" ||
  test -f "$work/prefix/lib/x86_64-linux-gnu/cmake/steplab/steplabConfig.cmake" ||
  { echo "no steplabConfig.cmake under $work/prefix"; exit 1; }

flags=""
if [ "$sanitize" = "1" ]; then
  # The installed libraries are instrumented; the consumer must link the runtime.
  flags="-fsanitize=address,undefined -fno-omit-frame-pointer"
fi
cmake -S "$downstream" -B "$work/build" -DCMAKE_BUILD_TYPE="${build_type:-Release}" \
      -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_CXX_FLAGS="$flags" \
      -DCMAKE_EXE_LINKER_FLAGS="$flags" > "$work/configure.log" 2>&1 ||
  { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" -j2 > "$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
"$work/build/steplab_downstream"
