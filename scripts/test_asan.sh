#!/usr/bin/env bash
# The unit, integration and render tests again under AddressSanitizer and
# UndefinedBehaviorSanitizer (the debug-asan preset: any report fails the
# test that triggered it, leaks included). CI runs this after scripts/test.sh.
#
# Debug at -O1 rather than -O0: the sanitizers find the same bugs, and the
# render tests run about three times faster than unoptimised. -g1 (line
# tables) is all the sanitizers' stack traces use; full -g made every object
# 3-4x larger and the build a quarter slower.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
cmake --preset debug-asan -DSMEAR_BUILD_TESTS=ON -DCMAKE_CXX_FLAGS_DEBUG="-g1 -O1" >/dev/null
cmake --build --preset debug-asan -j "$(nproc)"
# The test preset sets ASAN_OPTIONS/UBSAN_OPTIONS (halt on the first report).
ctest --preset debug-asan "$@"
