#!/bin/sh
# usage: run_install_test.sh <steplab build dir> <downstream source> <build type> <sanitize 0|1>
# Installs the build tree to a temporary prefix, checks the installed
# headers (every quoted include of an installed header is installed too; the
# internal headers are not), configures and builds the downstream project
# against it (find_package(steplab)) and runs each of its executables with
# the scenario examples/scenarios/seed_push_sagittal.yaml as argv[1].
set -eu
build=$1
downstream=$2
build_type=${3:-Release}
sanitize=${4:-0}
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
scenario="$source_dir/examples/scenarios/seed_push_sagittal.yaml"
work=$(mktemp -d "${TMPDIR:-/tmp}/steplab_install_test.XXXXXX")
trap 'rm -rf "$work"' EXIT

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log" ||
  { cat "$work/install.log"; exit 1; }
test -f "$work/prefix/lib/cmake/steplab/steplabConfig.cmake" ||
  test -f "$work/prefix/lib/x86_64-linux-gnu/cmake/steplab/steplabConfig.cmake" ||
  { echo "no steplabConfig.cmake under $work/prefix"; exit 1; }

# The installed headers: include/steplab/<layer>/<file>.h, each quoted
# include "<layer>/<file>.h" resolvable in the installed tree.
inc="$work/prefix/include/steplab"
missing=0
for h in $(cd "$inc" && find . -name '*.h' | sort); do
  for dep in $(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' "$inc/$h"); do
    if [ ! -f "$inc/$dep" ]; then
      echo "installed header ${h#./} includes \"$dep\", which is not installed"
      missing=1
    fi
  done
done
for internal in qp/sparse_ldl.h qp/qp_kernels.h cli/result_set.h cli/process_pool.h \
                cli/builtins.h cli/sweep_grid.h; do
  if [ -e "$inc/$internal" ]; then
    echo "internal header $internal is installed"
    missing=1
  fi
done
for public in control/controller.h control/built_controller.h sim/recording_solver.h \
              sim/qp_observer.h sim/run.h cli/main.h cli/controller_registry.h qp/mat_io.h \
              ismpc/ismpc_controller.h dcm/dcm_controller.h; do
  if [ ! -f "$inc/$public" ]; then
    echo "public header $public is not installed"
    missing=1
  fi
done
[ "$missing" = 0 ] || exit 1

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

status=0
for exe in $(cat "$work/build/executables.txt"); do
  echo "== $exe $scenario"
  if "$work/build/$exe" "$scenario"; then
    echo "== $exe: passed"
  else
    echo "== $exe: FAILED (exit $?)"
    status=1
  fi
done
exit $status
