#!/usr/bin/env bash
# Installs what is missing, builds, and renders the demo scene: the README's
# first command. The frame lands in out/ beside scenes/demo.toml.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
cmake --preset release -DSMEAR_BUILD_TESTS=OFF -DSMEAR_BUILD_BENCHMARKS=OFF
cmake --build --preset release -j "$(nproc)" --target smear
smear=build/release/bin/smear

"$smear" validate scenes/demo.toml
"$smear" render scenes/demo.toml --frame 12 "$@"
