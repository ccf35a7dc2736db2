#!/usr/bin/env bash
# Installs everything GraphProx needs from Debian 12 packages (skipping apt when
# all are present), then configures and builds Release into build/.
# Idempotent: run it as often as you like.
#
#   GRAPHPROX_WERROR=ON   treat compiler warnings as errors (CI sets it)
#   GRAPHPROX_BUILD_DIR   build folder (default: build)
#   GRAPHPROX_JOBS        parallel build jobs (default: nproc)
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${GRAPHPROX_BUILD_DIR:-$repo/build}"
jobs="${GRAPHPROX_JOBS:-$(nproc)}"

packages=(
  build-essential g++ cmake pkg-config
  cyclonedds-dev cyclonedds-tools
  libprotobuf-dev protobuf-compiler
  libeigen3-dev
  libtorch-dev libopenblas0-pthread libgloo-dev
  python3 python3-torch
  libspdlog-dev libfmt-dev
  libcli11-dev
  libgtest-dev libgmock-dev
  clang-format git
  clang libclang-rt-14-dev ccache
  openssl
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null || { echo "setup: need root or sudo to install packages" >&2; exit 1; }
    sudo_cmd=(sudo)
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#packages[@]} packages present"
fi

# ccache, when present, with paths taken relative to the repository, so that
# clones and worktrees in other folders share one cache.
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$repo" CCACHE_NOHASHDIR=1
fi
cmake -S "$repo" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release \
  -DGRAPHPROX_WERROR="${GRAPHPROX_WERROR:-OFF}" "${launcher[@]}"
cmake --build "$build_dir" -j "$jobs"
echo "setup: built into $build_dir (binaries in $build_dir/bin)"
