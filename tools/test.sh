#!/usr/bin/env bash
# Sets up the machine, builds Throng with warnings as errors, runs clang-tidy
# (tools/tidy.sh) and every test; then runs the unit tests again under
# AddressSanitizer and UndefinedBehaviorSanitizer. Exits non-zero when anything
# fails.
set -euo pipefail
cd "$(dirname "$0")/.."

bash tools/setup.sh
export MESA_SHADER_CACHE_DISABLE=1

cmake --preset ci
cmake --build --preset ci
bash tools/tidy.sh build/ci
ctest --preset ci -j 2

cmake --preset asan
cmake --build --preset asan
ctest --preset asan -L unit -j 2
