#!/usr/bin/env bash
# Installs the Debian 12 packages steplab needs, if any are missing. Idempotent:
# prints nothing when everything is there. Usage: ./setup.sh
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev coinor-libipopt-dev libsuitesparse-dev libceres-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libmatio-dev
  python3-matplotlib python3-numpy
  clang libclang-rt-14-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" -ne 0 ]; then
  echo "setup.sh: missing Debian packages: ${missing[*]}" >&2
  echo "setup.sh: run as root (or: sudo apt-get install ${missing[*]})" >&2
  exit 1
fi
echo "setup.sh: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
