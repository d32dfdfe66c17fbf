#!/bin/sh
# usage: run_example.sh PYTHON EXAMPLE.py OUT_DIR
# Runs a Python example with --out OUT_DIR; fails unless it exits 0 and
# writes at least one non-empty file into OUT_DIR.
set -eu
python=$1
example=$2
out=$3
rm -rf "$out"
mkdir -p "$out"
"$python" "$example" --out "$out"
for f in "$out"/*; do
  if [ -s "$f" ]; then
    echo "wrote $f"
    exit 0
  fi
done
echo "$example wrote nothing into $out"
exit 1
