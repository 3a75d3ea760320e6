#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (ctest).
# This is the README's second command and exactly what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
cmake --preset release -DSMEAR_BUILD_TESTS=ON -DSMEAR_BUILD_BENCHMARKS=ON
cmake --build --preset release -j "$(nproc)"
ctest --preset release "$@"
