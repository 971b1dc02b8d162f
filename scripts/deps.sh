#!/usr/bin/env bash
# The one list of what rocklab needs from Debian, and the one place that installs it.
# Sourced by ./run; run it directly to install everything: `scripts/deps.sh`.
# Each package is checked with dpkg-query and installed only when missing.

ROCKLAB_PACKAGES=(
  # toolchain (clang-format: the style check among the tests; clang-tidy: CI's checks)
  cmake ninja-build g++ pkg-config clang-format clang-tidy
  # numerics and optimisation
  libeigen3-dev libceres-dev libnlopt-cxx-dev
  # images, bulk data, plotting
  libopencv-dev libpng-dev libhdf5-dev gnuplot-nox zlib1g-dev
  # configuration, command line, formatting
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev python3-h5py valgrind
  # the Python package (python/) and its tests
  python3-dev pybind11-dev python3-numpy python3-pytest python3-vtk9 python3-matplotlib python3-pandas
  python3-pip python3-setuptools python3-wheel
  # ranks across machines (optional in the build, installed so CI exercises it)
  libopenmpi-dev openmpi-bin
)

rocklab_missing_packages() {
  local p missing=()
  for p in "${ROCKLAB_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  echo "${missing[@]}"
}

rocklab_install_deps() {
  local missing
  missing=$(rocklab_missing_packages)
  [ -z "$missing" ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    echo "rocklab needs these Debian packages: $missing" >&2
    echo "Install them with:" >&2
    echo "  sudo apt-get update && sudo apt-get install -y --no-install-recommends $missing" >&2
    return 1
  fi
  echo "Installing missing packages: $missing"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q >/dev/null
  # shellcheck disable=SC2086
  apt-get install -y -q --no-install-recommends $missing
}

if [ "${BASH_SOURCE[0]}" = "$0" ]; then
  set -euo pipefail
  rocklab_install_deps
fi
