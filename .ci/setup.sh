#!/usr/bin/env bash
# Shared set-up for the two README commands: install the Debian packages that are
# missing (as root; otherwise print the exact apt-get line and stop), then
# configure and build in build/ (not with TL_SETUP_NO_BUILD=1). Usage: source from
# main-job.sh / test.sh / sanitize.sh.
set -euo pipefail

TL_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
TL_BUILD="${TL_BUILD:-$TL_ROOT/build}"

TL_PACKAGES=(
  cmake g++ make pkg-config
  libbullet-dev libeigen3-dev libyaml-cpp-dev
  googletest libgtest-dev libbenchmark-dev
  gnuplot-nox
  libosmesa6-dev libfreetype-dev libpng-dev fonts-dejavu-core ffmpeg
  parallel libsqlite3-dev
  slurm-wlm munge
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-matplotlib
)
# Extra packages of one script (a space-separated list, e.g. .ci/sanitize.sh's Clang).
# shellcheck disable=SC2206
TL_PACKAGES+=(${TL_EXTRA_PACKAGES:-})

tl_missing_packages() {
  local p missing=()
  for p in "${TL_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  echo "${missing[@]:-}"
}

tl_install() {
  local missing
  missing="$(tl_missing_packages)"
  [ -z "$missing" ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    echo "tractionlab needs these Debian packages:" >&2
    echo "  sudo apt-get update && sudo apt-get install -y $missing" >&2
    exit 1
  fi
  echo "installing: $missing"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # shellcheck disable=SC2086
  apt-get install -y -qq --no-install-recommends $missing >/dev/null
}

tl_build() {
  # TL_WERROR=ON (CI, .ci/run): warnings are errors with the compiler CI installs.
  cmake -S "$TL_ROOT" -B "$TL_BUILD" -DCMAKE_BUILD_TYPE=Release -DTL_WERROR="${TL_WERROR:-OFF}" ${TL_CMAKE_ARGS:-} >/dev/null
  cmake --build "$TL_BUILD" -j "$(nproc)"
}

tl_install
[ "${TL_SETUP_NO_BUILD:-0}" = 1 ] || tl_build
