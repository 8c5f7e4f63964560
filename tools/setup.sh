#!/usr/bin/env bash
# Installs every Debian 12 package that Throng's build, tests and demo need.
# Idempotent: when everything is present it prints nothing and touches nothing.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config git ca-certificates
  # geometry and maths
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev
  # model import, ray casting, threads
  libassimp-dev libembree-dev libtbb-dev
  # rendering and images
  libosmesa6-dev libpng-dev ffmpeg libfreetype-dev fonts-dejavu-core
  # file formats and the command line
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libsqlite3-dev
  # spatial queries
  libnanoflann-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # baselines for the benchmarks (Recast/Detour)
  librecast-dev
  # static analysis (tools/tidy.sh)
  clang-tidy
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ $status == "install ok installed" ]] || missing+=("$p")
done
((${#missing[@]} == 0)) && exit 0

sudo=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "error: run as root or install sudo (missing: ${missing[*]})" >&2; exit 1; }
  sudo=(sudo)
fi

echo "setup: installing ${#missing[@]} package(s): ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done" >&2
